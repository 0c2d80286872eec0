// Issue 13, the `auto` solver (solvers/auto_solver.hpp): its size rule (held-karp, bnb, iterated local search with a
// lower bound), proofs where it promises them, a certified gap beyond, the default time limit when the budget has
// none, reproducibility from the seed, and TSPLIB optima.
#include <gmock/gmock.h>

#include "pickopt/core/fruits.hpp"
#include "pickopt/core/tsplib.hpp"
#include "pickopt/solvers/bounds.hpp"
#include "pickopt_test.hpp"
#include "solver_properties.hpp"

namespace pickopt {
namespace {

using ::testing::HasSubstr;
using solvers::SolverResult;
using test::is_valid_result;
using test::run_builtin;
using test::settings_of;

SequencingProblem disc(std::size_t n, std::uint64_t seed) {
  std::vector<Eigen::Vector3d> pts;
  for (const auto& f : generate_fruits_disc(n, 0.8, 0.6, seed)) pts.push_back(f.position_m);
  return make_problem(std::make_shared<EuclideanCost>(pts, 2), "disc" + std::to_string(n));
}

double bnb_cost(const SequencingProblem& p) {
  const SolverResult r = run_builtin("bnb", p, 1);
  EXPECT_TRUE(r.proven_optimal) << p.name;
  return r.cost;
}

TEST(Auto, SmallProblemsAreHeldKarpOptima) {
  const auto p = disc(11, 1);
  const SolverResult r = run_builtin("auto", p, 1);
  ASSERT_TRUE(is_valid_result(p, r));
  EXPECT_TRUE(r.proven_optimal);
  EXPECT_THAT(r.message, HasSubstr("held-karp"));
  EXPECT_NEAR(r.cost, run_builtin("held-karp", p, 1).cost, 1e-12);
}

TEST(Auto, MidSizeProblemsAreProvenByBnb) {
  for (std::size_t n : {20u, 35u, 60u}) {
    const auto p = disc(n, n);
    const SolverResult r = run_builtin("auto", p, 3);
    ASSERT_TRUE(is_valid_result(p, r));
    EXPECT_TRUE(r.proven_optimal) << n << ": " << r.message;
    EXPECT_THAT(r.message, HasSubstr("bnb"));
    EXPECT_NEAR(r.cost, run_builtin("bnb", p, 3).cost, 1e-9 * r.cost) << n;
  }
}

TEST(Auto, ProvesPublishedTsplibOptimaUpToSixtyNodes) {
  PICKOPT_REQUIRE_DATA(csv, "tsplib/optima.csv");
  for (const auto& row : test::csv_rows(csv)) {
    if (std::stoi(row.at("n")) > 60) continue;
    PICKOPT_REQUIRE_DATA(file, "tsplib/" + row.at("name") + ".tsp");
    const TsplibInstance inst = read_tsplib(file);
    const SequencingProblem p = make_problem(inst.cost, inst.name, -1, EndRule::Closed, -1, inst.labels);
    const SolverResult r = run_builtin("auto", p, 1);
    EXPECT_EQ(r.cost, std::stod(row.at("optimum"))) << row.at("name");
    EXPECT_TRUE(r.proven_optimal) << row.at("name");
  }
}

// The quality target (<= 0.5 % above the optimum) beyond bnb's range, at the defaults; the time limit is
// lifted so that the kick count, not the machine's speed, ends each trial (then the route is reproducible).
// Measured at the defaults (one run each): lin318 0.00 %, pcb442 0.03 %, d493 0.02 %.
TEST(Auto, TsplibBeyondProofRangeIsWithinHalfAPercent) {
  PICKOPT_REQUIRE_DATA(csv, "tsplib/optima.csv");
  for (const auto& row : test::csv_rows(csv)) {
    const std::string name = row.at("name");
    if (name != "lin318" && name != "pcb442" && name != "d493") continue;
    PICKOPT_REQUIRE_DATA(file, "tsplib/" + name + ".tsp");
    const TsplibInstance inst = read_tsplib(file);
    const SequencingProblem p = make_problem(inst.cost, inst.name, -1, EndRule::Closed, -1, inst.labels);
    const SolverResult r = run_builtin("auto", p, 1, settings_of({"default_time_s=10000"}));
    ASSERT_TRUE(is_valid_result(p, r));
    const double opt = std::stod(row.at("optimum"));
    EXPECT_LE(r.cost, opt * 1.005) << name << ": " << 100 * (r.cost - opt) / opt << " %";
    EXPECT_LE(r.lower_bound, opt) << name;
  }
}

TEST(Auto, LargeProblemsGetIteratedLocalSearchAndACertifiedGap) {
  const auto p = disc(220, 5);
  const SolverResult r = run_builtin("auto", p, 2, settings_of({"prove_max_n=150", "kicks_per_node=20"}));
  ASSERT_TRUE(is_valid_result(p, r));
  EXPECT_THAT(r.message, HasSubstr("iterated local search"));
  ASSERT_TRUE(std::isfinite(r.lower_bound));
  EXPECT_LE(r.lower_bound, r.cost + 1e-9);
  EXPECT_LT(r.metrics.at("gap_to_bound"), 0.05) << "1-tree bounds of random Euclidean tours are within ~1 % of the optimum";
  // the kicks cap, not the time, ended the search: the same seed gives the same route
  EXPECT_EQ(run_builtin("auto", p, 2, settings_of({"prove_max_n=150", "kicks_per_node=20"})).order, r.order);
}

// Opted in (proof_evaluations_per_node), a problem beyond prove_max_n gets a bnb attempt from the search's route
// within an evaluation budget: fruit along trellis wires and in bunches are proven (measured: a few thousand
// evaluations); at the default (0) the same runs report the lower bound's certified gap only.
TEST(Auto, OptInProofAttemptProvesStructuredOrchardsBeyondProveMaxN) {
  auto problem_of = [](const std::vector<Fruit>& fruits, const std::string& name) {
    std::vector<Eigen::Vector3d> pts;
    for (const auto& f : fruits) pts.push_back(f.position_m);
    return make_problem(std::make_shared<EuclideanCost>(pts, 3), name);
  };
  const std::vector<SequencingProblem> problems{
      problem_of(generate_fruits_trellis(120, 4, 1.2, 0.6, 0.6, 0.25, 0.02, 1), "trellis120"),
      problem_of(generate_fruits_clusters(100, 10, 0.8, 0.08, 0.6, 1), "clusters100")};
  for (const auto& p : problems) {
    const SolverResult plain = run_builtin("auto", p, 1);
    const SolverResult tried = run_builtin("auto", p, 1, settings_of({"proof_evaluations_per_node=50"}));
    ASSERT_TRUE(is_valid_result(p, tried)) << p.name;
    EXPECT_THAT(plain.message, HasSubstr("held-karp 1-tree")) << p.name;
    EXPECT_THAT(tried.message, HasSubstr("then bnb from its route")) << p.name;
    EXPECT_TRUE(tried.proven_optimal) << p.name << ": " << tried.message;
    EXPECT_LE(tried.cost, plain.cost + 1e-12) << p.name;
    EXPECT_LE(tried.metrics.at("proof_evaluations"), 50.0 * static_cast<double>(p.n) + 2000) << p.name;  // one node of slack
    EXPECT_NEAR(bnb_cost(p), tried.cost, 1e-9 * tried.cost) << p.name;
  }
}

TEST(Auto, WithoutATimeLimitItsDefaultBoundsTheRun) {
  // bnb asked to prove 200 nodes in 20 ms: whatever it reaches, the route is valid and the bound certified
  const auto p = disc(200, 9);
  const SolverResult r = run_builtin("auto", p, 4, settings_of({"prove_max_n=300", "default_time_s=0.02"}));
  ASSERT_TRUE(is_valid_result(p, r));
  if (!r.proven_optimal) {
    ASSERT_TRUE(std::isfinite(r.lower_bound)) << r.message;
    EXPECT_LE(r.lower_bound, r.cost + 1e-9);
  }
  EXPECT_THAT(r.message, HasSubstr("bnb"));
}

TEST(Auto, AsymmetricCostsUseTheirOwnLimitAndAreProvenWhenSmall) {
  const auto p = test::random_problem(40, false, {-1, EndRule::Closed, -1, "closed"}, 77);
  const SolverResult r = run_builtin("auto", p, 1);
  ASSERT_TRUE(is_valid_result(p, r));
  EXPECT_TRUE(r.proven_optimal) << r.message;
  EXPECT_THAT(r.message, HasSubstr("prove_max_n_asym"));
}

// Beyond prove_max_n_asym the first trial starts from the optimal assignment patched into one route (the `ls` start
// init = assignment), not from nearest neighbour; symmetric costs keep the nearest-neighbour start.
TEST(Auto, AsymmetricTrialsStartFromThePatchedAssignment) {
  for (bool sym : {false, true}) {
    const auto p = test::random_problem(80, sym, {-1, EndRule::Closed, -1, "closed"}, 78);
    const SolverResult r = run_builtin("auto", p, 1);
    ASSERT_TRUE(is_valid_result(p, r));
    const SolverResult a = run_builtin("ls", p, 1, settings_of({"init=assignment", "kicks=0"}));
    const SolverResult nn = run_builtin("ls", p, 1, settings_of({"kicks=0"}));
    ASSERT_NE(a.metrics.at("initial_cost"), nn.metrics.at("initial_cost"));
    EXPECT_EQ(r.metrics.at("initial_cost"), (sym ? nn : a).metrics.at("initial_cost")) << (sym ? "sym" : "asym");
  }
}

}  // namespace
}  // namespace pickopt
