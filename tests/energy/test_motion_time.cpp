// Joint motion time (issue 10): trapezoid and S-curve closed forms, synchronised segments, Ma et al. 2023 eq. 3.
#include <gmock/gmock.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "pickopt/core/errors.hpp"
#include "pickopt/core/robot_io.hpp"
#include "pickopt/energy/motion_time.hpp"
#include "pickopt_test.hpp"

namespace pickopt::energy {
namespace {

using ::testing::HasSubstr;

// ---- an independent model of the S-curve: integrate its piecewise-constant jerk ---------------------------
struct Phase {
  double jerk_rad_s3;
  double duration_s;
};
struct Motion {
  double position_rad = 0, velocity_rad_s = 0, acceleration_rad_s2 = 0, time_s = 0;
  double peak_velocity_rad_s = 0, peak_acceleration_rad_s2 = 0;
};

/// Steps through the phases with small time steps; within a step the jerk is constant, so the cubic update is
/// exact and the result does not depend on the closed forms under test.
Motion integrate(const std::vector<Phase>& phases, int steps_per_phase = 1000) {
  Motion m;
  for (const Phase& ph : phases) {
    const double h = ph.duration_s / steps_per_phase;
    for (int s = 0; s < steps_per_phase; ++s) {
      const double jk = ph.jerk_rad_s3;
      m.position_rad += m.velocity_rad_s * h + m.acceleration_rad_s2 * h * h / 2 + jk * h * h * h / 6;
      m.velocity_rad_s += m.acceleration_rad_s2 * h + jk * h * h / 2;
      m.acceleration_rad_s2 += jk * h;
      m.peak_velocity_rad_s = std::max(m.peak_velocity_rad_s, m.velocity_rad_s);
      m.peak_acceleration_rad_s2 = std::max(m.peak_acceleration_rad_s2, m.acceleration_rad_s2);
    }
    m.time_s += ph.duration_s;
  }
  return m;
}

/// Symmetric 7-phase profile: jerk time tj, constant-acceleration time ta, cruise time tv.
std::vector<Phase> seven_phases(double j, double tj, double ta, double tv) {
  return {{j, tj}, {0, ta}, {-j, tj}, {0, tv}, {-j, tj}, {0, ta}, {j, tj}};
}

void expect_rest_to_rest(const Motion& m) {
  EXPECT_NEAR(m.velocity_rad_s, 0, 1e-12);
  EXPECT_NEAR(m.acceleration_rad_s2, 0, 1e-12);
}

constexpr auto kT = MotionProfile::Trapezoid;
constexpr auto kS = MotionProfile::SCurve;

// ---- trapezoid ---------------------------------------------------------------------------------------------
TEST(MotionTime, TrapezoidTriangularAndFullCasesMatchHandNumbers) {
  // v = 2 rad/s, a = 4 rad/s^2: v^2/a = 1 rad is the boundary.
  EXPECT_NEAR(joint_move_time(0.25, 2, 4, 0, kT), 0.5, 1e-15);         // 2 sqrt(0.25/4)
  EXPECT_NEAR(joint_move_time(-0.25, 2, 4, 0, kT), 0.5, 1e-15);        // direction does not matter
  EXPECT_NEAR(joint_move_time(1.0, 2, 4, 0, kT), 1.0, 1e-15);          // boundary: both forms give 1 s
  EXPECT_NEAR(joint_move_time(3.0, 2, 4, 0, kT), 2.0, 1e-15);          // 3/2 + 2/4
  EXPECT_NEAR(joint_move_time(2.0, 3.1416, 10, 0, kT), 2 / 3.1416 + 0.31416, 1e-15);
}

TEST(MotionTime, ZeroDistanceTakesNoTime) {
  EXPECT_EQ(joint_move_time(0, 2, 4, 0, kT), 0);
  EXPECT_EQ(joint_move_time(0, 2, 4, 50, kS), 0);
}

// ---- S-curve: every case against the integrated jerk profile -------------------------------------------------
TEST(MotionTime, SCurveAccelerationAndVelocityReached) {
  const double v = 3.1416, a = 8, j = 50;  // a^2/j = 1.28 < v: a is reached on the way to v
  const double tj = a / j, ta = v / a - tj, tv = 0.4;
  const Motion m = integrate(seven_phases(j, tj, ta, tv));
  expect_rest_to_rest(m);
  EXPECT_NEAR(m.peak_velocity_rad_s, v, 1e-12);
  EXPECT_NEAR(m.peak_acceleration_rad_s2, a, 1e-12);
  EXPECT_NEAR(joint_move_time(m.position_rad, v, a, j, kS), m.time_s, 1e-9);
  EXPECT_NEAR(m.time_s, 4 * 0.16 + 2 * (3.1416 / 8 - 0.16) + 0.4, 1e-12);  // hand number: 1.5254 s
}

TEST(MotionTime, SCurveAccelerationReachedVelocityNot) {
  const double v = 3.1416, a = 8, j = 50;
  const double tj = a / j, ta = 0.1;  // peak velocity a (tj + ta) = 2.08 < v
  const Motion m = integrate(seven_phases(j, tj, ta, 0));
  expect_rest_to_rest(m);
  EXPECT_NEAR(m.peak_velocity_rad_s, 2.08, 1e-12);
  EXPECT_NEAR(m.peak_acceleration_rad_s2, a, 1e-12);
  EXPECT_NEAR(joint_move_time(m.position_rad, v, a, j, kS), m.time_s, 1e-9);
  EXPECT_NEAR(m.time_s, 0.84, 1e-12);
}

TEST(MotionTime, SCurveNeitherAccelerationNorVelocityReached) {
  const double v = 3.1416, a = 8, j = 50;
  const double tj = 0.1;  // peak acceleration j tj = 5 < a, peak velocity j tj^2 = 0.5 < v
  const Motion m = integrate(seven_phases(j, tj, 0, 0));
  expect_rest_to_rest(m);
  EXPECT_NEAR(m.peak_acceleration_rad_s2, 5, 1e-12);
  EXPECT_NEAR(m.peak_velocity_rad_s, 0.5, 1e-12);
  EXPECT_NEAR(m.position_rad, 2 * j * tj * tj * tj, 1e-12);  // 0.1 rad
  EXPECT_NEAR(joint_move_time(m.position_rad, v, a, j, kS), 0.4, 1e-9);
}

TEST(MotionTime, SCurveVelocityReachedAccelerationNot) {
  const double v = 1, a = 8, j = 50;  // a^2/j = 1.28 > v: the velocity limit comes before a
  const double tj = std::sqrt(v / j), tv = 0.3;
  const Motion m = integrate(seven_phases(j, tj, 0, tv));
  expect_rest_to_rest(m);
  EXPECT_NEAR(m.peak_velocity_rad_s, v, 1e-12);
  EXPECT_LT(m.peak_acceleration_rad_s2, a);
  EXPECT_NEAR(joint_move_time(m.position_rad, v, a, j, kS), m.time_s, 1e-9);
  // and the same limits with a shorter move: neither reached, T = 4 cbrt(d / 2j)
  const Motion s = integrate(seven_phases(j, 0.08, 0, 0));
  EXPECT_LT(s.peak_velocity_rad_s, v);
  EXPECT_NEAR(joint_move_time(s.position_rad, v, a, j, kS), 0.32, 1e-9);
}

TEST(MotionTime, SCurveIsNeverFasterThanTrapezoidAndApproachesItForLargeJerk) {
  for (const double v : {0.5, 1.0, 3.1416})
    for (const double a : {2.0, 8.0, 10.0})
      for (double d = 0.001; d < 8; d *= 1.3) {
        const double tt = joint_move_time(d, v, a, 0, kT);
        EXPECT_GE(joint_move_time(d, v, a, 50, kS), tt - 1e-12) << "d=" << d << " v=" << v << " a=" << a;
        EXPECT_NEAR(joint_move_time(d, v, a, 1e9, kS), tt, 1e-3) << "d=" << d;
      }
  // full case: exactly a/j longer
  EXPECT_NEAR(joint_move_time(5, 3.1416, 8, 50, kS) - joint_move_time(5, 3.1416, 8, 0, kT), 8.0 / 50, 1e-12);
}

TEST(MotionTime, TimeIsMonotoneAndContinuousInDistance) {
  for (const auto profile : {kT, kS})
    for (const double v : {1.0, 3.1416}) {  // v < a^2/j and v > a^2/j
      double prev = 0;
      const double h = 1e-4;
      for (double d = h; d < 6; d += h) {
        const double t = joint_move_time(d, v, 8, 50, profile);
        EXPECT_GT(t, prev) << "d=" << d;
        EXPECT_LT(t - prev, 0.05) << "jump at d=" << d;  // no jump at a case boundary
        prev = t;
      }
    }
}

// ---- synchronised segments ----------------------------------------------------------------------------------
TEST(MotionTime, ShippedRobotsCarryTheAssumedJerkLimits) {
  const RobotModel r = load_robot("rocr6");
  EXPECT_DOUBLE_EQ(r.joints[0].max_jerk_rad_s3, 50);
  EXPECT_DOUBLE_EQ(r.joints[5].max_jerk_rad_s3, 80);
  EXPECT_DOUBLE_EQ(load_robot("aubo_i5").joints[2].max_jerk_rad_s3, 50);
  EXPECT_DOUBLE_EQ(load_robot("aubo_i5_zhang2024").joints[3].max_jerk_rad_s3, 80);
}

JointVector q6(double a, double b, double c, double d, double e, double f) {
  JointVector q(6);
  q << a, b, c, d, e, f;
  return q;
}

TEST(MotionTime, SegmentTakesTheSlowestJoint) {
  const RobotModel r = load_robot("rocr6");  // v = 3.1416; a = 8, 8, 8, 10, 10, 10; j = 50, 50, 50, 80, 80, 80
  const JointVector from = q6(0.05, -0.5, 0, 0.25, 1.0, 0.3);
  const JointVector to = q6(0.15, 0.5, 0.2, -0.25, -1.0, 0.3);  // moves 0.1, 1, 0.2, 0.5, 2, 0 rad
  // Trapezoid: joint 2 triangular 2 sqrt(1/8) = 0.707 s; joint 5 full 2/v + v/a = 0.951 s (slowest).
  const SegmentTime t = segment_time(r, from, to, {});
  EXPECT_EQ(t.slowest_joint, 4);
  EXPECT_NEAR(t.time_s, 2 / 3.1416 + 3.1416 / 10, 1e-12);
  EXPECT_NEAR(segment_time(r, to, from, {}).time_s, t.time_s, 1e-15);  // reversed segment, same time
  // S-curve: joint 2 (a reached, v not) 0.16 + sqrt(0.0256 + 0.5) = 0.885 s; joint 5 2/v + v/a + a/j = 1.076 s.
  const SegmentTime s = segment_time(r, from, to, {kS, 1.0});
  EXPECT_EQ(s.slowest_joint, 4);
  EXPECT_NEAR(s.time_s, 2 / 3.1416 + 3.1416 / 10 + 10.0 / 80, 1e-12);
  // Make joint 2 the slow one: lower its acceleration to 1 rad/s^2 -> triangular 2 sqrt(1/1) = 2 s.
  RobotModel slow = r;
  slow.joints[1].max_acceleration_rad_s2 = 1;
  const SegmentTime u = segment_time(slow, from, to, {});
  EXPECT_EQ(u.slowest_joint, 1);
  EXPECT_NEAR(u.time_s, 2.0, 1e-12);
  // No joint moves: no time, no slowest joint.
  const SegmentTime z = segment_time(r, from, from, {kS, 1.0});
  EXPECT_EQ(z.time_s, 0);
  EXPECT_EQ(z.slowest_joint, -1);
}

TEST(MotionTime, PickSegmentRunsAtOneTenthOfTheJointSpeed) {
  const RobotModel r = load_robot("rocr6");
  const JointVector from = q6(0.05, -0.5, 0, 0.25, 1.0, 0.3);
  const JointVector to = q6(0.15, 0.5, 0.2, -0.25, -1.0, 0.3);
  const MotionOptions approach;  // V1: the full limits
  const MotionOptions pick = pick_segment_options(approach, 10);  // Ma et al. 2023, eq. 3 with k = 10
  EXPECT_DOUBLE_EQ(pick.speed_scale, 0.1);
  EXPECT_EQ(pick.profile, approach.profile);
  const SegmentTime tp = segment_time(r, from, to, pick);
  const SegmentTime ta = segment_time(r, from, to, approach);
  // Joint 5 at v = 0.31416: v^2/a = 0.0099 rad < 2 rad, full trapezoid 2/0.31416 + 0.031416 = 6.398 s.
  EXPECT_EQ(tp.slowest_joint, 4);
  EXPECT_NEAR(tp.time_s, 2 / 0.31416 + 0.031416, 1e-12);
  EXPECT_GT(tp.time_s, 6 * ta.time_s);
  // A further scale composes: V2 = V1 / k of a slowed approach.
  EXPECT_DOUBLE_EQ(pick_segment_options({kS, 0.5}, 10).speed_scale, 0.05);
  EXPECT_DOUBLE_EQ(pick_segment_options(approach, 1).speed_scale, 1.0);
}

// ---- bad input ----------------------------------------------------------------------------------------------
template <class F>
InputError input_error(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError";
  return InputError({}, "", "");
}

TEST(MotionTime, ZeroVelocityLimitNamesTheRobotFileAndJoint) {
  RobotModel r = load_robot("rocr6");
  r.joints[2].max_velocity_rad_s = 0;
  const JointVector q = q6(0, 0, 0, 0, 0, 0);
  const InputError e = input_error([&] { segment_time(r, q, q, {}); });
  EXPECT_EQ(e.where().file, r.source);
  EXPECT_EQ(e.where().key, "joints[2].max_velocity_rad_s");
  EXPECT_THAT(e.what(), HasSubstr("joint 'joint3' velocity limit must be positive and finite"));
  r.joints[2].max_velocity_rad_s = 1;
  r.joints[4].max_acceleration_rad_s2 = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(input_error([&] { segment_time(r, q, q, {}); }).where().key, "joints[4].max_acceleration_rad_s2");
  EXPECT_THAT(input_error([&] { joint_move_time(1, 0, 4, 0, kT); }).what(), HasSubstr("v_max_rad_s"));
  EXPECT_THAT(input_error([&] { joint_move_time(1, 2, -4, 0, kT); }).what(), HasSubstr("a_max_rad_s2"));
  EXPECT_THAT(input_error([&] { joint_move_time(std::numeric_limits<double>::infinity(), 2, 4, 0, kT); }).what(), HasSubstr("distance_rad"));
}

TEST(MotionTime, UnknownJerkIsAnErrorOnlyForTheSCurve) {
  RobotModel r = load_robot("rocr6");
  r.joints[5].max_jerk_rad_s3 = 0;  // 0 = unknown (e.g. a URDF-loaded chain)
  const JointVector from = q6(0, 0, 0, 0, 0, 0), to = q6(0, 0, 0, 0, 0, 0.5);
  EXPECT_NEAR(segment_time(r, from, to, {}).time_s, 2 * std::sqrt(0.5 / 10), 1e-12);  // trapezoid needs no jerk
  const InputError e = input_error([&] { segment_time(r, from, to, {kS, 1.0}); });
  EXPECT_EQ(e.where().file, r.source);
  EXPECT_EQ(e.where().key, "joints[5].max_jerk_rad_s3");
  EXPECT_THAT(e.what(), HasSubstr("joint 'joint6' jerk limit"));
  EXPECT_THAT(e.what(), HasSubstr("S-curve"));
  EXPECT_THAT(input_error([&] { joint_move_time(1, 2, 4, 0, kS); }).what(), HasSubstr("j_max_rad_s3"));
}

TEST(MotionTime, WrongJointVectorSizeOrNonFiniteAngle) {
  const RobotModel r = load_robot("rocr6");
  JointVector five(5);
  five.setZero();
  const JointVector six = q6(0, 0, 0, 0, 0, 0);
  const InputError e = input_error([&] { segment_time(r, five, six, {}); });
  EXPECT_EQ(e.where().key, "from");
  EXPECT_THAT(e.what(), HasSubstr("(got '5 joint values')"));
  EXPECT_THAT(e.what(), HasSubstr("exactly 6 values"));
  EXPECT_EQ(input_error([&] { segment_time(r, six, five, {}); }).where().key, "to");
  JointVector bad = six;
  bad[3] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(input_error([&] { segment_time(r, six, bad, {}); }).where().key, "to[3]");
}

TEST(MotionTime, BadSpeedRatioAndSpeedScaleAreRejected) {
  for (const double k : {0.0, -1.0, 0.5, std::numeric_limits<double>::quiet_NaN(),
                         std::numeric_limits<double>::infinity()}) {
    const InputError e = input_error([&] { pick_segment_options({}, k); });
    EXPECT_EQ(e.where().key, "k");
    EXPECT_THAT(e.what(), HasSubstr("eq. 3"));
  }
  const InputError at = input_error([&] { pick_segment_options({}, 0, {"study.yaml", 7, "motion.k"}); });
  EXPECT_EQ(at.where().file, "study.yaml");
  EXPECT_EQ(at.where().line, 7);
  const RobotModel r = load_robot("rocr6");
  const JointVector q = q6(0, 0, 0, 0, 0, 0);
  for (const double s : {0.0, -0.1, 1.5, std::numeric_limits<double>::quiet_NaN()}) {
    const InputError e = input_error([&] { segment_time(r, q, q, {kT, s}); });
    EXPECT_EQ(e.where().key, "speed_scale");
    EXPECT_THAT(e.what(), HasSubstr("allowed: (0, 1]"));
  }
  EXPECT_EQ(input_error([&] { validate({kT, 2}, {"study.yaml", 3, "motion"}); }).where().key, "motion.speed_scale");
}

// ---- the reader's optional jerk key ------------------------------------------------------------------------
std::string one_joint_yaml(const std::string& extra) {
  return "name: t\nconvention: modified\ndh:\n  - [0, 0, 180, 0.122]\njoints:\n"
         "  - {name: j1, limits_deg: [-175, 175], max_velocity_rad_s: 2, max_acceleration_rad_s2: 8," + extra + "\n"
         "     rated_power_w: 200, gear_ratio: 121, rotor: {inner_rated_speed_rpm: 1000, outer_rated_speed_rpm: 30, life_h: 1000}}\n";
}

TEST(MotionTimeRobotYaml, JerkKeyIsOptionalAndMustBePositive) {
  EXPECT_EQ(robot_from_yaml(one_joint_yaml(""), "ok.yaml").joints[0].max_jerk_rad_s3, 0);
  EXPECT_EQ(robot_from_yaml(one_joint_yaml(" max_jerk_rad_s3: 40,"), "ok.yaml").joints[0].max_jerk_rad_s3, 40);
  for (const std::string bad : {"0", "-5", "nan", "inf", "abc"}) {
    const InputError e = input_error([&] { robot_from_yaml(one_joint_yaml(" max_jerk_rad_s3: " + bad + ","), "bad.yaml"); });
    EXPECT_EQ(e.where().file, "bad.yaml");
    EXPECT_EQ(e.where().line, 6);
    EXPECT_EQ(e.where().key, "joints[0].max_jerk_rad_s3") << e.what();
  }
}

}  // namespace
}  // namespace pickopt::energy
