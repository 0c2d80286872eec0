// The sequencing problem model: make_problem (matrix cache, symmetry/integrality detection, start/end
// validation), route_cost under each end rule and route_violation's reasons.
#include <gmock/gmock.h>

#include <cmath>
#include <functional>

#include "pickopt/core/errors.hpp"
#include "pickopt/core/sequencing.hpp"
#include "pickopt_test.hpp"

namespace pickopt {
namespace {

using ::testing::HasSubstr;

InputError input_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "expected InputError";
  return InputError({}, "", "nothing thrown");
}

// An asymmetric 4-node matrix: d(i, j) = 10 i + j + 1 off the diagonal, so every arc is recognisable.
std::shared_ptr<const CostModel> arcs4() {
  std::vector<double> m(16, 0.0);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      if (i != j) m[static_cast<std::size_t>(4 * i + j)] = 10 * i + j + 1;
  return std::make_shared<MatrixCost>(4, m);
}

std::shared_ptr<const CostModel> matrix(std::size_t n, std::vector<double> m) {
  return std::make_shared<MatrixCost>(n, std::move(m));
}

/// A model whose diagonal is not zero, and that counts nothing: make_problem must not use cost(i, i).
class DiagonalCost final : public CostModel {
 public:
  std::size_t size() const override { return 3; }
  double cost(std::size_t from, std::size_t to) const override { return from == to ? 99.0 : 0.5 * static_cast<double>(from + to); }
  std::string kind() const override { return "test"; }
};

TEST(MakeProblem, CachesTheMatrixAndDefaultLabels) {
  const SequencingProblem p = make_problem(arcs4(), "arcs");
  EXPECT_EQ(p.name, "arcs");
  EXPECT_EQ(p.n, 4u);
  ASSERT_EQ(p.d.size(), 16u);
  EXPECT_EQ(p.c(0, 1), 2);
  EXPECT_EQ(p.c(1, 0), 11);
  EXPECT_EQ(p.c(3, 2), 33);
  EXPECT_EQ(p.row(2)[3], 24);
  EXPECT_EQ(p.labels, (std::vector<std::string>{"1", "2", "3", "4"}));
  EXPECT_EQ(p.start, -1);
  EXPECT_TRUE(p.closed());
  EXPECT_EQ(p.end_node, -1);
  EXPECT_EQ(p.model->kind(), "matrix");
}

TEST(MakeProblem, DiagonalIsZeroWhateverTheModelSays) {
  const SequencingProblem p = make_problem(std::make_shared<DiagonalCost>(), "diag");
  for (int i = 0; i < 3; ++i) EXPECT_EQ(p.c(i, i), 0);
  EXPECT_EQ(p.c(1, 2), 1.5);
  EXPECT_TRUE(p.symmetric);
  EXPECT_FALSE(p.integral);
}

TEST(MakeProblem, DetectsSymmetryAndIntegrality) {
  SequencingProblem p = make_problem(matrix(3, {0, 1, 2, 1, 0, 3, 2, 3, 0}), "s");
  EXPECT_TRUE(p.symmetric);
  EXPECT_TRUE(p.integral);
  p = make_problem(arcs4(), "a");
  EXPECT_FALSE(p.symmetric);
  EXPECT_TRUE(p.integral);
  p = make_problem(matrix(3, {0, 1.5, 2, 1.5, 0, 3, 2, 3, 0}), "f");
  EXPECT_TRUE(p.symmetric);
  EXPECT_FALSE(p.integral);
  // Within the relative tolerance 1e-12 a pair still counts as symmetric; beyond it, not.
  p = make_problem(matrix(2, {0, 1e6, 1e6 * (1 + 1e-14), 0}), "t");
  EXPECT_TRUE(p.symmetric);
  p = make_problem(matrix(2, {0, 1e6, 1e6 * (1 + 1e-9), 0}), "t");
  EXPECT_FALSE(p.symmetric);
  // Asymmetry in the last pair only is still found.
  p = make_problem(matrix(3, {0, 1, 2, 1, 0, 3, 2, 4, 0}), "late");
  EXPECT_FALSE(p.symmetric);
}

TEST(MakeProblem, ValidatesStartAndEnd) {
  InputError e = input_error([] { make_problem(arcs4(), "a", 4); });
  EXPECT_EQ(e.where().key, "start");  // core names no command-line flag; callers pass their location
  EXPECT_EQ(e.where().file, "input");
  EXPECT_EQ(e.value(), "5");
  EXPECT_EQ(e.allowed(), "1..4");
  e = input_error([] { make_problem(arcs4(), "a", -2); });
  EXPECT_EQ(e.where().key, "start");
  e = input_error([] { make_problem(arcs4(), "a", 0, EndRule::Fixed, 4); });
  EXPECT_EQ(e.where().key, "end");
  EXPECT_EQ(e.value(), "5");
  EXPECT_THAT(e.allowed(), HasSubstr("1..4"));
  e = input_error([] { make_problem(arcs4(), "a", 0, EndRule::Fixed, -1); });
  EXPECT_EQ(e.where().key, "end");
  e = input_error([] {
    make_problem(arcs4(), "a", 2, EndRule::Fixed, 2, {}, {{"study.yaml", 7, "problem.start"}, {"study.yaml", 8, "problem.end"}});
  });
  EXPECT_EQ(e.where().file, "study.yaml");  // the caller's location reaches the message
  EXPECT_EQ(e.where().line, 8);
  EXPECT_EQ(e.where().key, "problem.end");
  EXPECT_THAT(e.what(), HasSubstr("visits that node twice"));
  // Valid combinations.
  const SequencingProblem p = make_problem(arcs4(), "a", 1, EndRule::Fixed, 3);
  EXPECT_EQ(p.start, 1);
  EXPECT_EQ(p.end, EndRule::Fixed);
  EXPECT_EQ(p.end_node, 3);
  EXPECT_EQ(make_problem(arcs4(), "a", 1, EndRule::Free, 3).end_node, -1);  // only a fixed end keeps its node
  EXPECT_EQ(make_problem(arcs4(), "a", -1, EndRule::Fixed, 0).end_node, 0);  // fixed end, free start
  EXPECT_EQ(make_problem(matrix(1, {0}), "one", 0, EndRule::Fixed, 0).n, 1u);
}

TEST(MakeProblem, RejectsBadModelsAndLabels) {
  EXPECT_THROW(make_problem(matrix(0, {}), "empty"), InputError);
  InputError e = input_error([] { make_problem(matrix(2, {0, -1, 1, 0}), "neg"); });
  EXPECT_EQ(e.where().key, "cost");
  EXPECT_THAT(e.what(), HasSubstr("1 -> 2"));
  EXPECT_THROW(matrix(2, {0, 1, 1}), InputError);          // wrong size
  EXPECT_THROW(matrix(2, {0, NAN, 1, 0}), InputError);     // non-finite
  e = input_error([] { make_problem(arcs4(), "a", -1, EndRule::Closed, -1, {"a", "b"}); });
  EXPECT_EQ(e.where().key, "labels");
  const SequencingProblem p = make_problem(arcs4(), "a", -1, EndRule::Closed, -1, {"w", "x", "y", "z"});
  EXPECT_EQ(p.labels[2], "y");
}

TEST(RouteCost, ClosedFreeAndFixedEnds) {
  const std::vector<int> order = {0, 2, 1, 3};
  // Arcs 0->2 (3), 2->1 (22), 1->3 (14); the return 3->0 costs 31.
  EXPECT_EQ(route_cost(make_problem(arcs4(), "a"), order), 3 + 22 + 14 + 31);
  EXPECT_EQ(route_cost(make_problem(arcs4(), "a", 0, EndRule::Free), order), 3 + 22 + 14);
  EXPECT_EQ(route_cost(make_problem(arcs4(), "a", 0, EndRule::Fixed, 3), order), 3 + 22 + 14);
  // Direction matters for asymmetric costs.
  EXPECT_EQ(route_cost(make_problem(arcs4(), "a"), {0, 3, 1, 2}), 4 + 32 + 13 + 21);
  // Degenerate sizes.
  EXPECT_EQ(route_cost(make_problem(matrix(1, {0}), "one"), {0}), 0);
  EXPECT_EQ(route_cost(make_problem(matrix(2, {0, 5, 7, 0}), "two"), {0, 1}), 12);
  EXPECT_EQ(route_cost(make_problem(matrix(2, {0, 5, 7, 0}), "two", -1, EndRule::Free), {1, 0}), 7);
}

TEST(RouteViolation, ValidRoutesAndEachReason) {
  const SequencingProblem closed = make_problem(arcs4(), "a");
  EXPECT_EQ(route_violation(closed, {3, 1, 0, 2}), "");
  EXPECT_EQ(route_violation(closed, {0, 1, 2}), "route has 3 visits, expected 4");
  EXPECT_EQ(route_violation(closed, {0, 1, 2, 4}), "node index 4 out of range");
  EXPECT_EQ(route_violation(closed, {0, -1, 2, 3}), "node index -1 out of range");
  EXPECT_EQ(route_violation(closed, {0, 1, 1, 3}), "node 2 visited twice");
  const SequencingProblem fixed = make_problem(arcs4(), "a", 1, EndRule::Fixed, 3, {"w", "x", "y", "z"});
  EXPECT_EQ(route_violation(fixed, {1, 0, 2, 3}), "");
  EXPECT_EQ(route_violation(fixed, {0, 1, 2, 3}), "route does not begin at the start node x");
  EXPECT_EQ(route_violation(fixed, {1, 0, 3, 2}), "route does not end at the end node z");
  EXPECT_EQ(route_violation(fixed, {1, 2, 2, 3}), "node y visited twice");
  const SequencingProblem free_end = make_problem(arcs4(), "a", 2, EndRule::Free);
  EXPECT_EQ(route_violation(free_end, {2, 3, 0, 1}), "");
  EXPECT_EQ(route_violation(free_end, {3, 2, 0, 1}), "route does not begin at the start node 3");
}

TEST(CostModelSequenceCost, MatchesRouteCost) {
  const auto model = arcs4();
  const SequencingProblem p = make_problem(model, "a");
  EXPECT_EQ(model->sequence_cost({0, 2, 1, 3}, true), route_cost(p, {0, 2, 1, 3}));
  EXPECT_EQ(model->sequence_cost({0, 2, 1, 3}, false), 3 + 22 + 14);
  EXPECT_TRUE(model->pairwise_exact());
}

}  // namespace
}  // namespace pickopt
