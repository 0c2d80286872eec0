// Certified lower bounds (lower_bound) and the building blocks bnb shares: closed-tour form, constraint
// propagation, 1-trees, assignments, the symmetric transform, the local search.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "pickopt/core/fruits.hpp"
#include "pickopt/core/tsplib.hpp"
#include "pickopt/solvers/bounds.hpp"
#include "pickopt/solvers/detail/bounds_detail.hpp"
#include "pickopt_test.hpp"
#include "solver_properties.hpp"

namespace pickopt {
namespace {

using namespace pickopt::solvers;
using test::all_route_rules;
using test::brute_force_optimum;
using test::csv_rows;
using test::nearly_symmetric;
using test::random_problem;

// ---------------------------------------------------------------------------------------------------------
// lower_bound

TEST(LowerBound, NeverAboveTheOptimumOnSmallProblems) {
  Rng rng(1);
  int checked = 0;
  for (std::size_t n = 1; n <= 9; ++n)
    for (bool symmetric : {true, false})
      for (const auto& rules : all_route_rules(n)) {
        const SequencingProblem p = random_problem(n, symmetric, rules, 500 + n + 50 * symmetric);
        const double opt = brute_force_optimum(p);
        std::string how;
        const double lb = lower_bound(p, {}, rng, &how);
        EXPECT_LE(lb, opt + 1e-9 * opt) << p.name << " (" << how << ")";
        EXPECT_GE(lb, 0.5 * opt) << p.name << " (" << how << ")";
        if (n <= 3) {
          EXPECT_NEAR(lb, opt, 1e-12 * std::max(1.0, opt)) << p.name;
        }
        ++checked;
      }
  EXPECT_GT(checked, 100);
}

TEST(LowerBound, TsplibCloseToTheOptimum) {
  PICKOPT_REQUIRE_DATA(csv, "tsplib/optima.csv");
  Rng rng(2);
  int checked = 0;
  for (const auto& row : csv_rows(csv)) {
    const int n = std::stoi(row.at("n"));
    if (n > 500) continue;  // larger instances: see PrThousandIsBoundedOnTheCandidateGraph
    PICKOPT_REQUIRE_DATA(file, "tsplib/" + row.at("name") + ".tsp");
    const TsplibInstance inst = read_tsplib(file);
    const SequencingProblem p = make_problem(inst.cost, inst.name);
    std::string how;
    const double lb = lower_bound(p, {}, rng, &how);
    const double opt = std::stod(row.at("optimum"));
    EXPECT_LE(lb, opt) << row.at("name");
    EXPECT_GE(lb, 0.98 * opt) << row.at("name");  // Held–Karp gaps here are 0-1.7 % (kroA100 the largest)
    EXPECT_EQ(lb, std::floor(lb)) << "integral costs give an integral bound";
    EXPECT_NE(how.find("1-tree"), std::string::npos) << how;
    std::printf("[ bound    ] %s: %.0f vs optimum %.0f (gap %.2f %%)\n", row.at("name").c_str(), lb, opt, 100 * (opt - lb) / opt);
    ++checked;
  }
  EXPECT_GE(checked, 11);
}

TEST(LowerBound, PrThousandIsBoundedOnTheCandidateGraph) {
  PICKOPT_REQUIRE_DATA(file, "tsplib/pr1002.tsp");
  const TsplibInstance inst = read_tsplib(file);
  Rng rng(3);
  const double lb = lower_bound(make_problem(inst.cost, inst.name), {}, rng);
  EXPECT_LE(lb, 259045);
  EXPECT_GE(lb, 0.985 * 259045);
}

TEST(LowerBound, OpenPathOptimaAreBounded) {
  PICKOPT_REQUIRE_DATA(csv, "tsplib/open_path_optima.csv");
  Rng rng(4);
  int checked = 0;
  for (const auto& row : csv_rows(csv)) {
    PICKOPT_REQUIRE_DATA(file, "tsplib/" + row.at("name") + ".tsp");
    const TsplibInstance inst = read_tsplib(file);
    const bool free_end = row.at("end") == "free";
    const SequencingProblem p = make_problem(inst.cost, inst.name, std::stoi(row.at("start")) - 1,
                                             free_end ? EndRule::Free : EndRule::Fixed, free_end ? -1 : std::stoi(row.at("end")) - 1);
    const double lb = lower_bound(p, {}, rng);
    const double opt = std::stod(row.at("concorde_path_len"));
    EXPECT_LE(lb, opt) << row.at("name") << " end " << row.at("end");
    EXPECT_GE(lb, 0.98 * opt) << row.at("name") << " end " << row.at("end");
    ++checked;
  }
  EXPECT_GE(checked, 18);
}

TEST(LowerBound, AsymmetricBoundsBelowTheProvenOptimum) {
  Rng rng(5);
  for (int rule = 0; rule < 3; ++rule) {
    const int start = rule == 0 ? -1 : 0;
    const EndRule end = rule == 2 ? EndRule::Free : EndRule::Closed;
    for (const SequencingProblem& p :
         {random_problem(35, false, {start, end, -1, "r"}, 3 + static_cast<unsigned>(rule)), nearly_symmetric(35, 4, start, end)}) {
      const auto r = test::run_builtin("bnb", p, 1);
      ASSERT_TRUE(r.proven_optimal) << p.name;
      std::string how;
      const double lb = lower_bound(p, {}, rng, &how);
      EXPECT_LE(lb, r.cost * (1 + 1e-12)) << p.name << " " << how;
      EXPECT_GE(lb, 0.9 * r.cost) << p.name << " " << how;
      // at least as strong as the assignment bound
      const ClosedTourForm f = closed_tour_form(p);
      const Assignment ap = solve_assignment(f, initial_states(f));
      EXPECT_GE(lb, certified(ap.value, p.integral)) << p.name;
    }
  }
}

TEST(LowerBound, ATinyBudgetStillGivesAValidBound) {
  const SequencingProblem p = random_problem(60, true, {}, 8);
  const auto r = test::run_builtin("bnb", p, 1);
  ASSERT_TRUE(r.proven_optimal);
  Budget b;
  b.max_evaluations = 50;
  Rng rng_weak(6), rng_full(6);
  const double weak = lower_bound(p, b, rng_weak);
  const double full = lower_bound(p, {}, rng_full);
  EXPECT_LE(weak, r.cost);
  EXPECT_LE(weak, full + 1e-9);
  EXPECT_LE(full, r.cost + 1e-9);
}

TEST(LowerBound, TheIncumbentSearchDrawsFromTheCallersStream) {
  const SequencingProblem p = random_problem(40, true, {}, 12);
  Rng a(21, 3), b(21, 3);
  const double first = lower_bound(p, {}, a);
  EXPECT_EQ(first, lower_bound(p, {}, b)) << "the same stream gives the same bound";
  Rng untouched(21, 3);
  EXPECT_NE(a.next_u64(), untouched.next_u64()) << "the incumbent's kicks drew from the caller's stream";
}

// ---------------------------------------------------------------------------------------------------------
// building blocks

TEST(ClosedTourForm, RoutesRoundTripWithEqualCost) {
  for (bool symmetric : {true, false})
    for (const auto& rules : all_route_rules(7)) {
      const SequencingProblem p = random_problem(7, symmetric, rules, 21);
      const ClosedTourForm f = closed_tour_form(p);
      EXPECT_EQ(f.n, static_cast<int>(p.n) + (p.closed() ? 0 : 1)) << p.name;
      const std::vector<int> route = greedy_route(p);
      ASSERT_EQ(route_violation(p, route), "") << p.name;
      std::vector<int> tour = tour_from_route(f, route);
      EXPECT_TRUE(has_required(f, tour)) << p.name;
      EXPECT_NEAR(tour_cost(f, tour), route_cost(p, route), 1e-12) << p.name;
      std::rotate(tour.begin(), tour.begin() + 3, tour.end());  // any rotation of the cycle
      if (symmetric) std::reverse(tour.begin(), tour.end());    // and, when symmetric, either direction
      const std::vector<int> back = route_from_tour(f, p, tour);
      EXPECT_EQ(route_violation(p, back), "") << p.name;
      EXPECT_NEAR(route_cost(p, back), route_cost(p, route), 1e-9) << p.name;
    }
}

TEST(Propagation, DetectsDegreeAndSubtourConflicts) {
  const int n = 6;
  EdgeStates s(n * n, kFree);
  for (int i = 0; i < n; ++i) s[static_cast<std::size_t>(i * n + i)] = kExcluded;
  auto set = [&](EdgeStates& st, int i, int j, char v) { st[static_cast<std::size_t>(i * n + j)] = st[static_cast<std::size_t>(j * n + i)] = v; };
  EdgeStates three = s;  // three included edges at node 0
  set(three, 0, 1, kIncluded), set(three, 0, 2, kIncluded), set(three, 0, 3, kIncluded);
  EXPECT_FALSE(propagate_symmetric(n, three));
  EdgeStates cycle = s;  // a closed subtour 0-1-2
  set(cycle, 0, 1, kIncluded), set(cycle, 1, 2, kIncluded), set(cycle, 2, 0, kIncluded);
  EXPECT_FALSE(propagate_symmetric(n, cycle));
  EdgeStates path = s;  // the path 0-1-2 cannot be closed early; node 1 loses its other edges
  set(path, 0, 1, kIncluded), set(path, 1, 2, kIncluded);
  ASSERT_TRUE(propagate_symmetric(n, path));
  EXPECT_EQ(path[0 * n + 2], kExcluded);
  EXPECT_EQ(path[1 * n + 4], kExcluded);
  EdgeStates forced = s;  // node 5 with only two usable edges keeps both
  for (int j = 0; j < 3; ++j) set(forced, 5, j, kExcluded);
  ASSERT_TRUE(propagate_symmetric(n, forced));
  EXPECT_EQ(forced[5 * n + 3], kIncluded);
  EXPECT_EQ(forced[5 * n + 4], kIncluded);
  EdgeStates arcs = s;  // asymmetric: arcs 0->1 and 1->0 make a 2-cycle
  arcs[0 * n + 1] = kIncluded;
  arcs[1 * n + 0] = kIncluded;
  EXPECT_FALSE(propagate_asymmetric(n, arcs));
  EdgeStates one = s;
  one[0 * n + 1] = kIncluded;
  ASSERT_TRUE(propagate_asymmetric(n, one));
  EXPECT_EQ(one[0 * n + 2], kExcluded);  // one arc out of 0
  EXPECT_EQ(one[3 * n + 1], kExcluded);  // one arc into 1
  EXPECT_EQ(one[1 * n + 0], kExcluded);  // no 2-cycle
}

TEST(Assignment, MatchesEnumerationOfPermutations) {
  for (std::uint64_t seed = 0; seed < 5; ++seed) {
    const SequencingProblem p = random_problem(7, false, {}, 40 + seed);
    const ClosedTourForm f = closed_tour_form(p);
    const Assignment a = solve_assignment(f, initial_states(f));
    ASSERT_TRUE(a.feasible);
    std::vector<int> perm(7);
    std::iota(perm.begin(), perm.end(), 0);
    double best = 1e300;
    do {
      bool fixed_point = false;
      double c = 0;
      for (int i = 0; i < 7; ++i) fixed_point |= perm[static_cast<std::size_t>(i)] == i, c += p.c(i, perm[static_cast<std::size_t>(i)]);
      if (!fixed_point) best = std::min(best, c);
    } while (std::next_permutation(perm.begin(), perm.end()));
    EXPECT_NEAR(a.value, best, 1e-9);
    double duals = 0;  // dual feasibility and strong duality
    for (int i = 0; i < 7; ++i) {
      duals += a.u[static_cast<std::size_t>(i)] + a.v[static_cast<std::size_t>(i)];
      for (int j = 0; j < 7; ++j)
        if (i != j) {
          EXPECT_GE(p.c(i, j) - a.u[static_cast<std::size_t>(i)] - a.v[static_cast<std::size_t>(j)], -1e-9);
        }
    }
    EXPECT_NEAR(duals, a.value, 1e-9);
  }
}

TEST(SymmetricTransform, ToursCorrespondWithEqualCost) {
  const SequencingProblem p = random_problem(8, false, {2, EndRule::Free, -1, "free+start"}, 5);
  const ClosedTourForm f = closed_tour_form(p);
  const SymmetricTransform t = symmetric_transform(f, initial_states(f));
  ASSERT_EQ(t.form.n, 2 * f.n);
  const std::vector<int> tour = tour_from_route(f, greedy_route(p));
  std::vector<int> t2;
  for (int v : tour) t2.push_back(v), t2.push_back(f.n + v);
  EXPECT_NEAR(tour_cost(t.form, t2), tour_cost(f, tour), 1e-12);
  std::reverse(t2.begin(), t2.end());  // either direction of the symmetric tour maps back to the same tour
  const std::vector<int> back = tour_from_transform(f.n, t2);
  EXPECT_NEAR(tour_cost(f, back), tour_cost(f, tour), 1e-12);
  EXPECT_TRUE(has_required(f, back));
}

TEST(OneTree, BoundsEveryTourAndMarksToursOfDegreeTwo) {
  const SequencingProblem p = random_problem(9, true, {}, 13);
  const ClosedTourForm f = closed_tour_form(p);
  const EdgeStates st = initial_states(f);
  OneTree t;
  ASSERT_TRUE(min_one_tree(f, st, std::vector<double>(9, 0.0), t));
  EXPECT_LE(t.value, brute_force_optimum(p));
  EXPECT_EQ(std::accumulate(t.degree.begin(), t.degree.end(), 0), 18);  // n edges
  const AscentResult r = lagrangian_ascent(f, st, std::vector<double>(9, 0.0), 1e9, 1e300, {}, nullptr);
  EXPECT_LE(r.bound, brute_force_optimum(p) + 1e-9);
  EXPECT_GE(r.bound, t.value);
  if (r.status == AscentStatus::Tour) {
    EXPECT_NEAR(r.bound, brute_force_optimum(p), 1e-9);
  }
}

// min_one_tree (dense Prim on the matrix) and the ascent's own 1-tree (Prim on a candidate graph, one iteration of
// lagrangian_ascent) agree on the Lagrangian value, with included and excluded edges and random penalties, and the
// dense tree has n edges with the special node of degree 2.
TEST(OneTree, DenseTreeEqualsTheCandidateGraphTree) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const test::RouteRules rules = seed % 2 ? test::RouteRules{} : test::RouteRules{2, EndRule::Fixed, 7, "start+end"};
    const SequencingProblem p = random_problem(30, true, rules, seed);
    const ClosedTourForm f = closed_tour_form(p);
    EdgeStates st = initial_states(f);
    Rng rng(seed, 5);
    std::vector<double> pi(static_cast<std::size_t>(f.n));
    for (double& v : pi) v = rng.uniform(-20.0, 20.0);
    const auto at = [&](std::uint32_t i, std::uint32_t j) -> char& { return st[std::size_t{i} * static_cast<std::size_t>(f.n) + j]; };
    for (int k = 0; k < 40; ++k) {  // exclude some free edges (a node keeps most of its 30)
      const std::uint32_t i = rng.below(static_cast<std::uint32_t>(f.n)), j = rng.below(static_cast<std::uint32_t>(f.n));
      if (i != j && at(i, j) == kFree) at(i, j) = at(j, i) = kExcluded;
    }
    OneTree t;
    ASSERT_TRUE(min_one_tree(f, st, pi, t));
    AscentSettings one;
    one.max_iterations = 1;
    const AscentResult r = lagrangian_ascent(f, st, pi, 1e18, 1e300, one, nullptr);
    ASSERT_NE(r.status, AscentStatus::Infeasible);
    EXPECT_NEAR(t.value, r.bound, 1e-9 * std::max(1.0, std::abs(r.bound))) << seed;
    EXPECT_EQ(std::accumulate(t.degree.begin(), t.degree.end(), 0), 2 * f.n) << seed;
    EXPECT_EQ(t.degree[static_cast<std::size_t>(t.special)], 2) << seed;
  }
}

TEST(ImproveTour, KeepsRequiredEdgesAndNeverWorsens) {
  for (bool symmetric : {true, false})
    for (const auto& rules : all_route_rules(40)) {
      const SequencingProblem p = random_problem(40, symmetric, rules, 60 + symmetric);
      const ClosedTourForm f = closed_tour_form(p);
      std::vector<int> tour = tour_from_route(f, greedy_route(p));
      const double before = tour_cost(f, tour);
      Rng rng(1, 0);
      const double after = improve_tour(f, tour, rng, 200, nullptr);
      EXPECT_LE(after, before) << p.name;
      EXPECT_NEAR(after, tour_cost(f, tour), 1e-9) << p.name;
      EXPECT_TRUE(has_required(f, tour)) << p.name;
      EXPECT_EQ(route_violation(p, route_from_tour(f, p, tour)), "") << p.name;
    }
}

}  // namespace
}  // namespace pickopt
