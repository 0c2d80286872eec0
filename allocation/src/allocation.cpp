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

#include "internal.hpp"
#include "pickopt/core/rng.hpp"
#include "pickopt/core/sequencing.hpp"

namespace pickopt::allocation {

namespace detail {

double makespan_of(const std::vector<ArmPlan>& arms) {
  double m = 0;
  for (const auto& a : arms) m = std::max(m, a.cost);
  return m;
}

void price_closed_tour(const AllocationProblem& p, std::size_t arm, ArmPlan& plan) {
  plan.cost = plan.length_m = 0;
  std::size_t at = 0;
  Eigen::Vector2d xy = p.arms[arm].home;
  for (std::size_t k = 0; k <= plan.order.size(); ++k) {
    const std::size_t to = k < plan.order.size() ? plan.order[k] + 1 : 0;
    plan.cost += arm_cost(p, arm, at, to);
    const Eigen::Vector2d next = to == 0 ? p.arms[arm].home : p.fruits[to - 1];
    plan.length_m += (next - xy).norm();
    xy = next;
    at = to;
  }
}

AllocationResult sequenced(const AllocationProblem& p, const std::vector<std::vector<std::size_t>>& sets, const Sequencer& s,
                           const char* method) {
  AllocationResult r;
  r.method = method;
  for (std::size_t a = 0; a < sets.size(); ++a) r.arms.push_back(sequence_arm(p, a, sets[a], s));
  r.unreachable = unreachable(p);
  r.makespan = makespan_of(r.arms);
  return r;
}

}  // namespace detail

namespace {
using detail::arm_count;
using detail::sequenced;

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

}  // namespace

AllocationProblem row_problem(const RowLayout& l, const std::vector<Fruit>& fruits, const std::string& source) {
  std::vector<Eigen::Vector2d> bases = l.bases;
  if (bases.empty()) {
    if (l.arms < 1 || l.arms > kMaxArms)
      throw InputError(l.arms_where, std::to_string(l.arms), "arm count out of range", fmt::format("1 to {} arms", kMaxArms));
    if (!(l.spacing_m > 0) || !std::isfinite(l.spacing_m))
      throw InputError(l.spacing_where, format_number(l.spacing_m), "the arms' bases would overlap", "a spacing > 0 m");
    for (std::size_t k = 0; k < l.arms; ++k) bases.emplace_back(static_cast<double>(k) * l.spacing_m, 0);
  } else {
    if (bases.size() > kMaxArms) throw InputError(l.bases_where, std::to_string(bases.size()) + " bases", "too many arms", fmt::format("1 to {} arms", kMaxArms));
    for (std::size_t i = 0; i < bases.size(); ++i) {
      if (!bases[i].allFinite()) throw InputError(l.bases_where, fmt::format("base {}", i + 1), "not finite", "finite coordinates in m");
      for (std::size_t j = 0; j < i; ++j)
        if ((bases[i] - bases[j]).norm() < 1e-3)
          throw InputError(l.bases_where, fmt::format("bases {} and {}", j + 1, i + 1), "the arms' bases overlap", "bases at least 1 mm apart");
    }
  }
  if (!(l.reach_radius_m > 0) || !std::isfinite(l.reach_radius_m))
    throw InputError(l.reach_where, format_number(l.reach_radius_m), "an arm must reach something", "a reach radius > 0 m");
  AllocationProblem p;
  for (std::size_t k = 0; k < bases.size(); ++k) p.arms.push_back({fmt::format("arm{}", k + 1), bases[k], bases[k]});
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

std::vector<Fruit> generate_union_fruits(const std::vector<Eigen::Vector2d>& bases, double r, double h, std::size_t n, std::uint64_t seed) {
  if (n == 0) throw InputError({"option", 0, "fruits"}, "0", "no fruits to generate", ">= 1");
  if (bases.empty()) throw InputError({"option", 0, "bases"}, "none", "no arms to generate fruits around", ">= 1 base");
  if (!(r > 0) || !std::isfinite(r)) throw InputError({"option", 0, "radius_m"}, format_number(r), "an empty disc", "> 0 m");
  Eigen::Vector2d lo = bases.front(), hi = bases.front();
  for (const auto& b : bases) lo = lo.cwiseMin(b), hi = hi.cwiseMax(b);
  lo.array() -= r;
  hi.array() += r;
  Rng rng(seed, 0);
  std::vector<Fruit> out;
  // rejection from the bounding box: bounded, so far-apart small discs fail instead of spinning
  const std::uint64_t max_tries = 100000 + 10000 * static_cast<std::uint64_t>(n);
  for (std::uint64_t tries = 0; out.size() < n; ++tries) {
    if (tries == max_tries)
      throw InfeasibleError(fmt::format("generating {} fruits in {} discs of {} m: the discs cover too little of their bounding box "
                                        "({} draws gave {} fruits); bring the bases closer or the radius up",
                                        n, bases.size(), format_number(r), max_tries, out.size()));
    const Eigen::Vector2d q(rng.uniform(lo.x(), hi.x()), rng.uniform(lo.y(), hi.y()));
    for (const auto& b : bases)
      if ((q - b).norm() <= r) {
        out.push_back({std::to_string(out.size() + 1), Eigen::Vector3d(q.x(), q.y(), h), 0});
        break;
      }
  }
  return out;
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

double arm_cost(const AllocationProblem& p, std::size_t arm, std::size_t from, std::size_t to) {
  if (!p.costs.empty()) return p.costs[arm]->cost(from, to);
  const auto at = [&](std::size_t node) { return node == 0 ? p.arms[arm].home : p.fruits[node - 1]; };
  return (at(from) - at(to)).norm();
}

ArmPlan sequence_arm(const AllocationProblem& p, std::size_t arm, const std::vector<std::size_t>& fruits, const Sequencer& s) {
  ArmPlan plan;
  const std::size_t n = fruits.size() + 1;
  const auto node = [&](std::size_t k) { return k == 0 ? std::size_t{0} : fruits[k - 1] + 1; };
  if (fruits.size() <= 2) {  // a closed tour through at most two points has one length
    plan.order = fruits;
    plan.proven_optimal = true;
  } else {
    std::vector<double> m(n * n);
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j) m[i * n + j] = i == j ? 0 : arm_cost(p, arm, node(i), node(j));
    std::vector<std::string> labels{"home"};
    for (const auto f : fruits) labels.push_back(p.fruit_ids[f]);
    const SequencingProblem problem =
        make_problem(std::make_shared<const MatrixCost>(n, std::move(m), "allocation:" + p.cost_unit), p.arms[arm].name, 0, EndRule::Closed, -1, labels);
    const bool exact = fruits.size() <= s.exact_max_fruits;
    const solvers::SolverResult r = solvers::run_solver(solvers::SolverRegistry::builtin(), exact ? "held-karp" : s.solver,
                                                        exact ? Settings{} : s.settings, problem, s.budget, s.seed, arm, s.where);
    if (r.termination == solvers::Termination::Failed || r.order.size() != n)
      throw InfeasibleError(fmt::format("sequencing {}'s {} fruits failed: {}", p.arms[arm].name, fruits.size(), r.message));
    for (const int k : r.order)
      if (k > 0) plan.order.push_back(fruits[static_cast<std::size_t>(k - 1)]);
    plan.proven_optimal = r.proven_optimal;
  }
  detail::price_closed_tour(p, arm, plan);
  return plan;
}

namespace {

/// One arm's stops on the plane and the times it reaches them (a closed tour: home first and last).
struct Timeline {
  std::vector<Eigen::Vector2d> at;
  std::vector<double> t;
  Eigen::Vector2d where(double time, std::size_t& k) const {  // k: the segment cursor, advanced monotonically
    while (k + 1 < t.size() && t[k + 1] <= time) ++k;
    if (k + 1 >= t.size()) return at.back();
    const double span = t[k + 1] - t[k];
    return span > 0 ? at[k] + (at[k + 1] - at[k]) * ((time - t[k]) / span) : at[k + 1];
  }
};

Timeline timeline(const AllocationProblem& p, std::size_t arm, const ArmPlan& plan) {
  Timeline tl;
  tl.at.push_back(p.arms[arm].home);
  tl.t.push_back(0);
  std::size_t node = 0;
  for (std::size_t k = 0; k <= plan.order.size(); ++k) {
    const std::size_t next = k < plan.order.size() ? plan.order[k] + 1 : 0;
    tl.t.push_back(tl.t.back() + arm_cost(p, arm, node, next));
    tl.at.push_back(next == 0 ? p.arms[arm].home : p.fruits[next - 1]);
    node = next;
  }
  return tl;
}

}  // namespace

Separation closest_approach(const AllocationProblem& p, const std::vector<ArmPlan>& arms) {
  Separation best;
  std::vector<Timeline> tl;
  for (std::size_t a = 0; a < arms.size(); ++a) tl.push_back(timeline(p, a, arms[a]));
  for (std::size_t a = 0; a < arms.size(); ++a)
    for (std::size_t b = a + 1; b < arms.size(); ++b) {
      std::vector<double> cuts = tl[a].t;  // every instant either arm changes direction
      cuts.insert(cuts.end(), tl[b].t.begin(), tl[b].t.end());
      std::sort(cuts.begin(), cuts.end());
      std::size_t ka = 0, kb = 0;
      for (std::size_t i = 0; i < cuts.size(); ++i) {
        const double t0 = cuts[i], t1 = i + 1 < cuts.size() ? cuts[i + 1] : t0;
        std::size_t ka0 = ka, kb0 = kb;
        const Eigen::Vector2d d0 = tl[a].where(t0, ka) - tl[b].where(t0, kb);
        // both move linearly on [t0, t1]: d(t) = d0 + v (t - t0), |d|^2 least at t* = -d0.v / v.v, clamped
        double s = 0;
        Eigen::Vector2d v = Eigen::Vector2d::Zero();
        if (t1 > t0) {
          std::size_t ka1 = ka0, kb1 = kb0;
          const Eigen::Vector2d d1 = tl[a].where(t1, ka1) - tl[b].where(t1, kb1);
          v = (d1 - d0) / (t1 - t0);
          if (v.squaredNorm() > 0) s = std::clamp(-d0.dot(v) / v.squaredNorm(), 0.0, t1 - t0);
        }
        const double dist = (d0 + v * s).norm();
        if (dist < best.min_m) best = {dist, a, b, t0 + s};
      }
    }
  return best;
}

const AllocationRegistry& allocation_methods() {
  static const AllocationRegistry r = [] {
    AllocationRegistry reg("allocation method");
    reg.add<ZhangGreedy>();
    reg.add<BalancedFruit>();
    detail::add_makespan(reg);
    return reg;
  }();
  return r;
}

}  // namespace pickopt::allocation
