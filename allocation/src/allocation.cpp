// Multi-arm task allocation (allocation.hpp).
#include "pickopt/allocation/allocation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <unordered_map>

#include "pickopt/core/sequencing.hpp"

namespace pickopt::allocation {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

int arm_count(std::uint32_t mask) { return std::popcount(mask); }

double makespan_of(const std::vector<ArmPlan>& arms) {
  double m = 0;
  for (const auto& a : arms) m = std::max(m, a.length_m);
  return m;
}

AllocationResult sequenced(const AllocationProblem& p, const std::vector<std::vector<std::size_t>>& sets, const Sequencer& s,
                           const char* method) {
  AllocationResult r;
  r.method = method;
  for (std::size_t a = 0; a < sets.size(); ++a) r.arms.push_back(sequence_arm(p, a, sets[a], s));
  r.unreachable = unreachable(p);
  r.makespan_m = makespan_of(r.arms);
  return r;
}

// ---- zhang-greedy -----------------------------------------------------------------------------------------------
class ZhangGreedy final : public AllocationMethod {
 public:
  static constexpr const char* kName = "zhang-greedy";
  static constexpr const char* kSummary =
      "Zhang et al. 2024 4.1: single-arm regions to their arm, shared regions whole, fewest reaching arms first, each to "
      "the reaching arm with the least task volume (ties: the lowest arm)";
  struct Options {
    static const OptionTable<Options>& table() {
      static const OptionTable<Options> t;
      return t;
    }
  };
  explicit ZhangGreedy(Options) {}
  AllocationResult allocate(const AllocationProblem& p, const Sequencer& s) const override {
    return sequenced(p, zhang_greedy_sets(p), s, kName);
  }
};

// ---- balanced-fruit ---------------------------------------------------------------------------------------------
/// Fruits of shared regions placed one by one under a capacity per arm (augmenting paths, as bipartite b-matching).
class CapacityMatching {
 public:
  CapacityMatching(const AllocationProblem& p, std::vector<std::vector<std::size_t>> fixed, std::size_t capacity)
      : p_(p), sets_(std::move(fixed)), capacity_(capacity) {}
  bool place(std::size_t fruit) {
    std::vector<bool> visited(p_.arms.size(), false);
    return augment(fruit, visited);
  }
  std::vector<std::vector<std::size_t>>& sets() { return sets_; }

 private:
  bool augment(std::size_t fruit, std::vector<bool>& visited) {
    const std::uint32_t reach = p_.reach[fruit];
    for (std::size_t a = 0; a < p_.arms.size(); ++a) {
      if (!(reach >> a & 1u) || visited[a]) continue;
      visited[a] = true;
      if (sets_[a].size() < capacity_) {
        sets_[a].push_back(fruit);
        return true;
      }
      for (std::size_t k = 0; k < sets_[a].size(); ++k) {
        const std::size_t other = sets_[a][k];
        if (arm_count(p_.reach[other]) < 2) continue;  // a single-arm fruit cannot move
        if (augment(other, visited)) {
          sets_[a][k] = fruit;
          return true;
        }
      }
    }
    return false;
  }
  const AllocationProblem& p_;
  std::vector<std::vector<std::size_t>> sets_;
  std::size_t capacity_;
};

class BalancedFruit final : public AllocationMethod {
 public:
  static constexpr const char* kName = "balanced-fruit";
  static constexpr const char* kSummary =
      "single fruits of the shared regions to arms so that the largest task volume is least (exact, by max-flow)";
  struct Options {
    static const OptionTable<Options>& table() {
      static const OptionTable<Options> t;
      return t;
    }
  };
  explicit BalancedFruit(Options) {}
  AllocationResult allocate(const AllocationProblem& p, const Sequencer& s) const override {
    return sequenced(p, balanced_fruit_sets(p), s, kName);
  }
};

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
    for (const auto f : set) key += "," + std::to_string(f);
    if (const auto it = cache_.find(key); it != cache_.end()) return it->second;
    const double l = sequence_arm(p_, arm, set, seq_).length_m;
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
    if (balanced.makespan_m < best.makespan_m) best = balanced;
    if (!search.within_limits()) {
      best.message = fmt::format("{} shared fruits or an arm with more than {} reachable fruits: beyond the exact search's limits "
                                 "(max_shared {}, max_arm_fruits {}); the better greedy allocation, not proven",
                                 search.shared(), o_.max_arm_fruits, o_.max_shared, o_.max_arm_fruits);
      return best;
    }
    std::vector<std::vector<std::size_t>> sets;
    const bool finished = search.run(best.makespan_m * (1 + 1e-9), &sets);
    if (!sets.empty()) {
      AllocationResult found = sequenced(p, sets, exact, kName);
      if (found.makespan_m <= best.makespan_m) best = found;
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

AllocationProblem row_problem(const RowLayout& l, const std::vector<Fruit>& fruits, const std::string& source) {
  if (l.arms < 1 || l.arms > kMaxArms)
    throw InputError(l.arms_where, std::to_string(l.arms), "arm count out of range", fmt::format("1 to {} arms", kMaxArms));
  if (!(l.spacing_m > 0) || !std::isfinite(l.spacing_m))
    throw InputError(l.spacing_where, format_number(l.spacing_m), "the arms' bases would overlap", "a spacing > 0 m");
  if (!(l.reach_radius_m > 0) || !std::isfinite(l.reach_radius_m))
    throw InputError(l.reach_where, format_number(l.reach_radius_m), "an arm must reach something", "a reach radius > 0 m");
  AllocationProblem p;
  for (std::size_t k = 0; k < l.arms; ++k) {
    const Eigen::Vector2d at(static_cast<double>(k) * l.spacing_m, 0);
    p.arms.push_back({fmt::format("arm{}", k + 1), at, at});
  }
  for (std::size_t f = 0; f < fruits.size(); ++f) {
    const Eigen::Vector3d& x = fruits[f].position_m;
    if (std::abs(x.z() - fruits.front().position_m.z()) > 1e-3)
      throw InputError({source, 0, fmt::format("row {} (fruit {}): z", f + 1, fruits[f].id)}, format_number(x.z()),
                       fmt::format("off the picking plane of the first fruit (z = {} m)", format_number(fruits.front().position_m.z())),
                       "every fruit on one plane (z within 1 mm)");
    const Eigen::Vector2d q = x.head<2>();
    std::uint32_t mask = 0;
    for (std::size_t a = 0; a < p.arms.size(); ++a)
      if ((q - p.arms[a].base).norm() <= l.reach_radius_m) mask |= 1u << a;
    p.fruits.push_back(q);
    p.fruit_ids.push_back(fruits[f].id);
    p.reach.push_back(mask);
  }
  return p;
}

std::vector<Region> regions(const AllocationProblem& p) {
  std::map<std::pair<int, std::uint32_t>, std::vector<std::size_t>> by;  // (arms reaching, arm set) -> fruits
  for (std::size_t f = 0; f < p.fruits.size(); ++f)
    if (p.reach[f] != 0) by[{arm_count(p.reach[f]), p.reach[f]}].push_back(f);
  std::vector<Region> out;
  for (auto& [key, fruits] : by) out.push_back({key.second, std::move(fruits)});
  return out;
}

std::vector<std::size_t> unreachable(const AllocationProblem& p) {
  std::vector<std::size_t> out;
  for (std::size_t f = 0; f < p.fruits.size(); ++f)
    if (p.reach[f] == 0) out.push_back(f);
  return out;
}

std::vector<std::vector<std::size_t>> zhang_greedy_sets(const AllocationProblem& p) {
  std::vector<std::vector<std::size_t>> sets(p.arms.size());
  for (const Region& r : regions(p)) {  // single-arm regions first, then by how many arms reach them (Zhang 4.1)
    std::size_t to = p.arms.size();
    for (std::size_t a = 0; a < p.arms.size(); ++a)
      if ((r.arms >> a & 1u) && (to == p.arms.size() || sets[a].size() < sets[to].size())) to = a;  // least volume; ties: lowest arm
    sets[to].insert(sets[to].end(), r.fruits.begin(), r.fruits.end());
  }
  for (auto& s : sets) std::sort(s.begin(), s.end());
  return sets;
}

std::vector<std::vector<std::size_t>> balanced_fruit_sets(const AllocationProblem& p) {
  std::vector<std::vector<std::size_t>> fixed(p.arms.size());
  std::vector<std::size_t> shared;
  for (std::size_t f = 0; f < p.fruits.size(); ++f) {
    if (arm_count(p.reach[f]) == 1) fixed[static_cast<std::size_t>(std::countr_zero(p.reach[f]))].push_back(f);
    else if (p.reach[f] != 0) shared.push_back(f);
  }
  std::size_t lo = 0;
  for (const auto& s : fixed) lo = std::max(lo, s.size());
  // the least capacity that places every shared fruit: feasibility is monotone in the capacity
  for (std::size_t cap = lo;; ++cap) {
    CapacityMatching m(p, fixed, cap);
    bool all = true;
    for (const auto f : shared)
      if (!m.place(f)) {
        all = false;
        break;
      }
    if (all) {
      auto sets = m.sets();
      for (auto& s : sets) std::sort(s.begin(), s.end());
      return sets;
    }
  }
}

ArmPlan sequence_arm(const AllocationProblem& p, std::size_t arm, const std::vector<std::size_t>& fruits, const Sequencer& s) {
  ArmPlan plan;
  const Eigen::Vector2d home = p.arms.at(arm).home;
  if (fruits.size() <= 2) {  // a closed tour through at most two points has one length
    plan.order = fruits;
    Eigen::Vector2d at = home;
    for (const auto f : fruits) {
      plan.length_m += (p.fruits[f] - at).norm();
      at = p.fruits[f];
    }
    plan.length_m += (home - at).norm();
    plan.proven_optimal = true;
    return plan;
  }
  std::vector<Eigen::Vector3d> points{Eigen::Vector3d(home.x(), home.y(), 0)};
  std::vector<std::string> labels{"home"};
  for (const auto f : fruits) {
    points.emplace_back(p.fruits[f].x(), p.fruits[f].y(), 0);
    labels.push_back(p.fruit_ids[f]);
  }
  const SequencingProblem problem = make_problem(std::make_shared<const EuclideanCost>(points, 2), p.arms[arm].name, 0, EndRule::Closed, -1, labels);
  const bool exact = fruits.size() <= s.exact_max_fruits;
  const solvers::SolverResult r = solvers::run_solver(solvers::SolverRegistry::builtin(), exact ? "held-karp" : s.solver,
                                                      exact ? Settings{} : s.settings, problem, s.budget, s.seed, arm, s.where);
  if (r.termination == solvers::Termination::Failed || r.order.size() != points.size())
    throw InfeasibleError(fmt::format("sequencing {}'s {} fruits failed: {}", p.arms[arm].name, fruits.size(), r.message));
  for (const int node : r.order)
    if (node > 0) plan.order.push_back(fruits[static_cast<std::size_t>(node - 1)]);
  plan.length_m = r.cost;
  plan.proven_optimal = r.proven_optimal;
  return plan;
}

const AllocationRegistry& allocation_methods() {
  static const AllocationRegistry r = [] {
    AllocationRegistry reg("allocation method");
    reg.add<ZhangGreedy>();
    reg.add<BalancedFruit>();
    reg.add<Makespan>();
    return reg;
  }();
  return r;
}

}  // namespace pickopt::allocation
