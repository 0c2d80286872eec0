// Exact solvers held-karp and bnb: brute-force agreement on small instances (every start/end rule, symmetric
// and asymmetric), published TSPLIB optima (closed and open paths), refusals and budget behaviour.
#include <gtest/gtest.h>

#include <map>

#include "pickopt/core/errors.hpp"
#include "pickopt/core/fruits.hpp"
#include "pickopt/core/tsplib.hpp"
#include "pickopt/solvers/bounds.hpp"
#include "pickopt/solvers/exact.hpp"
#include "pickopt/solvers/local_search.hpp"
#include "pickopt_test.hpp"
#include "solver_properties.hpp"

namespace pickopt {
namespace {

using solvers::Budget;
using solvers::SolverResult;
using solvers::Termination;
using test::all_route_rules;
using test::brute_force_optimum;
using test::csv_rows;
using test::nearly_symmetric;
using test::is_valid_result;
using test::random_problem;
using test::run_builtin;

SequencingProblem tsplib_problem(const std::string& path, int start = -1, EndRule end = EndRule::Closed, int end_node = -1) {
  const TsplibInstance inst = read_tsplib(path);
  return make_problem(inst.cost, inst.name, start, end, end_node, inst.labels);
}

SequencingProblem fruit_problem(std::size_t n, std::uint64_t seed, int start = -1, EndRule end = EndRule::Closed) {
  const auto fruits = generate_fruits_disc(n, 0.8, 0.6, seed);  // Zhang et al. 2024 section 4.1 setting
  std::vector<Eigen::Vector3d> pts;
  for (const auto& f : fruits) pts.push_back(f.position_m);
  return make_problem(std::make_shared<EuclideanCost>(pts, 2), "fruits" + std::to_string(n), start, end);
}

// ---------------------------------------------------------------------------------------------------------
// brute force agreement

class ExactVsBruteForce : public ::testing::TestWithParam<std::string> {};

TEST_P(ExactVsBruteForce, EqualsEnumerationOnEveryRule) {
  const std::string solver = GetParam();
  int checked = 0;
  for (std::size_t n = 1; n <= 9; ++n)
    for (bool symmetric : {true, false})
      for (const auto& rules : all_route_rules(n)) {
        if (rules.end == EndRule::Fixed && (rules.end_node == rules.start || n < 2)) continue;
        const int seeds = n <= 7 ? 3 : 1;
        for (int seed = 0; seed < seeds; ++seed) {
          const SequencingProblem p = random_problem(n, symmetric, rules, 1000 * n + 10 * static_cast<unsigned>(seed) + symmetric);
          const double opt = brute_force_optimum(p);
          const SolverResult r = run_builtin(solver, p, 7);
          ASSERT_TRUE(is_valid_result(p, r)) << p.name;
          EXPECT_NEAR(r.cost, opt, 1e-9 * std::max(1.0, opt)) << solver << " on " << p.name << " seed " << seed;
          EXPECT_TRUE(r.proven_optimal) << p.name;
          EXPECT_EQ(r.termination, Termination::ProvenOptimal) << p.name;
          EXPECT_NEAR(r.lower_bound, r.cost, 1e-9 * std::max(1.0, opt)) << p.name;
          ++checked;
        }
      }
  EXPECT_GT(checked, 200);
}

// Every registered exact solver: a newly registered one is held to the brute-force optimum too.
INSTANTIATE_TEST_SUITE_P(Exact, ExactVsBruteForce, ::testing::ValuesIn(test::builtin_solvers(test::is_exact)),
                         [](const auto& tp) { return test::param_name(tp.param); });

TEST(Exact, TheShippedExactSolversAreRegisteredAsExact) {
  EXPECT_EQ(test::builtin_solvers(test::is_exact), (std::vector<std::string>{"held-karp", "bnb", "auto"}));
}

TEST(HeldKarp, AgreesWithBnbOnMediumInstances) {
  for (bool symmetric : {true, false})
    for (const auto& rules : all_route_rules(14)) {
      const SequencingProblem p = random_problem(14, symmetric, rules, 77 + symmetric);
      const SolverResult hk = run_builtin("held-karp", p, 1);
      const SolverResult bb = run_builtin("bnb", p, 1);
      ASSERT_TRUE(is_valid_result(p, hk));
      ASSERT_TRUE(is_valid_result(p, bb));
      EXPECT_NEAR(hk.cost, bb.cost, 1e-9 * hk.cost) << p.name;
      EXPECT_TRUE(bb.proven_optimal) << p.name;
    }
}

// ---------------------------------------------------------------------------------------------------------
// refusals, budgets, determinism

TEST(HeldKarp, RefusesLargeProblemsNamingTheLimit) {
  const SequencingProblem p = fruit_problem(40, 3);
  try {
    run_builtin("held-karp", p, 1);
    FAIL() << "held-karp accepted n = 40";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("n = 40"), std::string::npos) << what;
    EXPECT_NE(what.find("GiB"), std::string::npos) << what;
    EXPECT_NE(what.find("bnb"), std::string::npos) << what;
  }
  // the memory limit alone also refuses: n = 20 needs 2^19 * 19 * 8 bytes = 76 MiB
  EXPECT_THROW(run_builtin("held-karp", fruit_problem(20, 3), 1, test::settings_of({"max_memory_gib=0.05"})), InputError);
  EXPECT_THROW(run_builtin("held-karp", fruit_problem(20, 3), 1, test::settings_of({"max_n=31"})), InputError);
  EXPECT_THROW(run_builtin("bnb", fruit_problem(20, 3), 1, test::settings_of({"branching=widest"})), InputError);
}

TEST(HeldKarp, SolvesTwentyFruitsClosedAndOpen) {
  for (EndRule end : {EndRule::Closed, EndRule::Free}) {
    const SequencingProblem p = fruit_problem(18, 11, 0, end);
    const SolverResult hk = run_builtin("held-karp", p, 1);
    const SolverResult bb = run_builtin("bnb", p, 1);
    ASSERT_TRUE(is_valid_result(p, hk));
    EXPECT_NEAR(hk.cost, bb.cost, 1e-9 * hk.cost);
    EXPECT_EQ(hk.metrics.at("states"), std::ldexp(1.0, 17) * 17);
  }
}

TEST(Bnb, TimeLimitReturnsValidRouteWithProvenGap) {
  for (bool symmetric : {true, false}) {
    SequencingProblem p = symmetric ? fruit_problem(250, 5) : nearly_symmetric(200, 99);
    Budget b;
    b.max_time_s = 0.05;
    const SolverResult r = run_builtin("bnb", p, 3, {}, b);
    ASSERT_TRUE(is_valid_result(p, r));
    EXPECT_TRUE(std::isfinite(r.lower_bound));
    EXPECT_LE(r.lower_bound, r.cost);
    EXPECT_GT(r.lower_bound, 0.5 * r.cost);
    // speed-independent: a machine fast enough to finish has a proof, any other stopped on the time limit
    if (r.proven_optimal) {
      EXPECT_NEAR(r.lower_bound, r.cost, 1e-9 * r.cost);
    } else {
      EXPECT_EQ(r.termination, Termination::MaxTime);
      EXPECT_GT(r.metrics.at("gap_to_bound"), 0);
    }
  }
}

TEST(Bnb, EvaluationLimitStopsTheSearch) {
  const SequencingProblem p = fruit_problem(60, 21);
  Budget b;
  b.max_evaluations = 2000;
  const SolverResult r = run_builtin("bnb", p, 3, {}, b);
  ASSERT_TRUE(is_valid_result(p, r));
  EXPECT_EQ(r.termination, Termination::MaxEvaluations);
  EXPECT_LE(r.lower_bound, r.cost);
}

// solve_from: the caller's route as the first incumbent (no incumbent search of bnb's own) proves the same optimum,
// on every rule, symmetric and asymmetric, from a poor (random) route too; an invalid route is a programming error.
TEST(Bnb, SolveFromAGivenRouteProvesTheSameOptimum) {
  for (bool sym : {true, false})
    for (const auto& rules : all_route_rules(14)) {
      const SequencingProblem p = random_problem(14, sym, rules, 61 + (sym ? 1u : 0u));
      Rng rng(4, 0);
      const std::vector<int> start = solvers::random_route(p, rng);
      const SolverResult from = solvers::BranchAndBoundSolver({}).solve_from(p, Budget{}, rng, start);
      ASSERT_TRUE(is_valid_result(p, from)) << p.name;
      EXPECT_TRUE(from.proven_optimal) << p.name;
      EXPECT_NEAR(from.cost, run_builtin("held-karp", p, 1).cost, 1e-9 * from.cost) << p.name;
    }
  const SequencingProblem p = random_problem(10, true, {-1, EndRule::Closed, -1, "closed"}, 3);
  Rng rng(1, 0);
  EXPECT_THROW(solvers::BranchAndBoundSolver({}).solve_from(p, Budget{}, rng, {0, 1, 2}), std::logic_error);
}

TEST(Bnb, AsymmetricBoundsAgreeAndProve) {
  for (int rule = 0; rule < 3; ++rule) {
    const int start = rule == 0 ? -1 : 3;
    const EndRule end = rule == 2 ? EndRule::Fixed : (rule == 1 ? EndRule::Free : EndRule::Closed);
    SequencingProblem p = nearly_symmetric(18, 7 + static_cast<unsigned>(rule), start, EndRule::Closed);
    p = make_problem(p.model, p.name, start, end, end == EndRule::Fixed ? 11 : -1);
    const SolverResult a = run_builtin("bnb", p, 1, test::settings_of({"asymmetric_bound=assignment"}));
    const SolverResult t = run_builtin("bnb", p, 1, test::settings_of({"asymmetric_bound=1-tree"}));
    const SolverResult h = run_builtin("held-karp", p, 1);
    ASSERT_TRUE(is_valid_result(p, a));
    ASSERT_TRUE(is_valid_result(p, t));
    EXPECT_TRUE(a.proven_optimal && t.proven_optimal);
    EXPECT_NEAR(a.cost, h.cost, 1e-9 * h.cost) << "rule " << rule;
    EXPECT_NEAR(t.cost, h.cost, 1e-9 * h.cost) << "rule " << rule;
  }
  for (std::size_t n : {40u, 60u}) {  // the energy-like case (independent directions) and the nearly symmetric one
    const SequencingProblem indep = random_problem(n, false, {0, EndRule::Free, -1, "free+start"}, 31);
    const SequencingProblem near = nearly_symmetric(n, 32);
    for (const SequencingProblem* p : {&indep, &near}) {
      const SolverResult r = run_builtin("bnb", *p, 1);
      ASSERT_TRUE(is_valid_result(*p, r));
      EXPECT_TRUE(r.proven_optimal) << p->name;
      std::printf("[ bnb      ] asymmetric %s n = %zu: %.0f nodes, %.3f s (%s)\n", p->name.c_str(), n, r.metrics.at("nodes"),
                  r.runtime_s, r.message.c_str());
    }
  }
}

TEST(Bnb, TargetCostStopsWithTheBoundSoFar) {
  const SequencingProblem p = fruit_problem(60, 1);
  const SolverResult full = run_builtin("bnb", p, 1);
  ASSERT_TRUE(full.proven_optimal);
  Budget b;
  b.target_cost = full.cost * 1.5;  // the first incumbent already meets it
  const SolverResult r = run_builtin("bnb", p, 1, {}, b);
  ASSERT_TRUE(is_valid_result(p, r));
  EXPECT_EQ(r.termination, Termination::TargetReached);
  EXPECT_LE(r.cost, b.target_cost);
  EXPECT_FALSE(r.proven_optimal);
  EXPECT_LE(r.lower_bound, full.cost);
}

TEST(HeldKarp, BudgetStopReturnsAValidUnprovenRoute) {
  const SequencingProblem p = random_problem(16, false, {2, EndRule::Free, -1, "free+start"}, 12);
  Budget b;
  b.max_evaluations = 1000;
  const SolverResult r = run_builtin("held-karp", p, 1, {}, b);
  ASSERT_TRUE(is_valid_result(p, r));
  EXPECT_EQ(r.termination, Termination::MaxEvaluations);
  EXPECT_FALSE(r.proven_optimal);
  EXPECT_FALSE(std::isfinite(r.lower_bound));
}

TEST(Bnb, SameSeedSameResult) {
  const SequencingProblem p = random_problem(30, false, {0, EndRule::Free, -1, "free+start"}, 4);
  EXPECT_TRUE(test::same_result(run_builtin("bnb", p, 5), run_builtin("bnb", p, 5)));
}

// ---------------------------------------------------------------------------------------------------------
// fruits in Zhang's setting and TSPLIB optima

TEST(Bnb, ProvesRandomFruitSets) {
  for (std::size_t n : {20u, 40u, 60u})
    for (std::uint64_t seed : {1u, 2u, 3u}) {
      const SequencingProblem p = fruit_problem(n, seed);
      const SolverResult r = run_builtin("bnb", p, seed);
      ASSERT_TRUE(is_valid_result(p, r));
      EXPECT_TRUE(r.proven_optimal) << "n = " << n << " seed " << seed;
      std::printf("[ bnb      ] fruits n = %zu seed %llu: cost %.6f m, %.0f nodes, %.3f s\n", n,
                  static_cast<unsigned long long>(seed), r.cost, r.metrics.at("nodes"), r.runtime_s);
      if (n == 20) {
        const SolverResult hk = run_builtin("held-karp", p, 1);
        EXPECT_NEAR(hk.cost, r.cost, 1e-9 * r.cost);
      }
    }
}

TEST(Bnb, ReachesPublishedTsplibOptima) {
  PICKOPT_REQUIRE_DATA(csv, "tsplib/optima.csv");
  int proved = 0;
  for (const auto& row : csv_rows(csv)) {
    if (std::stoi(row.at("n")) > 100) continue;
    PICKOPT_REQUIRE_DATA(file, "tsplib/" + row.at("name") + ".tsp");
    const SequencingProblem p = tsplib_problem(file);
    const SolverResult r = run_builtin("bnb", p, 1);
    ASSERT_TRUE(is_valid_result(p, r));
    EXPECT_TRUE(r.proven_optimal) << row.at("name");
    EXPECT_EQ(r.cost, std::stod(row.at("optimum"))) << row.at("name");
    proved += r.proven_optimal;
    std::printf("[ bnb      ] %s: %.0f (optimum %s), %.0f nodes, %.3f s\n", row.at("name").c_str(), r.cost,
                row.at("optimum").c_str(), r.metrics.at("nodes"), r.runtime_s);
  }
  EXPECT_GE(proved, 6);
}

TEST(Bnb, ReachesPublishedOpenPathOptima) {
  PICKOPT_REQUIRE_DATA(csv, "tsplib/open_path_optima.csv");
  int proved = 0;
  for (const auto& row : csv_rows(csv)) {
    const int n = std::stoi(row.at("n"));
    if (n > 100) continue;
    PICKOPT_REQUIRE_DATA(file, "tsplib/" + row.at("name") + ".tsp");
    const bool free_end = row.at("end") == "free";
    const int start = std::stoi(row.at("start")) - 1;
    const SequencingProblem p = tsplib_problem(file, start, free_end ? EndRule::Free : EndRule::Fixed,
                                               free_end ? -1 : std::stoi(row.at("end")) - 1);
    const SolverResult r = run_builtin("bnb", p, 1);
    ASSERT_TRUE(is_valid_result(p, r));
    EXPECT_TRUE(r.proven_optimal) << row.at("name") << " end " << row.at("end");
    EXPECT_EQ(r.cost, std::stod(row.at("concorde_path_len"))) << row.at("name") << " end " << row.at("end");
    proved += r.proven_optimal;
    std::printf("[ bnb      ] %s start 1 end %s: %.0f (optimum %s), %.0f nodes, %.3f s\n", row.at("name").c_str(),
                row.at("end").c_str(), r.cost, row.at("concorde_path_len").c_str(), r.metrics.at("nodes"), r.runtime_s);
  }
  EXPECT_GE(proved, 8);
}

}  // namespace
}  // namespace pickopt
