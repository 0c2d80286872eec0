// The `makespan` allocation method (allocation.hpp): allocation and sequencing together, least system time.
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <string>
#include <unordered_map>

#include "internal.hpp"

namespace pickopt::allocation::detail {
namespace {

// ---- makespan ---------------------------------------------------------------------------------------------------
struct MakespanOptions {
  std::size_t max_shared = 24;        ///< largest number of shared fruits searched exactly
  std::size_t max_arm_fruits = 12;    ///< largest number of fruits one arm can reach for exact tours
  double max_time_s = 10;             ///< the search stops here (best found, not proven)
  static const OptionTable<MakespanOptions>& table() {
    static const OptionTable<MakespanOptions> t = [] {
      OptionTable<MakespanOptions> o;
      o.integer("max_shared", &MakespanOptions::max_shared, 0, 40, "largest number of fruits reached by two or more arms searched exactly");
      o.integer("max_arm_fruits", &MakespanOptions::max_arm_fruits, 1, 16,
                "largest number of fruits one arm reaches for exact (held-karp) tours in the search");
      o.real("max_time_s", &MakespanOptions::max_time_s, o.open(0), o.closed(1e6), "search time limit, s (then: the best found, not proven)");
      return o;
    }();
    return t;
  }
};

/// Branch and bound over the shared fruits. An arm's optimal closed tour never gets shorter when a fruit is added
/// (triangle inequality), so the longest optimal tour of a partial allocation bounds every completion.
class MakespanSearch {
 public:
  MakespanSearch(const AllocationProblem& p, const Sequencer& s, const MakespanOptions& o) : p_(p), seq_(s), opt_(o) {
    seq_.exact_max_fruits = std::max<std::size_t>(seq_.exact_max_fruits, o.max_arm_fruits);
    const std::size_t m = p.arms.size();
    sets_.assign(m, {});
    for (std::size_t f = 0; f < p.fruits.size(); ++f) {
      const int c = arm_count(p.reach[f]);
      if (c == 1) sets_[static_cast<std::size_t>(std::countr_zero(p.reach[f]))].push_back(f);
      else if (c > 1) shared_.push_back(f);
    }
    // fewest reaching arms first (their choices are few), then by index
    std::stable_sort(shared_.begin(), shared_.end(), [&](std::size_t a, std::size_t b) { return arm_count(p.reach[a]) < arm_count(p.reach[b]); });
  }
  std::size_t shared() const { return shared_.size(); }
  bool within_limits() const {
    if (shared_.size() > opt_.max_shared) return false;
    for (std::size_t a = 0; a < p_.arms.size(); ++a) {
      std::size_t n = 0;
      for (const auto r : p_.reach) n += r >> a & 1u;
      if (n > opt_.max_arm_fruits) return false;
    }
    return true;
  }
  /// Search from the incumbent `best` (a greedy allocation's makespan); true when the search finished (proof).
  bool run(double incumbent, std::vector<std::vector<std::size_t>>* best_sets) {
    best_ = incumbent;
    best_sets_ = best_sets;
    t0_ = std::chrono::steady_clock::now();
    std::vector<double> lengths(p_.arms.size());
    for (std::size_t a = 0; a < lengths.size(); ++a) lengths[a] = length(a, sets_[a]);
    descend(0, lengths);
    return !stopped_;
  }
  double best() const { return best_; }
  std::size_t evaluations() const { return cache_.size(); }

 private:
  double length(std::size_t arm, std::vector<std::size_t> set) {
    std::sort(set.begin(), set.end());
    std::string key = std::to_string(arm);
    for (const auto f : set) key.append(",").append(std::to_string(f));
    if (const auto it = cache_.find(key); it != cache_.end()) return it->second;
    const double l = sequence_arm(p_, arm, set, seq_).cost;
    cache_.emplace(std::move(key), l);
    return l;
  }
  void descend(std::size_t k, std::vector<double>& lengths) {
    if (stopped_) return;
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count() > opt_.max_time_s) {
      stopped_ = true;
      return;
    }
    const double bound = *std::max_element(lengths.begin(), lengths.end());
    if (bound >= best_ * (1 - 1e-12)) return;
    if (k == shared_.size()) {
      best_ = bound;
      *best_sets_ = sets_;
      return;
    }
    const std::size_t f = shared_[k];
    std::vector<std::pair<double, std::size_t>> options;  // each reaching arm's tour with f: shortest first
    for (std::size_t a = 0; a < p_.arms.size(); ++a) {
      if (!(p_.reach[f] >> a & 1u)) continue;
      sets_[a].push_back(f);
      options.emplace_back(length(a, sets_[a]), a);
      sets_[a].pop_back();
    }
    std::sort(options.begin(), options.end());
    for (const auto& [l, a] : options) {
      sets_[a].push_back(f);
      const double old = lengths[a];
      lengths[a] = l;
      descend(k + 1, lengths);
      lengths[a] = old;
      sets_[a].pop_back();
    }
  }
  const AllocationProblem& p_;
  Sequencer seq_;
  MakespanOptions opt_;
  std::vector<std::vector<std::size_t>> sets_;
  std::vector<std::size_t> shared_;
  std::unordered_map<std::string, double> cache_;
  double best_ = kInf;
  std::vector<std::vector<std::size_t>>* best_sets_ = nullptr;
  std::chrono::steady_clock::time_point t0_;
  bool stopped_ = false;
};

class Makespan final : public AllocationMethod {
 public:
  static constexpr const char* kName = "makespan";
  static constexpr const char* kSummary =
      "allocation and sequencing together, least system time (the longest arm tour): branch and bound with optimal "
      "per-arm tours, proven within max_shared / max_arm_fruits, else the better greedy (not proven)";
  using Options = MakespanOptions;
  explicit Makespan(Options o) : o_(o) {}
  AllocationResult allocate(const AllocationProblem& p, const Sequencer& s) const override {
    MakespanSearch search(p, s, o_);
    Sequencer exact = s;  // within the limits every tour is a held-karp optimum
    if (search.within_limits()) exact.exact_max_fruits = std::max<std::size_t>(s.exact_max_fruits, o_.max_arm_fruits);
    // the incumbent: the better of the two greedy allocations (so never worse than zhang-greedy)
    AllocationResult best = sequenced(p, zhang_greedy_sets(p), exact, kName);
    const AllocationResult balanced = sequenced(p, balanced_fruit_sets(p), exact, kName);
    if (balanced.makespan < best.makespan) best = balanced;
    if (!search.within_limits()) {
      best.message = fmt::format("{} shared fruits or an arm with more than {} reachable fruits: beyond the exact search's limits "
                                 "(max_shared {}, max_arm_fruits {}); the better greedy allocation, not proven",
                                 search.shared(), o_.max_arm_fruits, o_.max_shared, o_.max_arm_fruits);
      return best;
    }
    std::vector<std::vector<std::size_t>> sets;
    const bool finished = search.run(best.makespan * (1 + 1e-9), &sets);
    if (!sets.empty()) {
      AllocationResult found = sequenced(p, sets, exact, kName);
      if (found.makespan <= best.makespan) best = found;
    }
    bool tours_proven = true;
    for (const auto& a : best.arms) tours_proven = tours_proven && a.proven_optimal;
    best.proven_optimal = finished && tours_proven;
    best.message = finished ? fmt::format("branch and bound over {} shared fruits, {} tours evaluated", search.shared(), search.evaluations())
                            : fmt::format("stopped at max_time_s {} s: the best found, not proven", o_.max_time_s);
    return best;
  }

 private:
  Options o_;
};

}  // namespace

void add_makespan(AllocationRegistry& reg) { reg.add<Makespan>(); }

}  // namespace pickopt::allocation::detail
