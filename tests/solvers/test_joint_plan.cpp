// Issue 10, joint-space plans: branch DP against brute force over branches, the exact plan against brute force
// over orders x branches, Ma's greedy re-derived round by round, a hand-checked two-fruit plan, continuous picking,
// and the proof policy: a proof found on a proxy is never reported for the true objective.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <memory>
#include <numeric>

#include "pickopt/core/rng.hpp"
#include "pickopt/solvers/joint_plan.hpp"
#include "pickopt/solvers/solver.hpp"
#include "pickopt_test.hpp"

namespace pickopt::solvers {
namespace {

JointVector q2(double a, double b) {
  JointVector q(2);
  q << a, b;
  return q;
}

/// n fruits, each with `branches` random 2-joint branches at pre-pick and pick, one drop-off with `drop` branches
/// (0: continuous picking, no drop-off).
PickCycles random_cycles(std::size_t n, std::size_t branches, std::size_t drop, std::uint64_t seed) {
  Rng rng(seed, 0);
  auto rq = [&] { return q2(6 * rng.uniform() - 3, 6 * rng.uniform() - 3); };
  PickCycles c;
  if (drop > 0) {
    c.drop_offs.resize(1);
    for (std::size_t b = 0; b < drop; ++b) c.drop_offs[0].branches.push_back(rq());
  }
  for (std::size_t j = 0; j < n; ++j) {
    PickCycle cy;
    cy.fruit = j;
    for (std::size_t b = 0; b < branches; ++b) {
      cy.pre_pick.branches.push_back(rq());
      cy.pick.branches.push_back(rq());
    }
    c.cycles.push_back(cy);
  }
  return c;
}

const Eigen::VectorXd kW = (Eigen::VectorXd(2) << 0.2, 0.059).finished();  // Ma Table 3's joint 1 and joint 4 weights

/// Independent cost of one plan with explicit branches: the segments summed directly from the configurations.
double direct_cost(const PickCycles& c, const JointVector& initial, const std::vector<std::size_t>& order, const std::vector<int>& pre,
                   const std::vector<int>& pick, const std::vector<int>& drop) {
  double total = 0;
  JointVector at = initial;
  for (std::size_t k = 0; k < order.size(); ++k) {
    const PickCycle& cy = c.cycles[order[k]];
    total += weighted_joint_distance(at, cy.pre_pick.branches[pre[k]], kW);
    total += weighted_joint_distance(cy.pre_pick.branches[pre[k]], cy.pick.branches[pick[k]], kW);
    if (c.drop_offs.empty()) {
      at = cy.pick.branches[pick[k]];
    } else {
      total += weighted_joint_distance(cy.pick.branches[pick[k]], c.drop_offs[0].branches[drop[k]], kW);
      at = c.drop_offs[0].branches[drop[k]];
    }
  }
  return total;
}

/// Brute force over every branch choice of an order (odometer over pre, pick, drop per visit).
double brute_branches(const PickCycles& c, const JointVector& initial, const std::vector<std::size_t>& order) {
  const std::size_t n = order.size();
  const std::size_t B = c.cycles[0].pick.branches.size(), D = c.drop_offs.empty() ? 1 : c.drop_offs[0].branches.size();
  std::vector<int> digits(3 * n, 0);
  double best = std::numeric_limits<double>::infinity();
  while (true) {
    std::vector<int> pre(n), pick(n), drop(n);
    for (std::size_t k = 0; k < n; ++k) pre[k] = digits[3 * k], pick[k] = digits[3 * k + 1], drop[k] = digits[3 * k + 2];
    best = std::min(best, direct_cost(c, initial, order, pre, pick, drop));
    std::size_t i = 0;
    for (; i < digits.size(); ++i) {
      const int base = static_cast<int>(i % 3 == 2 ? D : B);
      if (++digits[i] < base) break;
      digits[i] = 0;
    }
    if (i == digits.size()) break;
  }
  return best;
}

TEST(JointPlan, TwoFruitPlanByHand) {
  // one branch everywhere: the plan is fixed; joint 1 weight 0.2, joint 2 weight 0.059
  PickCycles c;
  c.drop_offs.resize(1);
  c.drop_offs[0].branches = {q2(1.0, 0.0)};
  PickCycle a, b;
  a.fruit = 0;
  a.pre_pick.branches = {q2(0.5, 0.5)};
  a.pick.branches = {q2(0.5, 1.0)};
  b.fruit = 1;
  b.pre_pick.branches = {q2(2.0, 0.0)};
  b.pick.branches = {q2(2.0, -1.0)};
  c.cycles = {a, b};
  const JointPlanProblem p(c, q2(0, 0), weighted_joint_cost(kW));
  // a first: 0->(.5,.5): .2*.5+.059*.5 = .1295; ->(.5,1): .0295; ->(1,0): .1+.059 = .159    => .318
  //   then b from the drop-off: (1,0)->(2,0): .2; ->(2,-1): .059; ->(1,0): .2+.059 = .259   => .518
  EXPECT_NEAR(branch_dp(p, {0, 1}).cost, 0.318 + 0.518, 1e-12);
  // b first: 0->(2,0): .4; ->(2,-1): .059; ->(1,0): .259 => .718; then a from (1,0): .1+.0295+.0295+.0295+.159 = ...
  const double a_from_drop = 0.2 * 0.5 + 0.059 * 0.5 + 0.059 * 0.5 + (0.2 * 0.5 + 0.059 * 1.0);
  EXPECT_NEAR(branch_dp(p, {1, 0}).cost, 0.718 + a_from_drop, 1e-12);
  const JointPlan exact = exact_plan(p, Budget{});
  EXPECT_TRUE(exact.proven_optimal);
  EXPECT_EQ(exact.order(), (std::vector<std::size_t>{0, 1}));
  EXPECT_NEAR(exact.cost, 0.836, 1e-12);
  const JointPlan greedy = multi_weight(p);
  ASSERT_EQ(greedy.rounds.size(), 2u);
  EXPECT_EQ(greedy.rounds[0].cycle, 0u);
  EXPECT_NEAR(greedy.rounds[0].weight, 0.318, 1e-12);
  EXPECT_NEAR(greedy.rounds[1].weight, 0.518, 1e-12);
  EXPECT_EQ(greedy.rounds[0].combinations, 1u);
}

TEST(JointPlan, BranchDpEqualsBruteForceOverBranches) {
  for (std::size_t drop : {0u, 1u, 3u})
    for (std::uint64_t seed = 1; seed <= 6; ++seed) {
      SCOPED_TRACE(testing::Message() << "drop branches " << drop << " seed " << seed);
      const PickCycles c = random_cycles(3, 3, drop, seed);
      const JointPlanProblem p(c, q2(0, 0), weighted_joint_cost(kW));
      std::vector<std::size_t> order{2, 0, 1};
      const JointPlan plan = branch_dp(p, order);
      EXPECT_NEAR(plan.cost, brute_branches(c, q2(0, 0), order), 1e-12);
      // the branches it reports give its cost
      std::vector<int> pre, pick, dr;
      for (const auto& v : plan.visits) {
        pre.push_back(v.pre_branch);
        pick.push_back(v.pick_branch);
        dr.push_back(drop == 0 ? 0 : static_cast<int>(v.exit_state - 1));
      }
      EXPECT_NEAR(direct_cost(c, q2(0, 0), order, pre, pick, dr), plan.cost, 1e-12);
    }
}

TEST(JointPlan, ExactPlanEqualsBruteForceOverOrdersAndBranches) {
  for (std::size_t n = 1; n <= 6; ++n)
    for (std::size_t drop : {0u, 2u}) {
      SCOPED_TRACE(testing::Message() << "n " << n << " drop " << drop);
      const PickCycles c = random_cycles(n, 2, drop, 100 + n);
      const JointPlanProblem p(c, q2(0.3, -0.2), weighted_joint_cost(kW));
      std::vector<std::size_t> order(n);
      std::iota(order.begin(), order.end(), 0);
      // n <= 4: every order x every branch choice; n = 5, 6: every order with branch_dp (itself checked against
      // brute force over branches above)
      double best = std::numeric_limits<double>::infinity();
      do best = std::min(best, n <= 4 ? brute_branches(c, q2(0.3, -0.2), order) : branch_dp(p, order).cost);
      while (std::next_permutation(order.begin(), order.end()));
      const JointPlan exact = exact_plan(p, Budget{});
      EXPECT_TRUE(exact.proven_optimal);
      EXPECT_NEAR(exact.cost, best, 1e-12);
      EXPECT_NEAR(branch_dp(p, exact.order()).cost, exact.cost, 1e-12);  // its visits are a real plan
      EXPECT_GE(multi_weight(p).cost, exact.cost - 1e-12);
    }
}

TEST(JointPlan, MultiWeightRederivedRoundByRound) {
  const PickCycles c = random_cycles(6, 3, 2, 7);
  const JointPlanProblem p(c, q2(0, 0), weighted_joint_cost(kW));
  const JointPlan g = multi_weight(p);
  ASSERT_EQ(g.rounds.size(), 6u);
  JointVector at = q2(0, 0);
  std::vector<char> done(6, 0);
  double total = 0;
  for (const auto& r : g.rounds) {
    double best = std::numeric_limits<double>::infinity();
    std::size_t best_j = 0;
    JointVector best_end;
    for (std::size_t j = 0; j < 6; ++j) {  // every remaining fruit over all 3 x 3 x 2 branch combinations
      if (done[j]) continue;
      for (const auto& pre : c.cycles[j].pre_pick.branches)
        for (const auto& pk : c.cycles[j].pick.branches)
          for (const auto& d : c.drop_offs[0].branches) {
            const double v = weighted_joint_distance(at, pre, kW) + weighted_joint_distance(pre, pk, kW) + weighted_joint_distance(pk, d, kW);
            if (v < best) best = v, best_j = j, best_end = d;
          }
    }
    EXPECT_EQ(r.cycle, best_j);
    EXPECT_NEAR(r.weight, best, 1e-12);
    EXPECT_EQ(r.combinations, 18u);
    done[best_j] = 1;
    at = best_end;
    total += best;
  }
  EXPECT_NEAR(g.cost, total, 1e-12);
}

TEST(JointPlan, EverySolverGivesARealPlanAndProofsAreOnlyForTheTrueObjective) {
  const PickCycles c = random_cycles(7, 3, 0, 11);  // continuous picking: the pairwise proxy is a strict relaxation
  auto p = std::make_shared<const JointPlanProblem>(c, q2(0, 0), weighted_joint_cost(kW));
  std::vector<std::string> ids;
  for (int i = 1; i <= 7; ++i) ids.push_back(std::to_string(i));
  const SequencingProblem sp = joint_plan_sequencing_problem(p, ids);
  const JointPlan exact = exact_plan(*p, Budget{});
  for (const auto& info : SolverRegistry::builtin().list()) {
    if (!info.capabilities.asymmetric) continue;  // the plan's pairwise costs are asymmetric
    SCOPED_TRACE(info.name);
    const SolverResult r = run_solver(SolverRegistry::builtin(), info.name, {}, sp, Budget{}, 1, 0);
    ASSERT_NE(r.termination, Termination::Failed) << r.message;
    std::vector<int> order = r.order;
    std::vector<int> ids_expected(8);
    std::iota(ids_expected.begin(), ids_expected.end(), 0);
    EXPECT_TRUE(test::is_permutation_of(order, ids_expected));
    EXPECT_EQ(r.order.front(), 0);
    EXPECT_NEAR(r.cost, plan_from_route(*p, r.order).cost, 1e-12);  // re-scored with the true cost
    EXPECT_GE(r.cost, exact.cost - 1e-12);
    EXPECT_LE(r.lower_bound, exact.cost + 1e-12);  // a relaxation's bound still bounds the plan
    if (r.proven_optimal) {
      EXPECT_NEAR(r.cost, exact.cost, 1e-9) << "a proof reported for a plan that is not optimal";
    }
    EXPECT_TRUE(r.trace.empty());  // the trace was in the proxy's units
  }
  // the exact solvers prove the proxy optimum; here it lies strictly below the plan optimum, so no proof survives
  const SolverResult hk = run_solver(SolverRegistry::builtin(), "held-karp", {}, sp, Budget{}, 1, 0);
  EXPECT_LT(hk.metrics.at("proxy_cost"), exact.cost - 1e-9);
  EXPECT_FALSE(hk.proven_optimal && hk.cost > exact.cost + 1e-9);
}

/// A model whose pairwise costs are not a relaxation: bounds and proofs on it say nothing about the true cost.
class InflatedProxy final : public CostModel {
 public:
  std::size_t size() const override { return 4; }
  double cost(std::size_t i, std::size_t j) const override { return i == j ? 0 : 10.0 + static_cast<double>(i + j); }
  std::string kind() const override { return "test-proxy"; }
  bool pairwise_exact() const override { return false; }
  double sequence_cost(const std::vector<int>& order, bool) const override { return static_cast<double>(order.front()) + 1.0; }
};

TEST(JointPlan, ANonRelaxationProxyKeepsNoBoundAndNoProof) {
  const SequencingProblem sp = make_problem(std::make_shared<InflatedProxy>(), "inflated", -1, EndRule::Free);
  const SolverResult r = run_solver(SolverRegistry::builtin(), "held-karp", {}, sp, Budget{}, 1, 0);
  EXPECT_FALSE(r.proven_optimal);
  EXPECT_NE(r.termination, Termination::ProvenOptimal);
  EXPECT_FALSE(std::isfinite(r.lower_bound));
  EXPECT_EQ(r.cost, static_cast<double>(r.order.front()) + 1.0);
}

TEST(JointPlan, ExactPlanRefusesWhatItCannotHold) {
  const PickCycles c = random_cycles(18, 2, 1, 3);
  const JointPlanProblem p(c, q2(0, 0), weighted_joint_cost(kW));
  EXPECT_THROW(exact_plan(p, Budget{}), InputError);  // max_n 16 by default
  ExactPlanOptions o;
  o.max_n = 18;
  o.max_memory_gib = 1e-3;
  EXPECT_THROW(exact_plan(p, Budget{}, o), InputError);
}

TEST(JointPlan, TablesBuiltOnSeveralThreadsWithOneCostEachEqualTheOneThreadTables) {
  for (const std::size_t drop : {0u, 3u}) {
    const PickCycles c = random_cycles(23, 4, drop, 17);
    std::atomic<int> made{0};
    // each cost counts its own calls in a member it does not share: a shared cost would race
    auto factory = [&] {
      ++made;
      auto calls = std::make_shared<long>(0);
      return SegmentCost([calls](const JointVector& a, const JointVector& b, Segment k) {
        ++*calls;
        return weighted_joint_distance(a, b, kW) + (k == Segment::Pick ? 0.5 : 0.0);
      });
    };
    const JointPlanProblem one(c, q2(0.1, -0.2), factory, 1);
    made = 0;
    const JointPlanProblem three(c, q2(0.1, -0.2), factory, 3);
    EXPECT_EQ(made.load(), 3);  // one cost per worker
    ASSERT_EQ(one.states(), three.states());
    for (std::size_t j = 0; j < one.size(); ++j)
      for (std::size_t s = 0; s < one.states(); ++s)
        for (std::size_t e = 0; e < one.exit_states(j).size(); ++e) {
          EXPECT_EQ(one.cycle_cost(j, s, e), three.cycle_cost(j, s, e));
          EXPECT_EQ(one.cycle_branches(j, s, e), three.cycle_branches(j, s, e));
        }
  }
  // an error on a worker reaches the caller
  auto bad = [] { return SegmentCost([](const JointVector& a, const JointVector&, Segment) { return a[0] > 1 ? -1.0 : 0.0; }); };
  EXPECT_THROW(JointPlanProblem(random_cycles(12, 3, 1, 5), q2(0, 0), bad, 2), InputError);
}

TEST(JointPlan, BadSegmentCostsAreErrors) {
  const PickCycles c = random_cycles(2, 2, 1, 3);
  EXPECT_THROW(JointPlanProblem(c, q2(0, 0), [](const JointVector&, const JointVector&, Segment) { return -1.0; }), InputError);
  EXPECT_THROW(JointPlanProblem(c, q2(0, 0), [](const JointVector&, const JointVector&, Segment) { return std::nan(""); }), InputError);
}

}  // namespace
}  // namespace pickopt::solvers
