// Robot models: D-H chains, FK against hand-computed poses, Jacobian against finite differences,
// YAML descriptions and their errors.
#include <gmock/gmock.h>

#include <cmath>

#include "pickopt/core/errors.hpp"
#include "pickopt/core/rng.hpp"
#include "pickopt/core/robot_io.hpp"
#include "pickopt_test.hpp"

namespace pickopt {
namespace {

using test::poses_near;

JointVector q6(double a, double b, double c, double d, double e, double f) {
  JointVector q(6);
  q << a, b, c, d, e, f;
  return q;
}

TEST(AuboI5, FlangeAtZeroMatchesAubosUrdfConvention) {
  const RobotModel r = load_robot("aubo_i5");
  const Eigen::Isometry3d t = fk(r, JointVector::Zero(6));
  EXPECT_NEAR(t.translation().x(), 0.0, 1e-12);
  EXPECT_NEAR(t.translation().y(), -0.2155, 1e-12);  // -(d2 + ... ) = -(0.1215 + 0.094)
  EXPECT_NEAR(t.translation().z(), 1.0085, 1e-12);   // 0.122 + 0.408 + 0.376 + 0.1025
}

TEST(AuboI5, HandComputedPoseWithShoulderTurned) {
  // q1 = 90 deg rotates the whole upright arm about the base z axis: (0, -0.2155) -> (0.2155, 0).
  const RobotModel r = load_robot("aubo_i5");
  const Eigen::Isometry3d t = fk(r, q6(M_PI / 2, 0, 0, 0, 0, 0));
  EXPECT_NEAR(t.translation().x(), 0.2155, 1e-12);
  EXPECT_NEAR(t.translation().y(), 0.0, 1e-12);
  EXPECT_NEAR(t.translation().z(), 1.0085, 1e-12);
}

TEST(AuboI5, HandComputedPoseWithUpperArmHorizontal) {
  // q2 = +-90 deg lays the straight arm (a2 + a3 + d5 = 0.8865 m above the shoulder) horizontal: the flange
  // z drops to the shoulder height 0.122 m and the horizontal distance is 0.8865 m along +-x.
  const RobotModel r = load_robot("aubo_i5");
  for (double s : {1.0, -1.0}) {
    const Eigen::Isometry3d t = fk(r, q6(0, s * M_PI / 2, 0, 0, 0, 0));
    EXPECT_NEAR(std::abs(t.translation().x()), 0.8865, 1e-12);
    EXPECT_NEAR(t.translation().y(), -0.2155, 1e-12);
    EXPECT_NEAR(t.translation().z(), 0.122, 1e-12);
  }
}

TEST(AuboI5, Zhang2024TableIsTheSameArmWithJoint2ShiftedByPi) {
  const RobotModel aubo = load_robot("aubo_i5");
  const RobotModel zhang = load_robot("aubo_i5_zhang2024");
  Rng rng(7);
  for (int k = 0; k < 100; ++k) {
    JointVector q(6);
    for (int i = 0; i < 6; ++i) q[i] = rng.uniform(-M_PI, M_PI);
    JointVector shifted = q;
    shifted[1] += M_PI;
    EXPECT_TRUE(poses_near(fk(zhang, q), fk(aubo, shifted), 1e-12));
  }
  EXPECT_LT(fk(zhang, JointVector::Zero(6)).translation().z(), 0.0);  // hangs downwards at q = 0
}

TEST(Kinematics, StandardAndModifiedDhDescribeTheSamePlanarArm) {
  // A planar 2R arm: standard rows [alpha, a, theta, d] = [0, l1], [0, l2];
  // modified rows carry the lengths one row later, with the last length in the tool.
  RobotModel std_arm, mod_arm;
  std_arm.convention = DhConvention::Standard;
  std_arm.dh = {{0, 0.3, 0, 0}, {0, 0.2, 0, 0}};
  mod_arm.convention = DhConvention::Modified;
  mod_arm.dh = {{0, 0, 0, 0}, {0, 0.3, 0, 0}};
  mod_arm.tool.translation() = Eigen::Vector3d(0.2, 0, 0);
  for (auto* r : {&std_arm, &mod_arm}) {
    r->joints.resize(2);
    build_chain_from_dh(*r);
  }
  JointVector q(2);
  q << 0.4, -1.1;
  const Eigen::Vector3d expected(0.3 * std::cos(0.4) + 0.2 * std::cos(0.4 - 1.1), 0.3 * std::sin(0.4) + 0.2 * std::sin(0.4 - 1.1), 0);
  EXPECT_LT((fk(std_arm, q).translation() - expected).norm(), 1e-12);
  EXPECT_LT((fk(mod_arm, q).translation() - expected).norm(), 1e-12);
}

TEST(Kinematics, JacobianMatchesFiniteDifferences) {
  for (const char* name : {"aubo_i5", "rocr6"}) {
    const RobotModel r = load_robot(name);
    Rng rng(3);
    for (int k = 0; k < 20; ++k) {
      JointVector q(6);
      for (int i = 0; i < 6; ++i) q[i] = rng.uniform(-3, 3);
      const auto jac = jacobian(r, q);
      const Eigen::Isometry3d t0 = fk(r, q);
      const double h = 1e-7;
      for (int i = 0; i < 6; ++i) {
        JointVector qh = q;
        qh[i] += h;
        const Eigen::Isometry3d t1 = fk(r, qh);
        const Eigen::Vector3d dv = (t1.translation() - t0.translation()) / h;
        const Eigen::AngleAxisd aa(t1.linear() * t0.linear().transpose());
        const Eigen::Vector3d dw = aa.axis() * aa.angle() / h;
        EXPECT_LT((dv - jac.block<3, 1>(0, i)).norm(), 1e-5) << name << " joint " << i;
        EXPECT_LT((dw - jac.block<3, 1>(3, i)).norm(), 1e-5) << name << " joint " << i;
      }
    }
  }
}

TEST(Robots, ShippedDescriptionsLoadWithTheirDocumentedFigures) {
  EXPECT_THAT(shipped_robot_names(), ::testing::ElementsAre("aubo_i5", "aubo_i5_zhang2024", "rocr6"));
  const RobotModel rocr6 = load_robot("rocr6");
  EXPECT_NEAR(rocr6.link_length_sum_m(), 0.980, 1e-12);  // Ma et al. 2023: L = 980 mm
  const double powers[] = {200, 200, 118, 59, 59, 59};    // Ma et al. 2023, Table 3
  for (int i = 0; i < 6; ++i) EXPECT_DOUBLE_EQ(rocr6.joints[static_cast<std::size_t>(i)].rated_power_w, powers[i]);
  const RobotModel aubo = load_robot("aubo_i5");
  EXPECT_NEAR(aubo.joints[0].upper_rad, 175 * M_PI / 180, 1e-15);
  EXPECT_DOUBLE_EQ(aubo.joints[0].max_velocity_rad_s, 2.5964);
  EXPECT_DOUBLE_EQ(aubo.joints[5].max_velocity_rad_s, 3.1105);
  EXPECT_DOUBLE_EQ(aubo.joints[0].gear_ratio, 121);
}

// ---- bad input ---------------------------------------------------------------------------------
std::string aubo_yaml() { return "name: t\nconvention: modified\ndh:\n  - [0, 0, 180, 0.122]\njoints:\n"
  "  - {name: j1, limits_deg: [-175, 175], max_velocity_rad_s: 2, max_acceleration_rad_s2: 8,\n"
  "     rated_power_w: 200, gear_ratio: 121, rotor: {inner_rated_speed_rpm: 1000, outer_rated_speed_rpm: 30, life_h: 1000}}\n"; }

void expect_input_error(const std::string& yaml, const std::string& key, int line, const std::string& fragment) {
  try {
    robot_from_yaml(yaml, "bad.yaml");
    ADD_FAILURE() << "no error for key " << key;
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, "bad.yaml");
    EXPECT_EQ(e.where().key, key) << e.what();
    if (line > 0) {
      EXPECT_EQ(e.where().line, line) << e.what();
    }
    EXPECT_THAT(e.what(), ::testing::HasSubstr(fragment));
  }
}

TEST(RobotYaml, ValidMinimalDescriptionLoads) {
  const RobotModel r = robot_from_yaml(aubo_yaml(), "ok.yaml");
  EXPECT_EQ(r.dof(), 1u);
}

TEST(RobotYaml, MissingKeyNamesKeyAndLine) {
  std::string y = aubo_yaml();
  y.replace(y.find("gear_ratio: 121, "), 17, "");
  expect_input_error(y, "joints[0].gear_ratio", 6, "missing key");
}

TEST(RobotYaml, MistypedKeyIsRejectedWithTheAllowedKeys) {
  std::string y = aubo_yaml();
  y.replace(y.find("gear_ratio"), 10, "gear_ration");
  expect_input_error(y, "joints[0].gear_ration", 7, "allowed:");
}

TEST(RobotYaml, DhRowOfWrongLength) {
  std::string y = aubo_yaml();
  y.replace(y.find("[0, 0, 180, 0.122]"), 18, "[0, 0, 180]");
  expect_input_error(y, "dh[0]", 4, "exactly 4 numbers");
}

TEST(RobotYaml, NonNumericValueAndUnknownConvention) {
  std::string y = aubo_yaml();
  y.replace(y.find("0.122"), 5, "abc");
  expect_input_error(y, "dh[0][3]", 4, "not a number");
  std::string c = aubo_yaml();
  c.replace(c.find("modified"), 8, "craig");
  expect_input_error(c, "convention", 2, "modified, standard");
}

TEST(RobotYaml, UnknownRobotNameListsTheShippedOnes) {
  try {
    load_robot("aubo_i7");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("aubo_i5, aubo_i5_zhang2024, rocr6"));
    EXPECT_EQ(e.where().key, "robot");  // the library names no command-line flag
  }
  // The caller says where the name came from (a descriptor key, a command-line option).
  try {
    load_robot("aubo_i7", {"study.yaml", 4, "scene.robot"});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, "study.yaml");
    EXPECT_EQ(e.where().line, 4);
    EXPECT_EQ(e.where().key, "scene.robot");
  }
}

std::vector<double> row_major(const Eigen::Isometry3d& t) {
  std::vector<double> v;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) v.push_back(t.matrix()(r, c));
  return v;
}

TEST(PoseFromRowMajor, AProperTransformIsReadBack) {
  const Eigen::Isometry3d t = pose_from_xyz_rpy({0.3, -0.2, 0.5}, {0.1, -0.7, 2.0});
  EXPECT_TRUE(poses_near(pose_from_row_major(row_major(t), {"command line", 0, "--pose"}), t, 1e-15));
}

TEST(PoseFromRowMajor, BadPosesAreInputErrorsAtTheGivenLocation) {
  const InputError::Where where{"command line", 0, "--pose"};
  const Eigen::Isometry3d t = pose_from_xyz_rpy({0.3, -0.2, 0.5}, {0.1, -0.7, 2.0});
  auto expect_refused = [&](std::vector<double> v, const std::string& what) {
    try {
      pose_from_row_major(v, where);
      FAIL() << what;
    } catch (const InputError& e) {
      EXPECT_EQ(e.where().file, "command line");
      EXPECT_EQ(e.where().key, "--pose");
      EXPECT_THAT(e.what(), ::testing::HasSubstr(what));
    }
  };
  std::vector<double> scaled = row_major(t);
  for (int k : {0, 1, 2}) scaled[static_cast<std::size_t>(k)] *= 1.01;  // not orthonormal
  expect_refused(scaled, "not a rotation");
  std::vector<double> mirrored = row_major(t);
  for (int k : {0, 4, 8}) mirrored[static_cast<std::size_t>(k)] *= -1;  // det -1
  expect_refused(mirrored, "not a rotation");
  std::vector<double> last = row_major(t);
  last[14] = 0.5;
  expect_refused(last, "last row");
  expect_refused(std::vector<double>(12, 0.0), "4x4");
  std::vector<double> nan = row_major(t);
  nan[3] = std::nan("");
  expect_refused(nan, "non-finite");
  // Without a location the key names the pose, not a flag.
  try {
    pose_from_row_major(last);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().key, "pose");
  }
}

TEST(RobotYaml, MoreJointsThanAJointVectorHoldsAreRefused) {
  std::string y = "name: t\nconvention: modified\ndh:\n";
  for (int i = 0; i <= kMaxJoints; ++i) y += "  - [0, 0.1, 0, 0]\n";
  y += "joints: []\n";
  expect_input_error(y, "dh", 4, "at most " + std::to_string(kMaxJoints));
}

TEST(RobotModel, BuildingAChainBeyondTheJointLimitIsAnInputError) {
  RobotModel r;
  r.name = "long";
  r.dh.assign(static_cast<std::size_t>(kMaxJoints) + 1, DhRow{});
  EXPECT_THROW(build_chain_from_dh(r), InputError);
  r.dh.resize(static_cast<std::size_t>(kMaxJoints));
  build_chain_from_dh(r);
  EXPECT_EQ(r.dof(), static_cast<std::size_t>(kMaxJoints));
}

// ---- mass properties, motors, idle power and payload (issue 11) ----------------------------------------------
std::string with_link_and_motor(const std::string& link, const std::string& motor) {
  std::string y = aubo_yaml();
  y.replace(y.find("life_h: 1000}}\n"), 15, "life_h: 1000},\n     link: " + link + ",\n     motor: " + motor + "}\n");
  return y;
}
const char* const kLink = "{mass_kg: 2, com_m: [0.1, 0, 0], inertia_kg_m2: [0.01, 0, 0, 0.02, 0, 0.02]}";
const char* const kMotor = "{torque_constant_nm_a: 0.07, resistance_ohm: 0.4, rotor_inertia_kg_m2: 2e-4, coulomb_nm: 1, viscous_nm_s: 0.5}";

TEST(RobotYaml, LinkAndMotorAreReadInSiUnits) {
  const RobotModel r = robot_from_yaml(with_link_and_motor(kLink, kMotor) + "idle_power_w: 46\npayload_kg: 0.5\n", "ok.yaml");
  const JointSpec& j = r.joints[0];
  EXPECT_TRUE(j.link.known);
  EXPECT_EQ(j.link.mass_kg, 2.0);
  EXPECT_EQ(j.link.com_m, Eigen::Vector3d(0.1, 0, 0));
  EXPECT_EQ(j.link.inertia_kg_m2.diagonal(), Eigen::Vector3d(0.01, 0.02, 0.02));
  EXPECT_EQ(j.motor.torque_constant_nm_a, 0.07);
  EXPECT_EQ(j.motor.winding_resistance_ohm, 0.4);
  EXPECT_EQ(j.motor.rotor_inertia_kg_m2, 2e-4);
  EXPECT_EQ(j.motor.coulomb_friction_nm, 1.0);
  EXPECT_EQ(j.motor.viscous_friction_nm_s, 0.5);
  EXPECT_EQ(r.idle_power_w, 46.0);
  EXPECT_EQ(r.payload_kg, 0.5);
  // Without the keys: unknown inertial, no motor data, no idle power, no payload.
  const RobotModel bare = robot_from_yaml(aubo_yaml(), "ok.yaml");
  EXPECT_FALSE(bare.joints[0].link.known);
  EXPECT_EQ(bare.joints[0].motor.winding_resistance_ohm, 0.0);
  EXPECT_EQ(bare.idle_power_w, 0.0);
  EXPECT_EQ(bare.payload_kg, 0.0);
  // The off-diagonal entries land symmetrically: [ixx, ixy, ixz, iyy, iyz, izz].
  const RobotModel off = robot_from_yaml(
      with_link_and_motor("{mass_kg: 1, com_m: [0, 0, 0], inertia_kg_m2: [0.3, 0.01, 0.02, 0.4, 0.03, 0.5]}", "{}"), "ok.yaml");
  Eigen::Matrix3d expected;
  expected << 0.3, 0.01, 0.02, 0.01, 0.4, 0.03, 0.02, 0.03, 0.5;
  EXPECT_EQ(off.joints[0].link.inertia_kg_m2, expected);
}

TEST(RobotYaml, ShippedArmsCarryTheirInertialsAndMotors) {
  const RobotModel aubo = load_robot("aubo_i5");
  EXPECT_DOUBLE_EQ(aubo.joints[1].link.mass_kg, 10.836261);  // AUBO URDF upperArm_Link
  EXPECT_DOUBLE_EQ(aubo.joints[1].link.com_m.x(), 0.2040);
  EXPECT_NEAR(aubo.joints[0].motor.torque_constant_nm_a * aubo.joints[0].gear_ratio, 8.72, 1e-10);  // URDF motor_constant
  EXPECT_NEAR(aubo.joints[5].motor.torque_constant_nm_a * aubo.joints[5].gear_ratio, 7.092, 1e-10);
  EXPECT_DOUBLE_EQ(aubo.joints[0].motor.rotor_inertia_kg_m2, 2.027236783e-4);  // URDF inertia, read as kg cm^2
  EXPECT_EQ(aubo.idle_power_w, 46.0);
  for (const std::string name : {"aubo_i5", "rocr6"})
    for (const JointSpec& j : load_robot(name).joints) EXPECT_TRUE(j.link.known) << name << " " << j.name;
}

TEST(RobotYaml, NegativeMassIsRejectedAtItsKeyAndLine) {
  expect_input_error(with_link_and_motor("{mass_kg: -2, com_m: [0, 0, 0], inertia_kg_m2: [1, 0, 0, 1, 0, 1]}", "{}"),
                     "joints[0].link.mass_kg", 8, "negative link mass");
}

TEST(RobotYaml, NonPositiveDefiniteInertiaIsRejected) {
  expect_input_error(with_link_and_motor("{mass_kg: 2, com_m: [0, 0, 0], inertia_kg_m2: [0.01, 0.5, 0, 0.01, 0, 0.01]}", "{}"),
                     "joints[0].link.inertia_kg_m2", 8, "not positive definite");
  expect_input_error(with_link_and_motor("{mass_kg: 2, com_m: [0, 0, 0], inertia_kg_m2: [0.01, 0, 0, 0.01, 0]}", "{}"),
                     "joints[0].link.inertia_kg_m2", 8, "exactly 6 numbers");
  // All zero is a point mass and accepted.
  EXPECT_NO_THROW(robot_from_yaml(with_link_and_motor("{mass_kg: 2, com_m: [0.5, 0, 0], inertia_kg_m2: [0, 0, 0, 0, 0, 0]}", "{}"), "ok.yaml"));
}

TEST(RobotYaml, NegativeResistanceAndUnknownMotorKeyAreRejected) {
  expect_input_error(with_link_and_motor(kLink, "{torque_constant_nm_a: 0.07, resistance_ohm: -0.4}"),
                     "joints[0].motor.resistance_ohm", 9, "must not be negative");
  expect_input_error(with_link_and_motor(kLink, "{torque_constant: 0.07}"), "joints[0].motor.torque_constant", 9, "allowed:");
}

TEST(RobotYaml, ZeroGearRatioIsRejected) {
  std::string y = aubo_yaml();
  y.replace(y.find("gear_ratio: 121"), 15, "gear_ratio: 0");
  expect_input_error(y, "joints[0].gear_ratio", 7, "must be positive");
}

TEST(RobotYaml, RatedTorqueIsOptionalPositiveAndReadFromTheShippedArms) {
  std::string y = aubo_yaml();
  EXPECT_EQ(robot_from_yaml(y, "ok.yaml").joints[0].rotor.rated_torque_nm, 0.0);  // absent: unknown
  y.replace(y.find("life_h: 1000}"), 13, "life_h: 1000, rated_torque_nm: -3}");
  expect_input_error(y, "joints[0].rotor.rated_torque_nm", 7, "must be positive");
  const RobotModel aubo = load_robot("aubo_i5");
  EXPECT_EQ(aubo.joints[0].rotor.rated_torque_nm, 133.0);  // AUBO URDF <limit effort>
  EXPECT_EQ(aubo.joints[5].rotor.rated_torque_nm, 13.5);
  for (const JointSpec& j : load_robot("rocr6").joints) EXPECT_GT(j.rotor.rated_torque_nm, 0) << j.name;
}

TEST(RobotYaml, NegativeIdlePowerOrPayloadIsRejected) {
  expect_input_error(aubo_yaml() + "idle_power_w: -5\n", "idle_power_w", 8, "must not be negative");
  expect_input_error(aubo_yaml() + "payload_kg: -0.1\n", "payload_kg", 8, "must not be negative");
}

}  // namespace
}  // namespace pickopt
