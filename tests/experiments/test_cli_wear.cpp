// Issue 11, `pickopt wear` and the plan JSON's wear block: the block equals Ma's loss ratios recomputed from the
// plan's own waypoints, the ledger accumulates plans task by task, and bad ledgers, plans and robots are exit 2
// with the file and key named, the ledger left as it was; `pickopt energy fit` with a plan per measured run.
#include <gmock/gmock.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>

#include <fmt/format.h>

#include "pickopt/core/robot_io.hpp"
#include "pickopt/energy/wear.hpp"
#include "pickopt_test.hpp"

namespace pickopt {
namespace {

using ::testing::HasSubstr;
using nlohmann::json;
using test::run_pickopt;

class CliWear : public test::TempDirTest {
 protected:
  CliWear() : TempDirTest("pickopt_wear") {}
  void SetUp() override {
    TempDirTest::SetUp();
    fruits_ = write("fruits.csv", "id,x,y,z\n1,0.45,0.10,0.35\n2,0.40,-0.15,0.30\n3,0.50,0.05,0.45\n");
  }
  std::string file(const std::string& name) const { return path(name); }
  std::string plan(const std::string& robot, const std::string& name) {
    const auto r = run_pickopt({"plan", "--robot", robot, "--fruits", fruits_, "--solver", "multi-weight", "--format", "json"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    std::ofstream(file(name)) << r.out;
    return file(name);
  }
  static json read(const std::string& path) {
    std::ifstream in(path);
    return json::parse(in);
  }
  std::string fruits_;
};

TEST_F(CliWear, ThePlansWearBlockIsMaLossRatiosOfItsWaypoints) {
  const json p = read(plan("aubo_i5", "p.json"));
  const RobotModel robot = load_robot("aubo_i5");
  std::vector<JointVector> path{JointVector::Zero(6)};  // the plan starts at all zeros (Ma 4.2.1)
  for (const auto& f : p["fruits"])
    for (const char* w : {"pre_pick", "pick", "drop_off"}) {
      JointVector q(6);
      for (int i = 0; i < 6; ++i) q[i] = f["waypoints"][w][i].get<double>();
      path.push_back(q);
    }
  const auto expected = energy::rotation_wear(robot, path);
  ASSERT_EQ(p["wear"]["joints"].size(), 6u);
  for (std::size_t i = 0; i < 6; ++i) {
    const json& j = p["wear"]["joints"][i];
    EXPECT_EQ(j["name"], expected[i].name);
    EXPECT_NEAR(j["outer_rotation_deg"].get<double>(), expected[i].outer_rotation_deg, 1e-9);
    EXPECT_NEAR(j["inner_loss_ratio"].get<double>(), expected[i].inner_loss_ratio, 1e-18);
    EXPECT_GT(j["outer_loss_ratio"].get<double>(), 0);
  }
}

TEST_F(CliWear, TheLedgerAccumulatesPlansAndRefusesAnotherRobot) {
  const std::string p = plan("aubo_i5", "p.json"), ledger = file("wear.json");
  const auto a = run_pickopt({"wear", "--ledger", ledger, "--add", p, "--add", p, "--format", "json"});
  ASSERT_EQ(a.exit_code, 0) << a.err;
  const json j = json::parse(a.out);
  EXPECT_EQ(j["robot"], "aubo_i5");
  EXPECT_EQ(j["tasks"], 2);
  const json plan_json = read(p);
  for (std::size_t i = 0; i < 6; ++i) {
    const json& w = j["joints"][i];
    for (const char* k : {"inner_loss_ratio", "outer_loss_ratio", "gear_damage"}) ASSERT_TRUE(w[k].is_number()) << k;
    EXPECT_NEAR(w["outer_loss_ratio"].get<double>(), 2 * plan_json["wear"]["joints"][i]["outer_loss_ratio"].get<double>(), 1e-18);
  }
  EXPECT_NEAR(j["hours"].get<double>(), 2 * plan_json["totals"]["task_time_s"].get<double>() / 3600, 1e-12);
  const std::string before = read(ledger).dump();
  const auto other = run_pickopt({"wear", "--ledger", ledger, "--add", plan("rocr6", "r.json")});
  EXPECT_EQ(other.exit_code, 2);
  EXPECT_THAT(other.err, HasSubstr("the ledger is of robot 'aubo_i5'"));
  EXPECT_EQ(read(ledger).dump(), before);  // unchanged
  const auto show = run_pickopt({"wear", "--ledger", ledger});
  EXPECT_EQ(show.exit_code, 0) << show.err;
  EXPECT_THAT(show.out, HasSubstr("2 task(s)"));
}

TEST_F(CliWear, BadLedgersAndPlansAreExit2NamingTheFileAndKey) {
  const std::string p = plan("aubo_i5", "p.json"), ledger = file("wear.json");
  const auto none = run_pickopt({"wear", "--ledger", file("missing.json")});
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_THAT(none.err, HasSubstr("no such ledger"));
  ASSERT_EQ(run_pickopt({"wear", "--ledger", ledger, "--add", p}).exit_code, 0);
  std::ifstream in(ledger);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::ofstream(file("cut.json")) << text.substr(0, text.size() - 40);
  const auto cut = run_pickopt({"wear", "--ledger", file("cut.json")});
  EXPECT_EQ(cut.exit_code, 2);
  EXPECT_THAT(cut.err, HasSubstr("cut.json"));
  json old = read(p);
  old.erase("wear");
  std::ofstream(file("old.json")) << old.dump();
  const auto no_wear = run_pickopt({"wear", "--ledger", ledger, "--add", file("old.json")});
  EXPECT_EQ(no_wear.exit_code, 2);
  EXPECT_THAT(no_wear.err, HasSubstr("key 'wear'"));
  const auto threshold = run_pickopt({"wear", "--ledger", ledger, "--threshold", "1.5"});
  EXPECT_EQ(threshold.exit_code, 2);
  EXPECT_THAT(threshold.err, HasSubstr("'--threshold'"));
}

TEST_F(CliWear, EnergyFitTakesEachRunsQuantitiesFromItsPlanAndRecoversKnownCoefficients) {
  // six runs: different fruits and dwells; the "measured" energy is made from each plan's own quantities
  const double p0 = 40, mech = 1.3, copper = 0.5, rotation = 2.0;  // W, J/J, ohm, J/rad
  const char* sets[] = {"1,0.45,0.10,0.35\n2,0.40,-0.15,0.30\n", "1,0.50,0.05,0.45\n", "1,0.45,0.10,0.55\n2,0.35,0.20,0.40\n3,0.50,-0.05,0.30\n",
                        "1,0.40,-0.20,0.50\n", "1,0.55,0.00,0.35\n2,0.45,0.15,0.45\n", "1,0.30,0.25,0.30\n2,0.50,-0.10,0.55\n"};
  std::string csv = "id,measured_wh,time_s,plan\n";
  for (int k = 0; k < 6; ++k) {
    const std::string fruits = write(fmt::format("f{}.csv", k), fmt::format("id,x,y,z\n{}", sets[k]));
    const auto r = run_pickopt({"plan", "--robot", "aubo_i5", "--fruits", fruits, "--dwell", std::to_string(0.5 * k), "--format", "json"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::string name = fmt::format("plan{}.json", k);
    write(name, r.out);
    const json q = json::parse(r.out)["totals"]["fit_quantities"];
    const double t = q["task_time_s"].get<double>();
    const double joules = p0 * t + mech * q["mech_positive_j"].get<double>() + copper * q["copper_a2s"].get<double>() +
                          rotation * q["rotation_rad"].get<double>();
    csv += fmt::format("run{},{:.17g},{:.17g},{}\n", k, joules / 3600, t, name);  // plan paths relative to the runs file
  }
  const std::string runs = write("runs.csv", csv);
  const auto r = run_pickopt({"energy", "fit", "--runs", runs, "--format", "json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json f = json::parse(r.out);
  const std::map<std::string, double> expected{{"p0", p0}, {"mech", mech}, {"copper", copper}, {"rotation", rotation}};
  ASSERT_EQ(f["coefficients"].size(), 4u);
  for (const auto& c : f["coefficients"]) EXPECT_NEAR(c["value"].get<double>(), expected.at(c["term"].get<std::string>()), 1e-5) << c.dump();
  // a missing plan, a plan without the quantities and a row with both are exit 2 at the runs file's line
  write("bad1.csv", "id,measured_wh,time_s,plan\na,1,10,nowhere.json\n");
  const auto missing = run_pickopt({"energy", "fit", "--runs", path("bad1.csv")});
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_THAT(missing.err, HasSubstr("bad1.csv:2"));
  EXPECT_THAT(missing.err, HasSubstr("nowhere.json"));
  write("old.json", R"({"totals": {"task_time_s": 3}})");
  write("bad2.csv", "id,measured_wh,time_s,plan\na,1,10,old.json\n");
  const auto old = run_pickopt({"energy", "fit", "--runs", path("bad2.csv")});
  EXPECT_EQ(old.exit_code, 2);
  EXPECT_THAT(old.err, HasSubstr("totals.fit_quantities"));
  write("bad3.csv", "id,measured_wh,time_s,rotation_rad,plan\na,1,10,3,plan0.json\n");
  const auto both = run_pickopt({"energy", "fit", "--runs", path("bad3.csv")});
  EXPECT_EQ(both.exit_code, 2);
  EXPECT_THAT(both.err, HasSubstr("rotation_rad"));
}

}  // namespace
}  // namespace pickopt
