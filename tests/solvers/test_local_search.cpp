// The 2-opt / Or-opt local search (solvers/local_search.hpp): valid routes under every end rule, exact
// tracked costs on asymmetric matrices, and local optimality checked against brute-force move enumeration.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "pickopt/solvers/detail/bounds_detail.hpp"
#include "pickopt/solvers/heuristics.hpp"
#include "pickopt/solvers/local_search.hpp"
#include "pickopt_test.hpp"
#include "solver_properties.hpp"

namespace pickopt::solvers {
namespace {

using test::all_route_rules;
using test::random_problem;

/// Most negative cost change of any reversal of positions [s, e] inside the frame (recomputed routes).
double best_reversal_change(const SequencingProblem& p, const std::vector<int>& order) {
  const RouteFrame f = route_frame(p);
  const double base = route_cost(p, order);
  double best = 0;
  for (int s = f.lo; s <= f.hi; ++s)
    for (int e = s + 1; e <= f.hi; ++e) {
      std::vector<int> r = order;
      std::reverse(r.begin() + s, r.begin() + e + 1);
      best = std::min(best, route_cost(p, r) - base);
    }
  return best;
}

/// Most negative cost change of moving a segment of 1..3 positions to any gap, in either orientation.
double best_or_change(const SequencingProblem& p, const std::vector<int>& order) {
  const RouteFrame f = route_frame(p);
  const double base = route_cost(p, order);
  double best = 0;
  for (int len = 1; len <= 3; ++len)
    for (int s = f.lo; s + len - 1 <= f.hi; ++s) {
      const int e = s + len - 1;
      for (int g = f.lo; g <= f.hi + 1; ++g) {
        if (g >= s && g <= e + 1) continue;
        for (int rev = 0; rev < 2; ++rev) {
          std::vector<int> seg(order.begin() + s, order.begin() + e + 1);
          if (rev) std::reverse(seg.begin(), seg.end());
          std::vector<int> r = order;
          r.erase(r.begin() + s, r.begin() + e + 1);
          const int at = g > e + 1 ? g - len : g;
          r.insert(r.begin() + at, seg.begin(), seg.end());
          if (!route_violation(p, r).empty()) continue;
          best = std::min(best, route_cost(p, r) - base);
        }
      }
    }
  return best;
}

struct LsCase {
  LocalSearchMoves moves;
  const char* name;
  int lk_depth = 1;
  bool segment_swap = false;
};

void PrintTo(const LsCase& c, std::ostream* os) { *os << c.name; }

class LocalOptimality : public ::testing::TestWithParam<LsCase> {};

// With complete neighbour lists the search must stop only where brute force finds no improving move.
TEST_P(LocalOptimality, NoImprovingMoveLeftUnderEveryRule) {
  const LsCase c = GetParam();
  int checked = 0;
  for (std::size_t n : {4u, 5u, 8u, 13u, 24u})
    for (bool sym : {true, false})
      for (const auto& rules : all_route_rules(n)) {
        const SequencingProblem p = random_problem(n, sym, rules, 1000 + n * 3 + (sym ? 1 : 0));
        Rng rng(5, 0);
        std::vector<int> order = random_route(p, rng);
        const double initial = route_cost(p, order);
        Progress progress(Budget{});
        LocalSearchConfig cfg;
        cfg.moves = c.moves;
        cfg.neighbours = static_cast<int>(n) - 1;
        cfg.lk_depth = c.lk_depth;
        cfg.segment_swap = c.segment_swap;
        const double cost = local_search(p, order, cfg, progress, rng);
        ASSERT_TRUE(route_violation(p, order).empty()) << p.name << ": " << route_violation(p, order);
        EXPECT_NEAR(cost, route_cost(p, order), 1e-9 * initial) << p.name;
        EXPECT_LE(cost, initial + 1e-9) << p.name;
        const double tol = -1e-9 * initial;
        if (c.moves != LocalSearchMoves::OrOpt) {
          EXPECT_GE(best_reversal_change(p, order), tol) << p.name;
        }
        if (c.moves != LocalSearchMoves::TwoOpt) {
          EXPECT_GE(best_or_change(p, order), tol) << p.name;
        }
        ++checked;
      }
  EXPECT_EQ(checked, 5 * 2 * 7);  // five sizes x two symmetries x every rule
}

INSTANTIATE_TEST_SUITE_P(Moves, LocalOptimality,
                         ::testing::Values(LsCase{LocalSearchMoves::TwoOpt, "two_opt"},
                                           LsCase{LocalSearchMoves::OrOpt, "or_opt"},
                                           LsCase{LocalSearchMoves::Both, "both"},
                                           LsCase{LocalSearchMoves::Both, "lk", 5, false},
                                           LsCase{LocalSearchMoves::Both, "lk_or3opt", 5, true}),
                         [](const auto& tp) { return std::string(tp.param.name); });

TEST(LocalSearch, ImprovesNearestNeighbourAndKicksImproveFurther) {
  for (bool sym : {true, false}) {
    const SequencingProblem p = random_problem(60, sym, {-1, EndRule::Closed, -1, "closed"}, 77);
    Rng rng(3, 0);
    std::vector<int> nn = nearest_neighbour_route(p, 0);
    const double nn_cost = route_cost(p, nn);
    std::vector<int> plain = nn, kicked = nn;
    Progress progress(Budget{});
    LocalSearchConfig cfg;
    const double plain_cost = local_search(p, plain, cfg, progress, rng);
    cfg.kicks = 300;
    const double kicked_cost = local_search(p, kicked, cfg, progress, rng);
    EXPECT_LT(plain_cost, nn_cost) << (sym ? "sym" : "asym");
    EXPECT_LT(kicked_cost, plain_cost) << (sym ? "sym" : "asym");
    EXPECT_NEAR(kicked_cost, route_cost(p, kicked), 1e-9 * nn_cost);
    EXPECT_TRUE(route_violation(p, kicked).empty());
  }
}

// Lin-Kernighan (symmetric closed tours) and Or-3opt (elsewhere) under kicks, every rule and both symmetries:
// the tracked cost equals the recomputed one, the route stays valid, and the deeper moves do not lose to 2-opt + Or-opt.
TEST(LocalSearch, LinKernighanAndOr3optKeepExactCostsUnderKicks) {
  int deeper_not_worse = 0, cases = 0;
  for (std::size_t n : {9u, 30u, 120u})
    for (bool sym : {true, false})
      for (const auto& rules : all_route_rules(n)) {
        const SequencingProblem p = random_problem(n, sym, rules, 500 + n + (sym ? 1 : 0));
        LocalSearchConfig plain, deep;
        plain.kicks = deep.kicks = 200;
        deep.lk_depth = 5;
        deep.segment_swap = true;
        double costs[2];
        for (int k = 0; k < 2; ++k) {
          Rng rng(11, 0);
          std::vector<int> order = random_route(p, rng);
          Progress progress(Budget{});
          costs[k] = local_search(p, order, k == 0 ? plain : deep, progress, rng);
          ASSERT_TRUE(route_violation(p, order).empty()) << p.name;
          EXPECT_NEAR(costs[k], route_cost(p, order), 1e-9 * std::max(1.0, costs[k])) << p.name;
        }
        deeper_not_worse += costs[1] <= costs[0] + 1e-9 * costs[0];
        ++cases;
      }
  // not a theorem per instance, but on most the deeper moves reach a route at least as good (measured 38 of 42)
  EXPECT_GE(deeper_not_worse, cases * 3 / 4);
}

// `stall`: the kicks end after that many kicks in a row without a better route, so a long kick budget is cut short
// (fewer evaluations) and the route is still a valid local optimum with an exact cost; 0 runs every kick.
TEST(LocalSearch, StallEndsTheKicksEarly) {
  for (bool sym : {true, false}) {
    const SequencingProblem p = random_problem(40, sym, {-1, EndRule::Closed, -1, "closed"}, 31);
    std::uint64_t evaluations[2];
    for (int k = 0; k < 2; ++k) {
      LocalSearchConfig cfg;
      cfg.kicks = 4000;
      cfg.lk_depth = 5;
      cfg.segment_swap = true;
      cfg.stall = k == 0 ? 0 : 50;
      Rng rng(5, 0);
      std::vector<int> order = nearest_neighbour_route(p, 0);
      Progress progress(Budget{});
      const double cost = local_search(p, order, cfg, progress, rng);
      ASSERT_TRUE(route_violation(p, order).empty());
      EXPECT_NEAR(cost, route_cost(p, order), 1e-9 * cost);
      evaluations[k] = progress.evaluations();
    }
    // 4000 kicks cannot all improve a 40-node route: with stall 50 the run ends far sooner
    EXPECT_LT(evaluations[1] * 4, evaluations[0]) << (sym ? "sym" : "asym");
  }
}

// `agree`: the starts end once one ends at the cost of the best so far (here every start reaches the optimum of a
// 25-node instance, so two starts run); without it every start runs.
TEST(LocalSearch, AgreeEndsTheStartsWhenTwoEndAtTheSameCost) {
  const SequencingProblem p = random_problem(25, true, {-1, EndRule::Closed, -1, "closed"}, 8);
  for (int agree : {0, 1}) {
    LocalSearchOptions o;
    o.starts = 5;
    o.agree = agree;
    Rng rng(2, 0);
    const SolverResult r = solve_local_search(p, Budget{}, rng, o, LocalSearchMoves::Both);
    ASSERT_TRUE(route_violation(p, r.order).empty());
    EXPECT_EQ(r.metrics.at("starts_done"), agree == 1 ? 2 : 5);
  }
}

// More starts than nearest-neighbour routes (a fixed start of an open path has one): the further starts walk from
// other nodes, rotated to the start with a fixed end last; every rule gives a valid route from every start.
TEST(LocalSearch, ExtraStartsOfAFixedStartAreValidRoutes) {
  for (const auto& rules : all_route_rules(30)) {
    const SequencingProblem p = random_problem(30, true, rules, 41);
    LocalSearchOptions o;
    o.starts = 4;
    o.kicks = 0;
    Rng rng(6, 0);
    const SolverResult r = solve_local_search(p, Budget{}, rng, o, LocalSearchMoves::Both);
    EXPECT_TRUE(route_violation(p, r.order).empty()) << p.name;
    EXPECT_EQ(r.metrics.at("starts_done"), 4) << p.name;
  }
}

// init = assignment: the first start is the optimal assignment patched into one route (Karp 1979): a valid route
// under every rule, on symmetric and asymmetric costs, never below the assignment bound, and on random asymmetric
// costs (where nearest neighbour is poor) cheaper before the local search than the nearest-neighbour start.
TEST(LocalSearch, AssignmentStartIsAValidRouteAboveTheAssignmentBound) {
  for (bool sym : {true, false})
    for (const auto& rules : all_route_rules(40)) {
      const SequencingProblem p = random_problem(40, sym, rules, 71 + (sym ? 1u : 0u));
      const ClosedTourForm f = closed_tour_form(p);
      const Assignment ap = solve_assignment(f, initial_states(f));
      ASSERT_TRUE(ap.feasible) << p.name;
      LocalSearchOptions o;
      o.kicks = 0;
      Rng rng(3, 0);
      const SolverResult nn = solve_local_search(p, Budget{}, rng, o, LocalSearchMoves::Both);
      o.init = "assignment";
      const SolverResult r = solve_local_search(p, Budget{}, rng, o, LocalSearchMoves::Both);
      EXPECT_TRUE(test::is_valid_result(p, r)) << p.name;
      EXPECT_GE(r.metrics.at("initial_cost"), ap.value - 1e-9) << p.name;
      EXPECT_GE(r.cost, ap.value - 1e-9) << p.name;
      if (!sym) {
        EXPECT_LT(r.metrics.at("initial_cost"), nn.metrics.at("initial_cost")) << p.name;
      }
    }
}

TEST(LocalSearch, StopsOnTheEvaluationBudgetWithAValidRoute) {
  const SequencingProblem p = random_problem(80, true, {2, EndRule::Fixed, 5, "start+end"}, 9);
  Rng rng(1, 0);
  std::vector<int> order = random_route(p, rng);
  Budget budget;
  budget.max_evaluations = 500;
  Progress progress(budget);
  const double cost = local_search(p, order, LocalSearchConfig{}, progress, rng);
  EXPECT_TRUE(route_violation(p, order).empty());
  EXPECT_NEAR(cost, route_cost(p, order), 1e-9 * cost);
  EXPECT_EQ(progress.termination(), Termination::MaxEvaluations);
  EXPECT_LT(progress.evaluations(), 500u + 1000u);  // checked once per node: one node's candidates of slack
}

TEST(LocalSearch, RouteHelpersHonourTheRules) {
  for (std::size_t n : {1u, 2u, 3u, 9u})
    for (const auto& rules : all_route_rules(n)) {
      const SequencingProblem p = random_problem(n, false, rules, 4);
      Rng rng(2, 0);
      EXPECT_TRUE(route_violation(p, random_route(p, rng)).empty()) << p.name;
      for (int first : possible_first_nodes(p)) {
        std::vector<int> r = nearest_neighbour_route(p, first);
        normalise_route(p, r);
        EXPECT_TRUE(route_violation(p, r).empty()) << p.name << " from " << first;
      }
    }
  // nearest neighbour takes the cheapest next node: 0 -> 2 (1) -> 1 (2) -> 3 on this matrix
  auto m = std::make_shared<MatrixCost>(4, std::vector<double>{0, 5, 1, 9,  //
                                                              5, 0, 2, 3,  //
                                                              1, 2, 0, 7,  //
                                                              9, 3, 7, 0});
  const SequencingProblem p = make_problem(m, "nn", 0, EndRule::Free);
  EXPECT_EQ(nearest_neighbour_route(p, 0), (std::vector<int>{0, 2, 1, 3}));
}

TEST(LocalSearch, PolishNoneLeavesTheRouteAlone) {
  const SequencingProblem p = random_problem(12, true, {-1, EndRule::Closed, -1, "closed"}, 5);
  Rng rng(1, 0);
  std::vector<int> order = random_route(p, rng);
  const std::vector<int> before = order;
  Progress progress(Budget{});
  EXPECT_EQ(polish_route(p, order, 123.0, "none", progress, rng), 123.0);
  EXPECT_EQ(order, before);
  EXPECT_LT(polish_route(p, order, route_cost(p, order), "ls", progress, rng), route_cost(p, before));
}

TEST(LocalSearch, RefusesAnInvalidInitialRoute) {
  const SequencingProblem p = random_problem(5, true, {1, EndRule::Free, -1, "free+start"}, 5);
  std::vector<int> order{0, 1, 2, 3, 4};  // does not begin at node 1
  Progress progress(Budget{});
  Rng rng(1, 0);
  EXPECT_THROW(local_search(p, order, LocalSearchConfig{}, progress, rng), std::logic_error);
}

}  // namespace
}  // namespace pickopt::solvers
