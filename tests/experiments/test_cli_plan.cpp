// Issue 10, `pickopt plan`: the JSON contract, methods against each other on the same scene, unreachable fruits,
// and bad input (unknown names, k, velocity limit 0, negative power, a drop-off out of reach, a fruit file
// without positions).
#include <gmock/gmock.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

#include "pickopt/core/robot_io.hpp"
#include "pickopt_test.hpp"

namespace pickopt {
namespace {

using ::testing::HasSubstr;
using nlohmann::json;
using test::run_pickopt;

class CliPlan : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("pickopt_plan_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
    fruits_ = write("fruits.csv", "id,x,y,z\n1,0.45,0.10,0.35\n2,0.40,-0.15,0.30\n3,0.50,0.05,0.45\n4,0.35,0.20,0.40\n5,0.42,-0.05,0.50\n");
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) {
    const auto p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }
  json plan(std::vector<std::string> more) {
    std::vector<std::string> args{"plan", "--robot", "aubo_i5", "--fruits", fruits_, "--format", "json"};
    args.insert(args.end(), more.begin(), more.end());
    const auto r = run_pickopt(args);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return r.exit_code == 0 ? json::parse(r.out) : json::object();
  }
  std::filesystem::path dir_;
  std::string fruits_;
};

TEST_F(CliPlan, MultiWeightContract) {
  const json j = plan({"--solver", "multi-weight"});
  EXPECT_EQ(j["solver"], "multi-weight");
  EXPECT_EQ(j["objective"], "joint-weighted");
  ASSERT_EQ(j["order"].size(), 5u);
  std::vector<int> order = j["order"].get<std::vector<int>>();
  EXPECT_TRUE(test::is_permutation_of(order, {1, 2, 3, 4, 5}));
  ASSERT_EQ(j["fruits"].size(), 5u);
  ASSERT_EQ(j["rounds"].size(), 5u);
  double sum = 0;
  for (std::size_t k = 0; k < 5; ++k) {
    const json& f = j["fruits"][k];
    EXPECT_EQ(f["id"], std::to_string(order[k]));
    for (const char* w : {"pre_pick", "pick", "drop_off"}) ASSERT_EQ(f["waypoints"][w].size(), 6u) << w;
    EXPECT_NEAR(f["waypoints_deg"]["pick"][0].get<double>(), f["waypoints"]["pick"][0].get<double>() * 180 / M_PI, 1e-9);
    EXPECT_EQ(j["rounds"][k]["round"], k + 1);
    EXPECT_EQ(j["rounds"][k]["fruit"], f["id"]);
    sum += j["rounds"][k]["weight"].get<double>();
  }
  // the rounds' weights (weight x degrees) add up to the plan's weighted joint cost
  EXPECT_NEAR(sum, j["totals"]["weighted_joint_cost"].get<double>(), 1e-9);
  EXPECT_NEAR(j["totals"]["weighted_joint_cost"].get<double>(), j["totals"]["weighted_joint_cost_rad"].get<double>() * 180 / M_PI, 1e-9);
  EXPECT_GT(j["totals"]["distance_m"].get<double>(), 0);
  EXPECT_GT(j["totals"]["motion_time_s"].get<double>(), 0);
  EXPECT_EQ(j["totals"]["task_time_s"], j["totals"]["motion_time_s"]);  // no dwell given
  EXPECT_TRUE(j["unreachable"].empty());
  EXPECT_EQ(j["proven_optimal"], false);
}

TEST_F(CliPlan, ExactProvesAndBeatsOrTiesEveryOtherMethodOnTheSameScene) {
  const json exact = plan({"--solver", "exact"});
  EXPECT_EQ(exact["proven_optimal"], true);
  EXPECT_EQ(exact["proven_for"], "joint-weighted");
  const double best = exact["objective_value"].get<double>();
  for (const char* m : {"multi-weight", "multi-weight+dp", "sa", "ls", "bnb"}) {
    SCOPED_TRACE(m);
    const json j = plan({"--solver", m});
    EXPECT_GE(j["objective_value"].get<double>(), best - 1e-9);
    if (j["proven_optimal"].get<bool>()) {
      EXPECT_NEAR(j["objective_value"].get<double>(), best, 1e-9);
    }
  }
  // the same order with the exact branches is never worse than the greedy's own branches
  EXPECT_LE(plan({"--solver", "multi-weight+dp"})["objective_value"].get<double>(),
            plan({"--solver", "multi-weight"})["objective_value"].get<double>() + 1e-12);
  // time as the objective: the exact plan is proven for time, and no plan is faster
  const json t = plan({"--solver", "exact", "--objective", "time", "--dwell", "10"});
  EXPECT_EQ(t["proven_for"], "time");
  EXPECT_NEAR(t["objective_value"].get<double>(), t["totals"]["motion_time_s"].get<double>(), 1e-9);
  EXPECT_NEAR(t["totals"]["task_time_s"].get<double>(), t["totals"]["motion_time_s"].get<double>() + 50, 1e-9);
  EXPECT_LE(t["totals"]["motion_time_s"].get<double>(), plan({"--solver", "multi-weight", "--objective", "time"})["totals"]["motion_time_s"].get<double>() + 1e-9);
}

TEST_F(CliPlan, UnreachableFruitsAreListedAndLeftOut) {
  fruits_ = write("far.csv", "id,x,y,z\n1,0.45,0.10,0.35\nfar,3.0,0,0.4\n2,0.40,-0.15,0.30\n");
  const auto r = run_pickopt({"plan", "--robot", "aubo_i5", "--fruits", fruits_, "--format", "json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  ASSERT_EQ(j["unreachable"].size(), 1u);
  EXPECT_EQ(j["unreachable"][0]["id"], "far");
  EXPECT_EQ(j["unreachable"][0]["row"], 2);
  EXPECT_THAT(j["unreachable"][0]["reason"].get<std::string>(), HasSubstr("pick point"));
  EXPECT_EQ(j["order"].size(), 2u);
  EXPECT_THAT(r.err, HasSubstr("pickopt: warning: fruit far (row 2) is unreachable"));
}

TEST_F(CliPlan, BadInputIsAClearError) {
  std::ifstream in(std::string(PICKOPT_SOURCE_DIR) + "/core/robots/rocr6.yaml");
  const std::string robot((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_FALSE(robot.empty());
  auto replace_first = [](std::string text, const std::string& from, const std::string& to) {
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
    return text;
  };
  const auto zero_velocity = write("v0.yaml", replace_first(robot, "max_velocity_rad_s: 3.1416", "max_velocity_rad_s: 0"));
  const auto negative_power = write("p.yaml", replace_first(robot, "rated_power_w: 200", "rated_power_w: -200"));
  const auto no_positions = write("nopos.csv", "id,mass_g\n1,120\n");
  struct Case {
    std::vector<std::string> args;
    int code;
    std::vector<std::string> pieces;
  };
  const std::vector<Case> cases{
      {{"--solver", "multi-wieght"}, 2, {"'--solver'", "unknown plan method", "did you mean 'multi-weight'"}},
      {{"--objective", "enrgy"}, 2, {"'--objective'", "unknown objective", "distance-2d, distance-3d, joint-weighted, time, energy"}},
      {{"--k", "0"}, 2, {"'--k'"}},
      {{"--k", "-3"}, 2, {"'--k'"}},
      {{"--drop-off", "2,2,2"}, 3, {"drop-off", "(2, 2, 2) m", "out of reach"}},
      {{"--drop-off", "1,2"}, 2, {"'--drop-off'", "expected x,y,z", "or none"}},
      {{"--initial-deg", "1,2"}, 2, {"'--initial-deg'", "expected 6 joint angles"}},
      {{"--set", "max_n=3"}, 2, {"max_n", "multi-weight has no options"}},
      {{"--solver", "exact", "--set", "max_m=3"}, 2, {"unknown option", "did you mean 'max_n'"}},
      {{"--profile", "jerky"}, 2, {"'--profile'", "trapezoid, s-curve"}},
  };
  for (const auto& c : cases) {
    std::vector<std::string> args{"plan", "--robot", "aubo_i5", "--fruits", fruits_};
    args.insert(args.end(), c.args.begin(), c.args.end());
    SCOPED_TRACE(c.args.front() + " " + c.args.back());
    const auto r = run_pickopt(args);
    EXPECT_EQ(r.exit_code, c.code) << r.err;
    for (const auto& p : c.pieces) EXPECT_THAT(r.err, HasSubstr(p));
    EXPECT_TRUE(r.out.empty());
  }
  const auto v0 = run_pickopt({"plan", "--robot", zero_velocity, "--fruits", fruits_});
  EXPECT_EQ(v0.exit_code, 2) << v0.err;
  EXPECT_THAT(v0.err, HasSubstr("max_velocity_rad_s"));
  const auto p = run_pickopt({"plan", "--robot", negative_power, "--fruits", fruits_});
  EXPECT_EQ(p.exit_code, 2) << p.err;
  EXPECT_THAT(p.err, HasSubstr("rated_power_w"));
  const auto np = run_pickopt({"plan", "--robot", "aubo_i5", "--fruits", no_positions});
  EXPECT_EQ(np.exit_code, 2) << np.err;
  EXPECT_THAT(np.err, HasSubstr("nopos.csv"));
  const auto both = run_pickopt({"plan", "--scene", fruits_, "--robot", "aubo_i5"});
  EXPECT_EQ(both.exit_code, 2);
  EXPECT_THAT(both.err, HasSubstr("'--scene'"));
}

}  // namespace
}  // namespace pickopt
