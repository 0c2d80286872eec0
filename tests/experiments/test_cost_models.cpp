// Issue 10, the cost-model registry (experiments/cost_models.hpp): every model's numbers against a hand
// computation in each space it works in, the errors of a name used in the wrong space or misspelt, and the same
// names through `pickopt solve`, `pickopt plan` and `pickopt objectives`.
#include <gmock/gmock.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <set>

#include "pickopt/core/ik.hpp"
#include "pickopt/core/robot_io.hpp"
#include "pickopt/energy/energy_model.hpp"
#include "pickopt/energy/joint_weights.hpp"
#include "pickopt/experiments/cost_models.hpp"
#include "pickopt_test.hpp"

namespace pickopt::experiments {
namespace {

using ::testing::HasSubstr;
using nlohmann::json;

using test::input_error;

TEST(CostModels, EveryModelHasANameUnitAndAtLeastOneSpace) {
  std::set<std::string> names;
  for (const auto& m : cost_models()) {
    EXPECT_TRUE(names.insert(m.name).second) << m.name << " registered twice";
    EXPECT_FALSE(m.summary.empty()) << m.name;
    EXPECT_FALSE(m.unit.empty()) << m.name;
    EXPECT_TRUE(m.fruits || m.joints) << m.name;
  }
  EXPECT_EQ(cost_model_names(true, false), (std::vector<std::string>{"distance-2d", "distance-3d"}));
  EXPECT_EQ(cost_model_names(false, true), (std::vector<std::string>{"distance-2d", "distance-3d", "joint-weighted", "time", "energy", "wear"}));
}

TEST(CostModels, FruitDistancesAreHandComputed) {
  const std::vector<Eigen::Vector3d> p{{0, 0, 0}, {3, 4, 12}, {0, 0, 1}};
  const auto d2 = fruit_cost_model("distance-2d", {}).fruits(p);
  const auto d3 = fruit_cost_model("distance-3d", {}).fruits(p);
  EXPECT_NEAR(d2->cost(0, 1), 5.0, 1e-12);   // z ignored (Zhang)
  EXPECT_NEAR(d3->cost(0, 1), 13.0, 1e-12);  // 3-4-12 -> 13
  EXPECT_NEAR(d2->cost(0, 2), 0.0, 1e-12);
  EXPECT_NEAR(d3->cost(2, 0), 1.0, 1e-12);
}

TEST(CostModels, JointSegmentCostsAreHandComputed) {
  const RobotModel robot = load_robot("aubo_i5");
  JointCostContext c;
  c.robot = &robot;
  c.weights = energy::rated_power_weights(robot);
  c.pick = energy::pick_segment_options(c.approach, 10);
  JointVector a(6), b(6);
  a << 0.1, -0.2, 0.3, 0.0, 0.5, -0.1;
  b << 0.4, -0.1, 0.9, 0.2, 0.1, 0.3;
  const Eigen::Vector3d pa = fk(robot, a).translation(), pb = fk(robot, b).translation();
  const double tie = 1e-9 * weighted_joint_distance(a, b, c.weights);
  using solvers::Segment;
  EXPECT_NEAR(joint_cost_model("distance-3d", {}).joints(c)(a, b, Segment::Approach), (pa - pb).norm() + tie, 1e-15);
  EXPECT_NEAR(joint_cost_model("distance-2d", {}).joints(c)(a, b, Segment::Approach), (pa - pb).head<2>().norm() + tie, 1e-15);
  double weighted = 0;
  for (int i = 0; i < 6; ++i) weighted += c.weights[i] * std::abs(a[i] - b[i]);
  EXPECT_NEAR(joint_cost_model("joint-weighted", {}).joints(c)(a, b, Segment::DropOff), weighted, 1e-12);
  const auto time = joint_cost_model("time", {}).joints(c);
  EXPECT_NEAR(time(a, b, Segment::Approach), energy::segment_time(robot, a, b, c.approach).time_s, 1e-12);
  EXPECT_NEAR(time(a, b, Segment::Pick), energy::segment_time(robot, a, b, c.pick).time_s, 1e-12);
  EXPECT_GT(time(a, b, Segment::Pick), time(a, b, Segment::Approach));  // V2 = V1 / k
  // energy: the dynamics model's move energy; the pick segment adds the dwell held at its end
  c.dwell_s = 4;
  const auto energy = joint_cost_model("energy", {}).joints(c);
  const energy::DynamicsEnergyModel model(robot);
  EXPECT_NEAR(energy(a, b, Segment::Approach), model.move(a, b, c.approach).energy_j, 1e-9);
  EXPECT_NEAR(energy(a, b, Segment::Pick), model.move(a, b, c.pick).energy_j + model.hold(b, 4).energy_j, 1e-9);
  EXPECT_NE(energy(a, b, Segment::DropOff), energy(b, a, Segment::DropOff));  // gravity: asymmetric
  // wear: the gear damage of the move's torques, summed over the joints, in ppm; the dwell turns no gear
  const auto wear = joint_cost_model("wear", {}).joints(c);
  const energy::GearDamageModel gear(robot);
  EXPECT_NEAR(wear(a, b, Segment::Approach), 1e6 * gear.total(model.move(a, b, c.approach).cubic_load), 1e-12);
  EXPECT_NEAR(wear(a, b, Segment::Pick), 1e6 * gear.total(model.move(a, b, c.pick).cubic_load), 1e-12);
  EXPECT_GT(wear(a, b, Segment::Approach), 0);
}

TEST(CostModels, NamesInTheWrongSpaceOrMisspeltAreInputErrors) {
  const InputError::Where at{"d.yaml", 7, "problem.objective"};
  const auto joint = input_error([&] { fruit_cost_model("joint-weighted", at); });
  ASSERT_TRUE(joint.has_value());
  EXPECT_EQ(joint->where().line, 7);
  EXPECT_EQ(joint->value(), "joint-weighted");
  EXPECT_THAT(joint->what(), HasSubstr("needs a robot"));
  EXPECT_THAT(joint->allowed(), HasSubstr("pickopt plan"));
  const auto typo = input_error([&] { joint_cost_model("distnce-3d", at); });
  ASSERT_TRUE(typo.has_value());
  EXPECT_THAT(typo->what(), HasSubstr("did you mean 'distance-3d'"));
  EXPECT_THAT(typo->allowed(), HasSubstr("joint-weighted"));
  const auto old = input_error([&] { fruit_cost_model("2d", at); });
  ASSERT_TRUE(old.has_value());
  EXPECT_THAT(old->what(), HasSubstr("unknown objective"));
}

class CostModelsCli : public test::TempDirTest {
 protected:
  CostModelsCli() : TempDirTest("pickopt_cost_models") {}
  void SetUp() override {
    TempDirTest::SetUp();
    fruits_ = write("f.csv", "id,x,y,z\na,0.45,0.10,0.35\nb,0.45,0.10,0.55\nc,0.40,-0.15,0.30\n");
  }
  std::string fruits_;
};

TEST_F(CostModelsCli, SolveUsesTheNamedFruitObjective) {
  auto cost = [&](const std::string& objective) {
    const auto r = test::run_pickopt({"solve", "--fruits", fruits_, "--solver", "held-karp", "--objective", objective, "--format", "json"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return r.exit_code == 0 ? json::parse(r.out)["best_cost"].get<double>() : -1.0;
  };
  // a and b are 0.2 m apart in z only; c is off to the side: closed tour a-b-c
  const Eigen::Vector3d a(0.45, 0.10, 0.35), b(0.45, 0.10, 0.55), c(0.40, -0.15, 0.30);
  EXPECT_NEAR(cost("distance-3d"), (a - b).norm() + (b - c).norm() + (c - a).norm(), 1e-9);
  EXPECT_NEAR(cost("distance-2d"), 2 * (a - c).head<2>().norm(), 1e-9);
  const auto bad = test::run_pickopt({"solve", "--fruits", fruits_, "--objective", "time"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.err, HasSubstr("'--objective'"));
  EXPECT_THAT(bad.err, HasSubstr("pickopt plan"));
  const auto tsp = test::run_pickopt({"solve", "--instance", "x.tsp", "--objective", "distance-3d"});
  EXPECT_EQ(tsp.exit_code, 2);
  EXPECT_THAT(tsp.err, HasSubstr("brings its own cost"));
}

TEST_F(CostModelsCli, PlanUnderATravelObjectiveCostsTheToolTravel) {
  const auto r = test::run_pickopt({"plan", "--robot", "aubo_i5", "--fruits", fruits_, "--solver", "exact", "--objective", "distance-3d",
                                    "--format", "json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["objective"], "distance-3d");
  EXPECT_TRUE(j["proven_optimal"].get<bool>());
  // the objective is the tool travel the totals report, plus the 1e-9 tie-break per weighted radian
  EXPECT_NEAR(j["objective_value"].get<double>(), j["totals"]["distance_m"].get<double>(), 1e-6);
}

TEST_F(CostModelsCli, AnEnergyPlanReportsItsEnergyPerFruitAndBeatsTheOthersOnIt) {
  auto plan = [&](const std::string& solver, const std::string& objective) {
    const auto r = test::run_pickopt({"plan", "--robot", "aubo_i5", "--fruits", fruits_, "--solver", solver, "--objective", objective,
                                      "--dwell", "2", "--format", "json"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return r.exit_code == 0 ? json::parse(r.out) : json::object();
  };
  const json e = plan("exact", "energy");
  ASSERT_TRUE(e["totals"].contains("energy_wh")) << e.dump();
  double sum = 0;
  for (const auto& f : e["fruits"]) sum += f["energy_wh"].get<double>();
  EXPECT_NEAR(sum, e["totals"]["energy_wh"].get<double>(), 1e-12);
  EXPECT_NEAR(e["objective_value"].get<double>(), 3600 * e["totals"]["energy_wh"].get<double>(), 1e-6);  // J
  EXPECT_TRUE(e["proven_optimal"].get<bool>());
  for (const char* other : {"joint-weighted", "time", "distance-3d"})
    EXPECT_LE(e["totals"]["energy_wh"].get<double>(), plan("exact", other)["totals"]["energy_wh"].get<double>() + 1e-12) << other;
  EXPECT_LE(e["totals"]["energy_wh"].get<double>(), plan("multi-weight", "energy")["totals"]["energy_wh"].get<double>() + 1e-12);
}

TEST_F(CostModelsCli, AWearPlanReportsGearDamagePerFruitAndJointAndBeatsTheOthersOnIt) {
  auto plan = [&](const std::string& objective) {
    const auto r = test::run_pickopt({"plan", "--robot", "aubo_i5", "--fruits", fruits_, "--solver", "exact", "--objective", objective, "--format", "json"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return r.exit_code == 0 ? json::parse(r.out) : json::object();
  };
  const json w = plan("wear");
  ASSERT_TRUE(w["totals"].contains("gear_damage")) << w.dump();
  double fruits = 0, joints = 0;
  for (const auto& f : w["fruits"]) fruits += f["gear_damage"].get<double>();
  for (const auto& j : w["wear"]["joints"]) joints += j["gear_damage"].get<double>();
  const double total = w["totals"]["gear_damage"].get<double>();
  EXPECT_GT(total, 0);
  EXPECT_NEAR(fruits, total, 1e-12 * total + 1e-300);
  EXPECT_NEAR(joints, total, 1e-12 * total + 1e-300);
  EXPECT_NEAR(w["objective_value"].get<double>(), 1e6 * total, 1e-6 * w["objective_value"].get<double>());  // ppm
  EXPECT_TRUE(w["proven_optimal"].get<bool>());
  EXPECT_THAT(w["wear"]["gear_damage_model"].get<std::string>(), HasSubstr("rating rule"));
  for (const char* other : {"joint-weighted", "time", "energy"})
    EXPECT_LE(total, plan(other)["totals"]["gear_damage"].get<double>() * (1 + 1e-9)) << other;
}

TEST_F(CostModelsCli, WearNeedsRatedTorquesAndSaysWhichJointLacksOne) {
  std::ifstream in(std::string(PICKOPT_SOURCE_DIR) + "/core/robots/aubo_i5.yaml");
  std::stringstream text;
  text << in.rdbuf();
  const std::string y = text.str();
  const std::string first = ", rated_torque_nm: 133}";  // the first joint's
  const std::size_t at = y.find(first);
  ASSERT_NE(at, std::string::npos);
  const std::string robot = write("no_torque.yaml", y.substr(0, at) + "}" + y.substr(at + first.size()));
  const auto r = test::run_pickopt({"plan", "--robot", robot, "--fruits", fruits_, "--objective", "wear"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("joints[0].rotor.rated_torque_nm"));
  EXPECT_THAT(r.err, HasSubstr("shoulder_joint"));
  // other objectives still plan, and the plan says why it has no gear damage
  const auto e = test::run_pickopt({"plan", "--robot", robot, "--fruits", fruits_, "--objective", "energy", "--format", "json"});
  ASSERT_EQ(e.exit_code, 0) << e.err;
  const json j = json::parse(e.out);
  EXPECT_FALSE(j["totals"].contains("gear_damage"));
  EXPECT_THAT(j["wear"]["gear_damage_model"].get<std::string>(), HasSubstr("rated_torque_nm"));
}

TEST_F(CostModelsCli, PerJointClippingCostsAtLeastTheSharedBusOnTheSamePlan) {
  auto energy = [&](const std::string& regeneration) {
    const auto r = test::run_pickopt({"plan", "--robot", "aubo_i5", "--fruits", fruits_, "--regeneration", regeneration, "--format", "json"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return r.exit_code == 0 ? json::parse(r.out) : json::object();
  };
  const json bus = energy("shared-bus"), joint = energy("per-joint");  // Ma's greedy on joint-weighted: the same plan
  ASSERT_EQ(bus["order"], joint["order"]);
  EXPECT_GE(joint["totals"]["energy_wh"].get<double>(), bus["totals"]["energy_wh"].get<double>());
  EXPECT_THAT(joint["totals"]["energy_model"].get<std::string>(), HasSubstr("per-joint"));
  const auto bad = test::run_pickopt({"plan", "--robot", "aubo_i5", "--fruits", fruits_, "--regeneration", "shared"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.err, HasSubstr("--regeneration"));
  EXPECT_THAT(bad.err, HasSubstr("shared-bus, per-joint"));
}

TEST_F(CostModelsCli, TheObjectivesStudyHasEachObjectivesOptimumLeastInItsOwnColumn) {
  const std::string out = path("study");
  const auto r = test::run_pickopt({"run", "embedded:objectives_study", "--out", out, "--threads", "2"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::map<std::string, std::map<std::string, json>> scenes;  // drop-off + scene seed -> objective -> row
  for (const auto& entry : std::filesystem::directory_iterator(out)) {
    if (entry.path().extension() != ".jsonl" || entry.path().filename().string().rfind("runs", 0) != 0) continue;
    std::ifstream in(entry.path());
    for (std::string line; std::getline(in, line);) {
      const json row = json::parse(line);
      ASSERT_EQ(row["status"], "ok") << line;
      EXPECT_TRUE(row["proven_optimal"].get<bool>());
      scenes[row["problem.drop_off_m"].get<std::string>() + "/" + row["problem.generate.seed"].dump()][row["objective"].get<std::string>()] = row;
    }
  }
  ASSERT_EQ(scenes.size(), 8u);  // 2 drop-off settings x 4 scenes
  const std::map<std::string, std::string> column{{"distance-3d", "distance_m"}, {"joint-weighted", "weighted_joint_cost"},
                                                  {"time", "motion_time_s"}, {"energy", "energy_wh"}, {"wear", "gear_damage_ppm"}};
  for (const auto& [scene, rows] : scenes) {
    ASSERT_EQ(rows.size(), column.size()) << scene;
    for (const auto& [objective, metric] : column) {
      const double own = rows.at(objective)[metric].get<double>();
      for (const auto& [other, row] : rows) EXPECT_LE(own, row[metric].get<double>() * (1 + 1e-6)) << scene << ": " << objective << " vs " << other;
    }
  }
}

TEST_F(CostModelsCli, ObjectivesListsEveryModelWithItsSpaces) {
  const auto r = test::run_pickopt({"objectives", "--format", "json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  ASSERT_EQ(j["objectives"].size(), cost_models().size());
  for (std::size_t i = 0; i < cost_models().size(); ++i) {
    EXPECT_EQ(j["objectives"][i]["name"], cost_models()[i].name);
    EXPECT_EQ(j["objectives"][i]["fruit_space"].get<bool>(), static_cast<bool>(cost_models()[i].fruits));
  }
}

}  // namespace
}  // namespace pickopt::experiments
