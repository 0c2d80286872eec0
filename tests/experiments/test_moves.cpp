// Issue 11, the moves task: energy predictors against the dynamics model. The correlation functions against hand
// computations, runs reproducible from their seed on any thread count, the gravity asymmetry of A->B vs B->A that
// no predictor sees, bad scenario values, and the moves figure's numbers.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <vector>

#include "pickopt/core/robot_io.hpp"
#include "pickopt/experiments/descriptor.hpp"
#include "pickopt/experiments/move_study.hpp"
#include "pickopt/experiments/plot.hpp"
#include "pickopt/experiments/run_model.hpp"
#include "pickopt/experiments/runner.hpp"
#include "pickopt_test.hpp"
#include "runner_support.hpp"

namespace pickopt::experiments {
namespace {

using ::testing::HasSubstr;
using nlohmann::json;

using test_support::run_text;
using test_support::without_runtime;


TEST(MoveStudy, PearsonAndPartialCorrelationMatchAHandComputation) {
  // x - 3 = (-2, -1, 0, 1, 2), y - 3 = (-1, -2, 1, 0, 2): sxy = 8, sxx = syy = 10, r = 0.8
  const std::vector<double> x{1, 2, 3, 4, 5}, y{2, 1, 4, 3, 5};
  EXPECT_NEAR(pearson_r(x, y), 0.8, 1e-15);
  EXPECT_NEAR(pearson_r(y, x), 0.8, 1e-15);
  EXPECT_NEAR(pearson_r(x, std::vector<double>{10, 8, 6, 4, 2}), -1.0, 1e-15);
  // z - 0.4 = (0.6, -0.4, -0.4, -0.4, 0.6): sxz = 0, syz = 1, szz = 1.2, so r_xz = 0, r_yz = 1 / sqrt(12) and
  // r_xy.z = (0.8 - 0) / sqrt((1 - 0)(1 - 1/12)) = 0.8 sqrt(12 / 11)
  const std::vector<double> z{1, 0, 0, 0, 1};
  EXPECT_NEAR(pearson_r(x, z), 0.0, 1e-15);
  EXPECT_NEAR(pearson_r(y, z), 1 / std::sqrt(12.0), 1e-15);
  EXPECT_NEAR(partial_r(x, y, z), 0.8 * std::sqrt(12.0 / 11.0), 1e-14);
  // undefined: a constant sample, too few values, different sizes, and a control that is the variable itself
  EXPECT_TRUE(std::isnan(pearson_r(x, std::vector<double>{7, 7, 7, 7, 7})));
  EXPECT_TRUE(std::isnan(pearson_r(std::vector<double>{1}, std::vector<double>{2})));
  EXPECT_TRUE(std::isnan(pearson_r(x, std::vector<double>{1, 2, 3})));
  EXPECT_TRUE(std::isnan(partial_r(x, y, x)));
}

TEST(MoveStudy, GravityMakesAToBAndBToADifferWhileEveryPredictorIsSymmetric) {
  const RobotModel robot = load_robot("aubo_i5");
  // upright arm (q = 0) swung down by joint 2 and back: the same pair both ways, in a vertical plane
  JointMove down;
  down.kind = "random";
  down.from = JointVector::Zero(6);
  down.to = JointVector::Zero(6);
  down.to[1] = 1.2;
  for (const auto& predictor : move_predictor_names()) {
    SCOPED_TRACE(predictor);
    const MoveStudy s = study_moves(robot, {down}, predictor);
    ASSERT_EQ(s.moves.size(), 1u);
    const MoveRecord& m = s.moves[0];
    EXPECT_GT(m.value, 0);
    EXPECT_EQ(m.value, m.value_reverse);  // |dtheta| and the synchronised time do not know the direction
    EXPECT_LT(m.work_j, -5);              // lowering the arm: the links' weight does the work
    EXPECT_NEAR(m.work_j, -m.work_reverse_j, 1e-3);  // no friction in the AUBO model: W = -dPotential both ways
    EXPECT_GT(m.energy_reverse_j - m.energy_j, m.work_reverse_j);  // raising costs about 2 x the work more than lowering
  }
  EXPECT_NEAR(study_moves(robot, {down}, "ma-proxy").moves[0].value, 0.2 * 1.2 * 180 / M_PI, 1e-9);  // Ma Table 3: w2 = 200 W / 1000 W
  EXPECT_NEAR(study_moves(robot, {down}, "rotation").moves[0].value, 1.2 * 180 / M_PI, 1e-9);
  try {
    study_moves(robot, {down}, "ma-proxi");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("did you mean 'ma-proxy'"));
    EXPECT_EQ(e.allowed(), "ma-proxy, time, rotation");
  }
}

TEST(MoveStudy, RandomMovesStayInsideTheRangeAndPickingMovesFollowTheCycles) {
  const RobotModel robot = load_robot("aubo_i5");
  Rng rng(7);
  for (const auto& m : random_moves(robot, 30, 50, {}, rng))
    for (int j = 0; j < 6; ++j) {
      EXPECT_LE(std::abs(m.from[j]), 30 * M_PI / 180 + 1e-12);
      EXPECT_LE(std::abs(m.to[j]), 30 * M_PI / 180 + 1e-12);
    }
  EXPECT_EQ(test::input_error([&] { random_moves(robot, 0, 5, {}, rng); })->where().key, "range_deg");
  PickScene scene;
  scene.source = "test";
  scene.robot = robot;
  scene.fruits = {{"a", Eigen::Vector3d(0.45, 0.1, 0.4), 0}, {"b", Eigen::Vector3d(0.4, -0.2, 0.5), 0}, {"c", Eigen::Vector3d(0.5, 0.25, 0.3), 0}};
  scene.drop_offs = {{"drop-off", Eigen::Vector3d(0.0, -0.385, 0.3)}};
  scene.initial = JointVector::Zero(6);
  const PickCycles cycles = build_pick_cycles(scene);
  ASSERT_FALSE(cycles.cycles.empty());
  auto is_branch = [](const Waypoint& w, const JointVector& q) {
    return std::any_of(w.branches.begin(), w.branches.end(), [&](const JointVector& b) { return b == q; });
  };
  std::map<std::string, int> kinds;
  for (const auto& m : picking_moves(scene, cycles, {}, 300, {}, rng)) {
    ++kinds[m.kind];
    bool from_ok = m.kind == "start" && m.from == scene.initial, to_ok = false;
    for (const auto& c : cycles.cycles) {
      from_ok = from_ok || (m.kind == "approach" && is_branch(c.pre_pick, m.from)) || (m.kind == "deliver" && is_branch(c.pick, m.from));
      to_ok = to_ok || (m.kind != "deliver" && is_branch(m.kind == "approach" ? c.pick : c.pre_pick, m.to));
    }
    from_ok = from_ok || (m.kind == "between" && is_branch(cycles.drop_offs[0], m.from));
    to_ok = to_ok || (m.kind == "deliver" && is_branch(cycles.drop_offs[0], m.to));
    EXPECT_TRUE(from_ok && to_ok) << m.kind;
    EXPECT_DOUBLE_EQ(m.motion.speed_scale, m.kind == "approach" ? 0.1 : 1.0);  // Ma eq. 3, k = 10
  }
  // the proportions of a plan of every fruit: one start to n approaches, deliveries and moves between fruits
  EXPECT_EQ(kinds.size(), 4u);
  EXPECT_LT(kinds["start"], kinds["approach"]);
  EXPECT_GT(kinds["between"], 50);
}

constexpr const char* kBatch =
    "name: t\ntask: moves\nproblem: {moves: 12}\nseed: 3\n"
    "sweep: {list: [{problem.source: random}, {problem.source: picking, problem.generate.fruits: 4}]}\n"
    "entries:\n  - {method: ma-proxy, runs: 2}\n  - {method: time, runs: 2}\n";

TEST(MoveStudy, RunsAreReproducibleFromTheirSeedOnAnyThreadCountAndPairedAcrossPredictors) {
  const auto one = run_text(kBatch, 1);
  ASSERT_EQ(one.size(), 8u);
  for (const auto& r : one) ASSERT_EQ(r["status"], "ok") << r.dump();
  EXPECT_EQ(without_runtime(one), without_runtime(run_text(kBatch, 2)));
  EXPECT_EQ(without_runtime(one), without_runtime(run_text(kBatch, 1)));  // the same seed: the same moves
  // rows: entry x point x repetition; the two predictors of one point and repetition share their moves
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(one[i]["energy_mean_j"], one[i + 4]["energy_mean_j"]);
    EXPECT_EQ(one[i]["r_reverse"], one[i + 4]["r_reverse"]);
    EXPECT_EQ(one[i]["r_time_energy"], one[i + 4]["r_time_energy"]);
    EXPECT_EQ(one[i + 4]["r_energy"], one[i + 4]["r_time_energy"]);  // the time predictor is the time
    EXPECT_FALSE(one[i + 4].contains("partial_r_given_time"));       // ... so nothing is left given the time
    EXPECT_THAT(one[i + 4]["message"].get<std::string>(), HasSubstr("partial_r_given_time"));
  }
  EXPECT_NE(one[0]["energy_mean_j"], one[1]["energy_mean_j"]);  // another repetition, other moves
  EXPECT_EQ(one[2]["problem.source"], "picking");
  EXPECT_GE(one[2]["fruits_reachable"].get<int>(), 1);
  std::string other = kBatch;
  other.replace(other.find("seed: 3"), 7, "seed: 4");
  EXPECT_NE(run_text(other)[0]["energy_mean_j"], one[0]["energy_mean_j"]);
}

TEST(MoveStudy, BadScenarioValuesNameTheKeyAndWhatIsAllowed) {
  auto error_of = [](const std::string& problem, const std::string& method = "ma-proxy") {
    return test::input_error([&] { parse_descriptor("name: t\ntask: moves\nproblem: " + problem + "\nentries:\n  - {method: " + method + "}\n", "t.yaml"); });
  };
  const auto source = error_of("{source: pickin}");
  ASSERT_TRUE(source);
  EXPECT_EQ(source->where().key, "problem.source");
  EXPECT_EQ(source->where().line, 3);
  EXPECT_EQ(source->allowed(), "random|picking");
  EXPECT_THAT(source->what(), HasSubstr("did you mean 'picking'"));
  const auto moves = error_of("{moves: 2}");
  ASSERT_TRUE(moves);
  EXPECT_EQ(moves->where().key, "problem.moves");
  EXPECT_EQ(moves->allowed(), "an integer [3, 1000000]");
  const auto range = error_of("{source: picking, range_deg: 90}");
  ASSERT_TRUE(range);
  EXPECT_EQ(range->where().key, "problem.range_deg");
  EXPECT_THAT(range->what(), HasSubstr("applies only when problem.source is random"));
  const auto generator = error_of("{generate: {radius_m: 0.4}}");  // a generator key, but the moves are random
  ASSERT_TRUE(generator);
  EXPECT_EQ(generator->where().key, "problem.generate.radius_m");
  EXPECT_THAT(generator->what(), HasSubstr("applies only when problem.source is picking"));
  const auto shape = error_of("{source: picking, generate: {shape: trellis, radius_m: 0.4}}");  // both conditions are checked
  ASSERT_TRUE(shape);
  EXPECT_THAT(shape->what(), HasSubstr("applies only when problem.generate.shape is disc or clusters"));
  const auto method = error_of("{moves: 5}", "dynamic");
  ASSERT_TRUE(method);
  EXPECT_THAT(method->what(), HasSubstr("unknown move predictor"));
  EXPECT_EQ(method->allowed(), "ma-proxy, time, rotation");
  const auto robot = test::input_error([] {
    run_sweep(make_plan(parse_descriptor("name: t\ntask: moves\nproblem: {robot: aubo_i5_zhang2024}\nentries:\n  - {method: time}\n", "t.yaml")), {});
  });
  ASSERT_TRUE(robot);  // no inertials: the dynamics reference cannot run, said at the robot key
  EXPECT_EQ(robot->where().key, "problem.robot");
  EXPECT_THAT(robot->what(), HasSubstr("cannot be simulated"));
}

TEST(MoveStudy, TheMovesFigureShowsEveryMoveOfThePredictorPooledPerScenario) {
  std::string text = kBatch;
  text.replace(text.find("seed: 3\n"), 8, "seed: 3\noutputs: {moves: true}\n");
  const auto rows = run_text(text);
  ASSERT_TRUE(rows[0].contains("move_values"));
  EXPECT_EQ(rows[0]["move_values"]["energy_j"].size(), 12u);
  EXPECT_FALSE(run_text(kBatch)[0].contains("move_values"));
  const Plot p = moves_plot(rows, {});
  // two scenarios (random, picking), each pooling its 2 repetitions of 12 moves: 24 data lines per block
  EXPECT_THAT(p.data, HasSubstr("scenario 1: random; 2 runs, 24 moves"));
  EXPECT_THAT(p.data, HasSubstr("scenario 2: picking; 2 runs, 24 moves"));
  std::size_t lines = 0;
  for (std::size_t at = 0; (at = p.data.find('\n', at)) != std::string::npos; ++at) ++lines;
  EXPECT_EQ(lines, 1u + 2 * (1 + 24) + 2);  // header, 2 x (comment + 24 moves), the blank lines between blocks
  EXPECT_THAT(p.commands, HasSubstr("E(A→B) = E(B→A)"));
  const auto method = test::input_error([&] { moves_plot(rows, {"rotaton", {}}); });
  ASSERT_TRUE(method);
  EXPECT_EQ(method->where().key, "--method");
  EXPECT_EQ(method->allowed(), "ma-proxy, time");
  const auto plain = test::input_error([&] { moves_plot(run_text(kBatch), {}); });
  ASSERT_TRUE(plain);
  EXPECT_EQ(plain->where().key, "move_values");
  EXPECT_THAT(plain->allowed(), HasSubstr("outputs: {moves: true}"));
}

class MovesCli : public test::TempDirTest {
 protected:
  MovesCli() : TempDirTest("pickopt_moves") {}
};

TEST_F(MovesCli, RunThenPlotMovesDrawsTheFigureAndRefusesAnUnknownPredictor) {
  const std::string d = write("m.yaml", std::string(kBatch).replace(std::string(kBatch).find("seed: 3\n"), 8, "seed: 3\noutputs: {moves: true}\n"));
  const auto run = test::run_pickopt({"run", d, "--out", path("out"), "--quiet"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto bad = test::run_pickopt({"plot", "moves", path("out"), "--method", "rotaton", "--out", path("m.png")});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_TRUE(test::is_one_error_line(bad.err));
  EXPECT_THAT(bad.err, HasSubstr("--method"));
  EXPECT_THAT(bad.err, HasSubstr("allowed: ma-proxy, time"));
  if (find_gnuplot().empty()) GTEST_SKIP() << "gnuplot not installed";
  const auto ok = test::run_pickopt({"plot", "moves", path("out"), "--out", path("m.png"), "--format", "json"});
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_EQ(json::parse(ok.out)["kind"], "moves");
  EXPECT_GT(std::filesystem::file_size(path("m.png")), 1000u);
}

}  // namespace
}  // namespace pickopt::experiments
