// The plugin interface itself: registration, option validation, capability refusal, failures recorded.
#include <gmock/gmock.h>

#include "pickopt/core/errors.hpp"
#include "pickopt/solvers/solver.hpp"
#include "solver_properties.hpp"

namespace pickopt::solvers {
namespace {

using ::testing::HasSubstr;

struct ToyOptions {
  double scale = 1.0;
  bool fail = false;
  static const OptionTable<ToyOptions>& table() {
    static const OptionTable<ToyOptions> t = [] {
      OptionTable<ToyOptions> tab;
      tab.real("scale", &ToyOptions::scale, OptionTable<ToyOptions>::open(0), OptionTable<ToyOptions>::closed(10), "a scale");
      tab.boolean("fail", &ToyOptions::fail, "throw inside solve()");
      return tab;
    }();
    return t;
  }
  void validate() const {}
};

// A symmetric-only solver that returns the identity route.
class ToySolver final : public Solver {
 public:
  using Options = ToyOptions;
  static constexpr const char* kName = "toy";
  static constexpr const char* kSummary = "identity route (test only)";
  static Capabilities capabilities() { return {false, false, false}; }
  explicit ToySolver(Options o) : o_(o) {}
  SolverResult solve(const SequencingProblem& p, const Budget& budget, Rng&) const override {
    if (o_.fail) throw std::runtime_error("boom");
    Progress progress(budget);
    std::vector<int> order(p.n);
    for (std::size_t i = 0; i < p.n; ++i) order[i] = static_cast<int>(i);
    progress.count();
    return progress.finish(order, route_cost(p, order));
  }

 private:
  Options o_;
};

SequencingProblem matrix_problem(bool symmetric) {
  auto m = test::random_cost_matrix(5, symmetric, 3);
  return make_problem(std::make_shared<MatrixCost>(5, m), "m5");
}

TEST(SolverRegistry, RegistersListsAndCreatesByName) {
  SolverRegistry r;
  r.add<ToySolver>();
  ASSERT_EQ(r.list().size(), 1u);
  EXPECT_EQ(r.list()[0].name, "toy");
  ASSERT_EQ(r.info("toy").options.size(), 2u);
  EXPECT_EQ(r.info("toy").options[0].allowed, "(0, 10]");
  EXPECT_EQ(r.info("toy").options[0].default_value, "1");
  EXPECT_NE(r.create("toy", {{"scale", "2.5", {"option", 0, "scale"}}}), nullptr);
  EXPECT_THROW(r.add<ToySolver>(), std::logic_error);
}

TEST(SolverRegistry, UnknownSolverAndOptionErrorsNameKeyValueAndAllowed) {
  SolverRegistry r;
  r.add<ToySolver>();
  try {
    r.create("toys");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("unknown solver"));
    EXPECT_THAT(e.what(), HasSubstr("toy"));
  }
  try {
    r.create("toy", {{"scale", "11", {"run.yaml", 7, "scale"}}});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().line, 7);
    EXPECT_THAT(e.what(), HasSubstr("(0, 10]"));
    EXPECT_THAT(e.what(), HasSubstr("11"));
  }
  EXPECT_THROW(r.create("toy", {{"scael", "1", {"option", 0, "scael"}}}), InputError);
  EXPECT_THROW(r.create("toy", {{"fail", "maybe", {"option", 0, "fail"}}}), InputError);
}

TEST(SolverRegistry, SymmetricOnlySolverRefusesAnAsymmetricProblem) {
  SolverRegistry r;
  r.add<ToySolver>();
  const auto sym = matrix_problem(true);
  const auto asym = matrix_problem(false);
  EXPECT_TRUE(sym.symmetric);
  EXPECT_FALSE(asym.symmetric);
  EXPECT_EQ(run_solver(r, "toy", {}, sym, {}, 1).termination, Termination::Completed);
  try {
    run_solver(r, "toy", {}, asym, {}, 1);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("only symmetric"));
  }
}

TEST(SolverRegistry, AnExceptionInsideARunIsRecordedAsAFailedRun) {
  SolverRegistry r;
  r.add<ToySolver>();
  const auto res = run_solver(r, "toy", {{"fail", "true", {"option", 0, "fail"}}}, matrix_problem(true), {}, 1);
  EXPECT_EQ(res.termination, Termination::Failed);
  EXPECT_THAT(res.message, HasSubstr("boom"));
}

TEST(SolverRegistry, BuiltinHasEveryIssueSolverAndTheAsymmetricOnesAcceptAsymmetry) {
  const auto& r = SolverRegistry::builtin();
  for (const char* name : {"random", "nearest", "sa", "aco-pso", "2opt", "oropt", "ls", "held-karp", "bnb"}) {
    EXPECT_NO_THROW(r.info(name)) << name;
  }
  for (const char* name : {"sa", "aco-pso", "oropt", "held-karp", "bnb"}) EXPECT_TRUE(r.info(name).capabilities.asymmetric) << name;
  EXPECT_TRUE(r.info("bnb").capabilities.exact);
  EXPECT_TRUE(r.info("held-karp").capabilities.exact);
}

TEST(Progress, BudgetStopsAndTraceRecordsImprovements) {
  Budget b;
  b.max_evaluations = 10;
  Progress p(b);
  int loops = 0;
  while (!p.should_stop()) {
    p.count();
    p.improved(100.0 - loops);
    ++loops;
  }
  EXPECT_EQ(loops, 10);
  const auto res = p.finish({0}, 91.0);
  EXPECT_EQ(res.termination, Termination::MaxEvaluations);
  EXPECT_EQ(res.trace.size(), 10u);
  EXPECT_EQ(res.trace.back().cost, 91.0);
  Budget t;
  t.target_cost = 50;
  Progress q(t);
  q.improved(49);
  EXPECT_TRUE(q.should_stop());
  EXPECT_EQ(q.termination(), Termination::TargetReached);
}

}  // namespace
}  // namespace pickopt::solvers
