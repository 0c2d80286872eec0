// Issue 11, joint wear (energy/wear.hpp): Ma et al. 2023's life angles and loss ratios (eq. 7, Table 9) by hand, the
// gear rating rule's closed forms, and the wear ledger: round trip, forecast, refusals (another robot, other rotors,
// a truncated or edited file) and an interrupted write that leaves the previous ledger intact.
#include <gmock/gmock.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <sys/resource.h>
#include <unistd.h>

#include <csignal>

#include "pickopt/core/robot_io.hpp"
#include "pickopt/energy/joint_weights.hpp"
#include "pickopt/energy/wear.hpp"
#include "pickopt_test.hpp"

namespace pickopt::energy {
namespace {

using ::testing::HasSubstr;

using test::input_error;

JointVector q6(double a, double b, double c, double d, double e, double f) {
  JointVector q(6);
  q << a, b, c, d, e, f;
  return q;
}

TEST(Wear, MaLifeAnglesAndLossRatiosOfATwoFruitPathByHand) {
  // Ma 2023 section 6: 1000 h at 1000 rpm (inner) and 30 rpm (outer)
  EXPECT_DOUBLE_EQ(rotor_life_angle_deg(1000, 1000), 2.16e10);
  EXPECT_DOUBLE_EQ(rotor_life_angle_deg(30, 1000), 6.48e8);
  const RobotModel robot = load_robot("aubo_i5");  // gear ratios 121 (big joints) and 101 (wrist), Ma's rotors
  const double d = M_PI / 180;
  // start -> fruit 1 -> drop-off -> fruit 2: joint 1 turns 30 + 20 + 50 deg, joint 4 turns 10 deg back and forth
  const std::vector<JointVector> path{q6(0, 0, 0, 0, 0, 0), q6(30 * d, 0, 0, 10 * d, 0, 0), q6(10 * d, 0, 0, 0, 0, 0),
                                      q6(60 * d, 0, 0, 10 * d, 0, 0)};
  const auto w = rotation_wear(robot, path);
  ASSERT_EQ(w.size(), 6u);
  EXPECT_EQ(w[0].name, "shoulder_joint");
  EXPECT_NEAR(w[0].outer_rotation_deg, 100, 1e-9);
  EXPECT_NEAR(w[0].inner_rotation_deg, 100 * 121, 1e-7);
  EXPECT_NEAR(w[0].outer_loss_ratio, 100 / 6.48e8, 1e-20);
  EXPECT_NEAR(w[0].inner_loss_ratio, 12100 / 2.16e10, 1e-20);
  EXPECT_NEAR(w[3].outer_rotation_deg, 30, 1e-9);
  EXPECT_NEAR(w[3].inner_rotation_deg, 30 * 101, 1e-7);
  EXPECT_EQ(w[1].outer_rotation_deg, 0);
  EXPECT_EQ(w[0].gear_damage, 0);  // rotation alone: no torques
  // Ma Table 9's inner ratios are 30x the outer ones: an inner factor of 1000 (papers README), not a gear ratio
  WearOptions ma;
  ma.inner_factor = 1000;
  const auto t9 = rotation_wear(robot, path, ma);
  EXPECT_NEAR(t9[0].inner_loss_ratio / t9[0].outer_loss_ratio, 30, 1e-9);
}

TEST(Wear, GearRatingRuleClosedForms) {
  const GearRating r{50, 2000, 7000};  // T_N 50 Nm, n_N 2000 rpm, L_n 7000 h
  // running at the rated torque and speed for the rated life uses the whole life
  EXPECT_NEAR(gear_damage(r, 2000, 50, 7000 * 3600.0), 1.0, 1e-12);
  EXPECT_NEAR(gear_damage(r, -2000, -25, 7000 * 3600.0), 1.0 / 8, 1e-12);  // half the torque: 1/8 (cubic), signs do not matter
  EXPECT_NEAR(gear_damage(r, 1000, 50, 3600.0), 0.5 / 7000, 1e-15);       // half the speed for one hour
  EXPECT_EQ(gear_damage(r, 0, 50, 10), 0);
  const auto bad = input_error([&] { gear_damage({0, 2000, 7000}, 1, 1, 1); });
  ASSERT_TRUE(bad.has_value());
  EXPECT_THAT(bad->what(), HasSubstr("rated torque"));
}

TEST(Wear, BadRotorsAreInputErrorsNamingTheJoint) {
  RobotModel robot = load_robot("aubo_i5");
  robot.joints[2].rotor.life_h = 0;
  const auto e = input_error([&] { rotation_wear(robot, {q6(0, 0, 0, 0, 0, 0)}); });
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->where().key, "joints[2].rotor");
  EXPECT_THAT(e->what(), HasSubstr("foreArm_joint"));
  robot = load_robot("aubo_i5");
  robot.joints[0].gear_ratio = 0;
  const auto g = input_error([&] { rotation_wear(robot, {q6(0, 0, 0, 0, 0, 0)}); });
  ASSERT_TRUE(g.has_value());
  EXPECT_EQ(g->where().key, "joints[0].gear_ratio");
  const auto size = input_error([&] { rotation_wear(load_robot("aubo_i5"), {JointVector::Zero(5)}); });
  ASSERT_TRUE(size.has_value());
  EXPECT_THAT(size->allowed(), HasSubstr("6 joint angles"));
}

class Ledger : public test::TempDirTest {
 protected:
  Ledger() : TempDirTest("pickopt_ledger") {}
  void SetUp() override {
    TempDirTest::SetUp();
    path_ = path("wear.json");
  }
  LedgerTask task(double joint1_deg, double seconds) const {
    const double d = M_PI / 180;
    LedgerTask t;
    t.source = "plan.json";
    t.task_time_s = seconds;
    t.joints = rotation_wear(robot_, {q6(0, 0, 0, 0, 0, 0), q6(joint1_deg * d, 0, 0, 0, 0, 0)});
    t.joints[0].gear_damage = 1e-6;
    return t;
  }
  RobotModel robot_ = load_robot("aubo_i5");
  std::string path_;
};

TEST_F(Ledger, RoundTripAccumulatesAndForecasts) {
  WearLedger l = new_wear_ledger(robot_);
  const InputError::Where at{"command line", 0, "--add"};
  add_task(l, robot_.name, wear_fingerprint(robot_), task(90, 1800), at);
  add_task(l, robot_.name, wear_fingerprint(robot_), task(30, 1800), at);
  write_wear_ledger(path_, l, at);
  const WearLedger r = read_wear_ledger(path_);
  EXPECT_EQ(r.robot, "aubo_i5");
  ASSERT_EQ(r.tasks.size(), 2u);
  EXPECT_NEAR(r.joints[0].outer_rotation_deg, 120, 1e-9);
  EXPECT_NEAR(r.joints[0].gear_damage, 2e-6, 1e-18);
  EXPECT_NEAR(r.hours(), 1.0, 1e-12);
  // forecast at 90 % of life: joint 1's gear measure (1e-6 per task) gets there first: (0.9 - 2e-6) / 1e-6 tasks
  const auto f = forecast(r, 0.9);
  ASSERT_EQ(f.size(), 6u);
  EXPECT_EQ(f[0].limiting, "gear");
  EXPECT_NEAR(f[0].tasks_left, (0.9 - 2e-6) / 1e-6, 1e-3);
  EXPECT_NEAR(f[0].hours_left, f[0].tasks_left * 0.5, 1e-6);
  EXPECT_TRUE(std::isinf(f[1].tasks_left));  // joint 2 never moved
  EXPECT_THROW(forecast(r, 1.5), InputError);
}

TEST_F(Ledger, AnotherRobotOrOtherRotorsAreRefused) {
  WearLedger l = new_wear_ledger(robot_);
  const InputError::Where at{"command line", 0, "--add"};
  const RobotModel other = load_robot("rocr6");
  const auto e = input_error([&] { add_task(l, other.name, wear_fingerprint(other), task(10, 1), at); });
  ASSERT_TRUE(e.has_value());
  EXPECT_THAT(e->what(), HasSubstr("the ledger is of robot 'aubo_i5'"));
  RobotModel changed = robot_;
  changed.joints[0].gear_ratio = 100;
  const auto f = input_error([&] { add_task(l, changed.name, wear_fingerprint(changed), task(10, 1), at); });
  ASSERT_TRUE(f.has_value());
  EXPECT_THAT(f->what(), HasSubstr("other joints or rotors"));
  EXPECT_TRUE(l.tasks.empty());
}

TEST_F(Ledger, TruncatedOrEditedFilesAreInputErrorsAndAFailedWriteKeepsTheOldLedger) {
  WearLedger l = new_wear_ledger(robot_);
  const InputError::Where at{"command line", 0, "--add"};
  add_task(l, robot_.name, wear_fingerprint(robot_), task(90, 60), at);
  write_wear_ledger(path_, l, at);
  std::ifstream in(path_);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string cut = (dir_ / "cut.json").string();
  std::ofstream(cut) << text.substr(0, text.size() / 2);
  const auto t = input_error([&] { read_wear_ledger(cut); });
  ASSERT_TRUE(t.has_value());
  EXPECT_EQ(t->where().file, cut);
  EXPECT_THAT(t->what(), HasSubstr("truncated"));
  std::string edited = text;
  const auto at_rot = edited.find("\"outer_rotation_deg\": 90");
  ASSERT_NE(at_rot, std::string::npos) << text;
  edited.replace(at_rot, 24, "\"outer_rotation_deg\": 10");
  const std::string ed = (dir_ / "edited.json").string();
  std::ofstream(ed) << edited;
  const auto e = input_error([&] { read_wear_ledger(ed); });
  ASSERT_TRUE(e.has_value());
  EXPECT_THAT(e->what(), HasSubstr("not the sum of the tasks"));
  // a write that cannot complete (a file-size limit makes write() fail half-way, as a full disk would) leaves the
  // previous ledger as it was
  for (int k = 0; k < 200; ++k) add_task(l, robot_.name, wear_fingerprint(robot_), task(10, 60), at);
  struct rlimit old {};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &old), 0);
  auto* previous = std::signal(SIGXFSZ, SIG_IGN);
  struct rlimit small = old;
  small.rlim_cur = 16 * 1024;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  bool threw = false;
  try {
    write_wear_ledger(path_, l, at);
  } catch (const std::exception&) {
    threw = true;
  }
  ::setrlimit(RLIMIT_FSIZE, &old);
  std::signal(SIGXFSZ, previous);
  EXPECT_TRUE(threw);
  EXPECT_EQ(read_wear_ledger(path_).tasks.size(), 1u);
}

}  // namespace
}  // namespace pickopt::energy
