// Issue 12, the `makespan` allocation method (allocation/src/makespan.cpp): the least costliest-arm optimal tour over
// every allocation, with a proof. Against brute force over every allocation and every visiting order on small rows
// (straight-line and asymmetric costs), against an independent search over the shared fruits with bnb tours on
// 30-60 fruit rows, never worse than zhang-greedy and balanced-fruit, every fruit once to an arm that reaches it,
// each arm's cost its order's closed tour, the time limit and the exact search's limits reported with their gap.
// No timing here: speed is measured in bench/bench_allocation.cpp.
#include <gmock/gmock.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <map>

#include "pickopt/allocation/allocation.hpp"
#include "pickopt/core/rng.hpp"
#include "pickopt/solvers/solver.hpp"
#include "allocation_support.hpp"
#include "pickopt_test.hpp"

namespace pickopt::allocation {
namespace {

using ::testing::HasSubstr;

using test_support::fruits_at;
using test_support::random_fruits;
using test_support::row;

/// `makespan` here shares regions fruit by fruit (sharing: fruit) unless the settings say otherwise.
AllocationResult run(const AllocationProblem& p, const std::string& method, Settings settings = {}) {
  const bool sharing_given = std::any_of(settings.begin(), settings.end(), [](const Setting& x) { return x.key == "sharing"; });
  if (method == "makespan" && !sharing_given) settings.push_back({"sharing", "fruit", {"test", 0, "sharing"}});
  return allocation_methods().create(method, settings)->allocate(p, Sequencer{});
}

Settings set(const std::string& key, const std::string& value) { return {{key, value, {"test", 0, key}}}; }

/// Every reachable fruit exactly once, to an arm that reaches it; unreachable ones reported.
void expect_partition(const AllocationProblem& p, const AllocationResult& r) {
  std::vector<int> seen(p.fruits.size(), 0);
  ASSERT_EQ(r.arms.size(), p.arms.size());
  for (std::size_t a = 0; a < r.arms.size(); ++a)
    for (const auto f : r.arms[a].order) {
      ++seen[f];
      EXPECT_TRUE(p.reach[f] >> a & 1u) << "fruit " << f << " to arm " << a << " which does not reach it";
    }
  for (std::size_t f = 0; f < p.fruits.size(); ++f) EXPECT_EQ(seen[f], p.reach[f] ? 1 : 0) << "fruit " << f;
  EXPECT_EQ(r.unreachable, unreachable(p));
}

/// The closed tour of `order` from arm a's home under the arm's costs.
double closed_cost(const AllocationProblem& p, std::size_t a, const std::vector<std::size_t>& order) {
  std::size_t at = 0;
  double c = 0;
  for (const auto f : order) c += arm_cost(p, a, at, f + 1), at = f + 1;
  return c + arm_cost(p, a, at, 0);
}

/// Each arm's cost is its order's closed tour, its length the same tour on the plane, the makespan the largest.
void expect_costs_of_orders(const AllocationProblem& p, const AllocationResult& r) {
  double largest = 0;
  for (std::size_t a = 0; a < r.arms.size(); ++a) {
    EXPECT_NEAR(r.arms[a].cost, closed_cost(p, a, r.arms[a].order), 1e-9) << "arm " << a;
    Eigen::Vector2d at = p.arms[a].home;
    double l = 0;
    for (const auto f : r.arms[a].order) l += (p.fruits[f] - at).norm(), at = p.fruits[f];
    EXPECT_NEAR(r.arms[a].length_m, l + (p.arms[a].home - at).norm(), 1e-9) << "arm " << a;
    largest = std::max(largest, r.arms[a].cost);
  }
  EXPECT_DOUBLE_EQ(r.makespan, largest);
}

/// The least makespan over every allocation of every reachable fruit (whole_regions: only those that give every
/// shared region whole to one arm, Zhang's collision rule), each arm's tour by brute force over its visiting orders
/// under arm_cost.
double brute_makespan(const AllocationProblem& p, bool whole_regions = false) {
  auto tour = [&](std::size_t a, std::vector<std::size_t> s) {
    std::sort(s.begin(), s.end());
    double best = std::numeric_limits<double>::infinity();
    do best = std::min(best, closed_cost(p, a, s));
    while (std::next_permutation(s.begin(), s.end()));
    return best;
  };
  std::vector<std::size_t> reachable;
  for (std::size_t f = 0; f < p.fruits.size(); ++f)
    if (p.reach[f]) reachable.push_back(f);
  double best = std::numeric_limits<double>::infinity();
  std::vector<std::size_t> choice(reachable.size(), 0);
  while (true) {
    std::vector<std::vector<std::size_t>> sets(p.arms.size());
    bool ok = true;
    std::map<std::uint32_t, std::size_t> region_arm;
    for (std::size_t k = 0; k < reachable.size() && ok; ++k) {
      ok = p.reach[reachable[k]] >> choice[k] & 1u;
      if (whole_regions && ok) ok = region_arm.emplace(p.reach[reachable[k]], choice[k]).first->second == choice[k];
      sets[choice[k]].push_back(reachable[k]);
    }
    if (ok) {
      double m = 0;
      for (std::size_t a = 0; a < sets.size(); ++a) m = std::max(m, tour(a, sets[a]));
      best = std::min(best, m);
    }
    std::size_t k = 0;
    while (k < choice.size() && ++choice[k] == p.arms.size()) choice[k++] = 0;
    if (k == choice.size()) break;
  }
  return best;
}

/// An independent search for larger rows: every allocation of the shared fruits (few), each arm's tour solved by
/// bnb on its own (memoised per arm and fruit set).
double shared_brute_makespan(const AllocationProblem& p) {
  std::vector<std::size_t> shared;
  std::vector<std::vector<std::size_t>> fixed(p.arms.size());
  for (std::size_t f = 0; f < p.fruits.size(); ++f) {
    if (std::popcount(p.reach[f]) > 1) shared.push_back(f);
    else if (p.reach[f]) fixed[static_cast<std::size_t>(std::countr_zero(p.reach[f]))].push_back(f);
  }
  std::map<std::pair<std::size_t, std::vector<std::size_t>>, double> memo;
  auto tour = [&](std::size_t a, std::vector<std::size_t> s) {
    std::sort(s.begin(), s.end());
    auto [it, fresh] = memo.try_emplace({a, s}, 0.0);
    if (!fresh) return it->second;
    const std::size_t n = s.size() + 1;
    const auto node = [&](std::size_t k) { return k == 0 ? std::size_t{0} : s[k - 1] + 1; };
    std::vector<double> m(n * n, 0.0);
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j)
        if (i != j) m[i * n + j] = arm_cost(p, a, node(i), node(j));
    if (n <= 3) {
      it->second = n == 1 ? 0 : n == 2 ? m[1] + m[2] : std::min(m[1] + m[5] + m[6], m[2] + m[7] + m[3]);
      return it->second;
    }
    const auto problem = make_problem(std::make_shared<const MatrixCost>(n, std::move(m)), "arm", 0);
    const auto r = solvers::run_solver(solvers::SolverRegistry::builtin(), "bnb", set("default_time_s", "0"), problem, {}, 3);
    EXPECT_TRUE(r.proven_optimal) << r.message;
    it->second = r.cost;
    return r.cost;
  };
  double best = std::numeric_limits<double>::infinity();
  std::vector<std::size_t> choice(shared.size(), 0);
  while (true) {
    auto sets = fixed;
    for (std::size_t k = 0; k < shared.size(); ++k) {
      std::size_t c = choice[k], a = 0;
      for (; a < p.arms.size(); ++a)
        if ((p.reach[shared[k]] >> a & 1u) && c-- == 0) break;
      sets[a].push_back(shared[k]);
    }
    double m = 0;
    for (std::size_t a = 0; a < sets.size(); ++a) m = std::max(m, tour(a, sets[a]));
    best = std::min(best, m);
    std::size_t k = 0;
    while (k < choice.size() && ++choice[k] == static_cast<std::size_t>(std::popcount(p.reach[shared[k]]))) choice[k++] = 0;
    if (k == choice.size()) break;
  }
  return best;
}

/// Asymmetric per-arm costs that obey the triangle inequality, as allocation.hpp requires: a move v costs
///   uphill: |v| + 0.5 max(0, v_y), a quasi-metric whose asymmetry is a node potential (a cost per metre climbed);
///   steep:  max(|v|, 1.6 v_y), a convex gauge (so subadditive) whose asymmetry is no potential.
class PlaneCost final : public CostModel {
 public:
  PlaneCost(const AllocationProblem& p, std::size_t arm, bool steep) : p_(p), arm_(arm), steep_(steep) {}
  std::size_t size() const override { return p_.fruits.size() + 1; }
  double cost(std::size_t from, std::size_t to) const override {
    const Eigen::Vector2d v = at(to) - at(from);
    return steep_ ? std::max(v.norm(), 1.6 * v.y()) : v.norm() + 0.5 * std::max(0.0, v.y());
  }
  std::string kind() const override { return steep_ ? "steep" : "uphill"; }

 private:
  Eigen::Vector2d at(std::size_t node) const { return node == 0 ? p_.arms[arm_].home : p_.fruits[node - 1]; }
  const AllocationProblem& p_;
  std::size_t arm_;
  bool steep_;
};

void use_plane_costs(AllocationProblem& p, bool steep) {
  for (std::size_t a = 0; a < p.arms.size(); ++a) p.costs.push_back(std::make_shared<const PlaneCost>(p, a, steep));
  p.cost_unit = "s";
}

TEST(Makespan, EqualsBruteForceOnSmallRowsWithAProof) {
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const std::size_t arms = seed % 3 == 0 ? 3 : 2;
    const auto p = row(arms, random_fruits(seed <= 5 ? 7 : 8, arms, seed));
    const AllocationResult r = run(p, "makespan");
    EXPECT_TRUE(r.proven_optimal) << r.message;
    EXPECT_THAT(r.message, HasSubstr("proven optimal"));
    EXPECT_NEAR(r.makespan, brute_makespan(p), 1e-9) << "seed " << seed;
    EXPECT_DOUBLE_EQ(r.lower_bound, r.makespan);
    EXPECT_EQ(r.gap, 0.0);
    for (const auto& a : r.arms) EXPECT_TRUE(a.proven_optimal);
    expect_partition(p, r);
    expect_costs_of_orders(p, r);
  }
}

TEST(Makespan, EqualsBruteForceWhenThreeArmsShareFruits) {
  // three arms in a triangle, each reaching 0.75 m: fruits near the middle are reached by all three
  for (std::uint64_t seed = 21; seed <= 26; ++seed) {
    AllocationProblem p;
    for (const Eigen::Vector2d& at : {Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 0), Eigen::Vector2d(0.5, 0.85)})
      p.arms.push_back({"arm" + std::to_string(p.arms.size() + 1), at, at});
    Rng rng(seed, 0);
    while (p.fruits.size() < 8) {
      const Eigen::Vector2d q(rng.uniform(-0.3, 1.3), rng.uniform(-0.3, 1.1));
      std::uint32_t mask = 0;
      for (std::size_t a = 0; a < 3; ++a)
        if ((q - p.arms[a].home).norm() <= 0.75) mask |= 1u << a;
      p.fruits.push_back(q);
      p.fruit_ids.push_back(std::to_string(p.fruits.size()));
      p.reach.push_back(mask);
    }
    const AllocationResult r = run(p, "makespan");
    EXPECT_TRUE(r.proven_optimal) << r.message;
    EXPECT_NEAR(r.makespan, brute_makespan(p), 1e-9) << "seed " << seed;
    expect_partition(p, r);
    expect_costs_of_orders(p, r);
  }
}

TEST(Makespan, EqualsBruteForceUnderAsymmetricPerArmCosts) {
  for (std::uint64_t seed = 11; seed <= 18; ++seed) {
    const std::size_t arms = seed % 2 ? 2 : 3;
    auto p = row(arms, random_fruits(7, arms, seed));
    use_plane_costs(p, seed > 14);
    const AllocationResult r = run(p, "makespan");
    EXPECT_TRUE(r.proven_optimal) << r.message;
    EXPECT_NEAR(r.makespan, brute_makespan(p), 1e-9) << "seed " << seed;
    expect_partition(p, r);
    expect_costs_of_orders(p, r);
    EXPECT_LE(r.makespan, run(p, "zhang-greedy").makespan + 1e-12);
  }
  // larger rows (1-tree bounds on the potential-shifted, symmetrised costs; bnb tours) against the search over the
  // shared fruits with bnb on the costs as they are
  struct Case {
    std::size_t arms, n;
    std::uint64_t seed;
  };
  for (const bool steep : {false, true})
    for (const Case c : {Case{2, 30, 1}, Case{2, 40, 3}, Case{3, 30, 2}}) {
      auto p = row(c.arms, random_fruits(c.n, c.arms, c.seed));
      use_plane_costs(p, steep);
      const AllocationResult r = run(p, "makespan");
      SCOPED_TRACE(::testing::Message() << (steep ? "steep, " : "uphill, ") << c.arms << " arms, " << c.n << " fruits: " << r.message);
      EXPECT_TRUE(r.proven_optimal);
      EXPECT_NEAR(r.makespan, shared_brute_makespan(p), 1e-9);
      expect_partition(p, r);
      expect_costs_of_orders(p, r);
      EXPECT_LE(r.makespan, run(p, "zhang-greedy").makespan + 1e-12);
    }
}

TEST(Makespan, NeverWorseThanTheGreediesAndEveryFruitOnceToAnArmThatReachesIt) {
  for (const std::size_t arms : {2, 3, 4, 6})
    for (const std::size_t n : {5, 12, 25, 40}) {
      const std::uint64_t seed = 100 + 10 * arms + n;
      auto fruits = random_fruits(n, arms, seed);
      fruits.push_back({"far", Eigen::Vector3d(-3, 0, 0.6), 0});  // no arm reaches it
      const auto p = row(arms, fruits);
      const AllocationResult r = run(p, "makespan");
      SCOPED_TRACE(::testing::Message() << arms << " arms, " << n << " fruits: " << r.message);
      EXPECT_TRUE(r.proven_optimal);
      expect_partition(p, r);
      expect_costs_of_orders(p, r);
      EXPECT_LE(r.makespan, run(p, "zhang-greedy").makespan + 1e-12);
      EXPECT_LE(r.makespan, run(p, "balanced-fruit").makespan + 1e-12);
    }
  // an arm that reaches nothing, and a row without shared fruits
  const auto lone = row(3, fruits_at({{-0.5, 0.1}, {-0.2, -0.3}, {2.1, 0.2}, {2.4, -0.1}, {0.1, 0.4}}));
  const AllocationResult r = run(lone, "makespan");
  EXPECT_TRUE(r.proven_optimal) << r.message;
  EXPECT_TRUE(r.arms[1].order.empty());
  EXPECT_EQ(r.arms[1].cost, 0.0);
  EXPECT_NEAR(r.makespan, brute_makespan(lone), 1e-9);
}

TEST(Makespan, ProvesFiftyToSixtyFruitRowsAgainstAnIndependentSearch) {
  // seeds with few shared fruits, so that every allocation of them can be searched with bnb tours
  struct Case {
    std::size_t arms, n;
    std::uint64_t seed;
  };
  for (const Case c : {Case{2, 60, 18}, Case{2, 50, 1}, Case{3, 60, 27}, Case{3, 50, 21}}) {
    const auto p = row(c.arms, random_fruits(c.n, c.arms, c.seed));
    const AllocationResult r = run(p, "makespan");
    SCOPED_TRACE(::testing::Message() << c.arms << " arms, " << c.n << " fruits, seed " << c.seed << ": " << r.message);
    EXPECT_TRUE(r.proven_optimal);
    EXPECT_NEAR(r.makespan, shared_brute_makespan(p), 1e-9);
    EXPECT_DOUBLE_EQ(r.lower_bound, r.makespan);
    expect_partition(p, r);
    expect_costs_of_orders(p, r);
    EXPECT_LE(r.makespan, run(p, "zhang-greedy").makespan + 1e-12);
  }
  // a row with many shared fruits: proven, and never worse than the greedies (no independent check at this size)
  const auto p = row(3, random_fruits(60, 3, 8));
  const AllocationResult r = run(p, "makespan");
  EXPECT_TRUE(r.proven_optimal) << r.message;
  expect_partition(p, r);
  expect_costs_of_orders(p, r);
  EXPECT_LE(r.makespan, run(p, "zhang-greedy").makespan + 1e-12);
  EXPECT_LE(r.makespan, run(p, "balanced-fruit").makespan + 1e-12);
}

TEST(Makespan, ATooSmallTimeLimitIsNotProvenAndNamesTheGap) {
  const auto p = row(2, random_fruits(60, 2, 5));
  const AllocationResult r = run(p, "makespan", set("max_time_s", "1e-6"));
  EXPECT_FALSE(r.proven_optimal);
  EXPECT_THAT(r.message, HasSubstr("max_time_s"));
  EXPECT_THAT(r.message, HasSubstr("not proven"));
  EXPECT_THAT(r.message, HasSubstr("gap"));
  EXPECT_GT(r.lower_bound, 0);
  EXPECT_LE(r.lower_bound, r.makespan);
  EXPECT_TRUE(std::isfinite(r.gap));
  EXPECT_GE(r.gap, 0);
  expect_partition(p, r);
  expect_costs_of_orders(p, r);
  EXPECT_LE(r.makespan, run(p, "zhang-greedy").makespan + 1e-12);
  // the bound is a bound: below the proven optimum
  const AllocationResult full = run(p, "makespan");
  ASSERT_TRUE(full.proven_optimal) << full.message;
  EXPECT_LE(r.lower_bound, full.makespan * (1 + 1e-9));
  EXPECT_GE(r.makespan, full.makespan * (1 - 1e-9));
}

TEST(Makespan, BeyondItsLimitsItIsTheBestHeuristicAllocationWithItsGap) {
  const auto p = row(2, random_fruits(40, 2, 3));
  for (const auto& s : {set("max_shared", "2"), set("max_arm_fruits", "10")}) {
    const AllocationResult r = run(p, "makespan", s);
    EXPECT_FALSE(r.proven_optimal);
    EXPECT_THAT(r.message, HasSubstr("beyond the exact search"));
    EXPECT_THAT(r.message, HasSubstr("not proven"));
    EXPECT_THAT(r.message, HasSubstr("gap"));
    EXPECT_GT(r.lower_bound, 0);
    EXPECT_LE(r.lower_bound, r.makespan);
    expect_partition(p, r);
    expect_costs_of_orders(p, r);
    EXPECT_LE(r.makespan, run(p, "zhang-greedy").makespan + 1e-12);
  }
}

TEST(Makespan, IsDeterministicAndItsOptionsAreChecked) {
  const auto p = row(3, random_fruits(30, 3, 9));
  const AllocationResult a = run(p, "makespan"), b = run(p, "makespan");
  ASSERT_EQ(a.arms.size(), b.arms.size());
  for (std::size_t k = 0; k < a.arms.size(); ++k) EXPECT_EQ(a.arms[k].order, b.arms[k].order);
  EXPECT_EQ(a.makespan, b.makespan);
  for (const auto& bad : {set("max_time_s", "0"), set("max_shared", "65"), set("max_arm_fruits", "0"), set("max_fruits", "3")}) {
    const auto e = test::input_error([&] { allocation_methods().create("makespan", bad); });
    ASSERT_TRUE(e.has_value()) << bad[0].key;
    EXPECT_EQ(e->where().key, bad[0].key);
  }
}

}  // namespace
}  // namespace pickopt::allocation

namespace pickopt::allocation {
namespace {

TEST(MakespanRegions, TheCollisionRuleIsTheDefaultAndEqualsBruteForceOverWholeRegions) {
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    const std::size_t arms = seed % 2 == 0 ? 3 : 2;
    const auto p = row(arms, random_fruits(8, arms, seed));
    const AllocationResult r = allocation_methods().create("makespan")->allocate(p, Sequencer{});  // sharing: region
    EXPECT_TRUE(r.proven_optimal) << r.message;
    EXPECT_THAT(r.message, HasSubstr("collision rule"));
    EXPECT_NEAR(r.makespan, brute_makespan(p, true), 1e-9) << "seed " << seed;
    EXPECT_GE(r.makespan, brute_makespan(p) - 1e-9);  // fruit sharing can only do better
    EXPECT_LE(r.makespan, run(p, "zhang-greedy").makespan + 1e-12);
    expect_partition(p, r);
    std::map<std::uint32_t, std::size_t> arm_of_region;  // every shared region worked by one arm
    for (std::size_t a = 0; a < r.arms.size(); ++a)
      for (const auto f : r.arms[a].order)
        if (std::popcount(p.reach[f]) > 1) {
          EXPECT_EQ(arm_of_region.emplace(p.reach[f], a).first->second, a) << "seed " << seed;
        }
  }
}

TEST(MakespanRegions, ASixtyFruitThreeArmRowIsProvenUnderTheCollisionRule) {
  const auto p = row(3, random_fruits(60, 3, 27));
  const AllocationResult r = run(p, "makespan", set("sharing", "region"));
  EXPECT_TRUE(r.proven_optimal) << r.message;
  EXPECT_LE(r.makespan, run(p, "zhang-greedy").makespan + 1e-12);
  EXPECT_GE(r.makespan, run(p, "makespan").makespan - 1e-9);  // sharing: fruit is at least as good
  expect_partition(p, r);
}

TEST(MakespanSeparation, AMinimumSeparationKeepsTheArmsApartOrIsInfeasible) {
  const auto p = row(2, generate_union_fruits({{0, 0}, {1, 0}}, 0.8, 0.6, 14, 2));
  const AllocationResult free = run(p, "makespan");
  const double closest = closest_approach(p, free.arms).min_m;
  ASSERT_GT(closest, 0.05);
  // a separation the free optimum keeps changes nothing
  EXPECT_NEAR(run(p, "makespan", set("min_separation_m", format_number(closest * 0.5))).makespan, free.makespan, 1e-12);
  // more than it keeps: the optimum among the allocations that keep it, no better than the free one
  const AllocationResult r = run(p, "makespan", set("min_separation_m", format_number(closest * 1.2)));
  EXPECT_TRUE(r.proven_optimal) << r.message;
  EXPECT_GE(closest_approach(p, r.arms).min_m, closest * 1.2 - 1e-12);
  EXPECT_GT(r.makespan, free.makespan);
  // more than the bases are apart cannot be kept: the homes are 1 m apart and every arm starts there
  EXPECT_THROW(run(p, "makespan", set("min_separation_m", "1.5")), InfeasibleError);
  EXPECT_THROW(run(p, "makespan", {{"min_separation_m", "1.5", {"test", 0, "min_separation_m"}}, {"sharing", "region", {"test", 0, "sharing"}}}),
               InfeasibleError);
}

}  // namespace
}  // namespace pickopt::allocation
