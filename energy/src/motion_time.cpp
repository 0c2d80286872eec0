#include "pickopt/energy/motion_time.hpp"

#include <cmath>
#include <cstdio>
#include <string>

#include "pickopt/core/errors.hpp"

namespace pickopt::energy {
namespace {

std::string number_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

bool positive_finite(double v) { return std::isfinite(v) && v > 0; }

const char* profile_name(MotionProfile p) { return p == MotionProfile::SCurve ? "S-curve" : "trapezoid"; }

double trapezoid_time(double d, double v, double a) {
  if (d < v * v / a) return 2 * std::sqrt(d / a);  // triangular: v never reached
  return d / v + v / a;
}

double scurve_time(double d, double v, double a, double j) {
  const double tj = a / j;                                               // ramp of the acceleration 0 -> a
  const double t_acc = v * j >= a * a ? v / a + tj : 2 * std::sqrt(v / j);  // rest -> v (a reached or not)
  if (d >= v * t_acc) return d / v + t_acc;                             // cruise at v
  if (d <= 2 * a * a * a / (j * j)) return 4 * std::cbrt(d / (2 * j));   // neither a nor v reached
  return tj + std::sqrt(tj * tj + 4 * d / a);                           // a reached, v not
}

void check_limit(double value, const InputError::Where& where, const std::string& what, const std::string& unit,
                 MotionProfile profile) {
  if (!positive_finite(value))
    throw InputError(where, number_text(value), what + " must be positive and finite for the " + profile_name(profile) +
                     " profile", "> 0 " + unit);
}

void check_vector(const RobotModel& robot, const JointVector& q, const std::string& key) {
  if (static_cast<std::size_t>(q.size()) != robot.dof())
    throw InputError({"", 0, key}, std::to_string(q.size()) + " joint values",
                     "joint vector size differs from the robot's joint count (robot '" + robot.name + "')",
                     "exactly " + std::to_string(robot.dof()) + " values");
  for (Eigen::Index i = 0; i < q.size(); ++i)
    if (!std::isfinite(q[i]))
      throw InputError({"", 0, key + "[" + std::to_string(i) + "]"}, number_text(q[i]), "joint angle is not finite",
                       "a finite angle in rad");
}

}  // namespace

double joint_move_time(double distance_rad, double v_max_rad_s, double a_max_rad_s2, double j_max_rad_s3,
                       MotionProfile profile) {
  if (!std::isfinite(distance_rad))
    throw InputError({"", 0, "distance_rad"}, number_text(distance_rad), "distance is not finite", "a finite distance in rad");
  check_limit(v_max_rad_s, {"", 0, "v_max_rad_s"}, "velocity limit", "rad/s", profile);
  check_limit(a_max_rad_s2, {"", 0, "a_max_rad_s2"}, "acceleration limit", "rad/s^2", profile);
  if (profile == MotionProfile::SCurve)
    check_limit(j_max_rad_s3, {"", 0, "j_max_rad_s3"}, "jerk limit", "rad/s^3", profile);
  const double d = std::abs(distance_rad);
  if (d == 0) return 0;
  return profile == MotionProfile::SCurve ? scurve_time(d, v_max_rad_s, a_max_rad_s2, j_max_rad_s3)
                                          : trapezoid_time(d, v_max_rad_s, a_max_rad_s2);
}

void validate(const MotionOptions& opt, const InputError::Where& where) {
  if (!(std::isfinite(opt.speed_scale) && opt.speed_scale > 0 && opt.speed_scale <= 1)) {
    InputError::Where w = where;
    w.key = where.key.empty() ? "speed_scale" : where.key + ".speed_scale";
    throw InputError(w, number_text(opt.speed_scale), "velocity-limit scale out of range", "(0, 1]");
  }
}

SegmentTime segment_time(const RobotModel& robot, const JointVector& from, const JointVector& to,
                         const MotionOptions& opt) {
  validate(opt);
  check_vector(robot, from, "from");
  check_vector(robot, to, "to");
  if (robot.joints.size() != robot.dof())
    throw InputError({robot.source, 0, "joints"}, std::to_string(robot.joints.size()) + " joints",
                     "joint specification count differs from the chain", "exactly " + std::to_string(robot.dof()));
  SegmentTime out;
  for (std::size_t i = 0; i < robot.dof(); ++i) {
    const JointSpec& js = robot.joints[i];
    const std::string path = "joints[" + std::to_string(i) + "].";
    const std::string joint = "joint '" + js.name + "' ";
    check_limit(js.max_velocity_rad_s, {robot.source, 0, path + "max_velocity_rad_s"}, joint + "velocity limit", "rad/s",
                opt.profile);
    check_limit(js.max_acceleration_rad_s2, {robot.source, 0, path + "max_acceleration_rad_s2"},
                joint + "acceleration limit", "rad/s^2", opt.profile);
    if (opt.profile == MotionProfile::SCurve)
      check_limit(js.max_jerk_rad_s3, {robot.source, 0, path + "max_jerk_rad_s3"},
                  joint + "jerk limit (0 = unknown)", "rad/s^3", opt.profile);
    const auto k = static_cast<Eigen::Index>(i);
    const double t = joint_move_time(to[k] - from[k], js.max_velocity_rad_s * opt.speed_scale,
                                     js.max_acceleration_rad_s2, js.max_jerk_rad_s3, opt.profile);
    if (t > out.time_s) out = {t, static_cast<int>(i)};
  }
  return out;
}

MotionOptions pick_segment_options(const MotionOptions& approach, double k, const InputError::Where& where) {
  validate(approach);
  if (!(std::isfinite(k) && k >= 1))
    throw InputError(where, number_text(k), "speed ratio k of Ma et al. 2023 eq. 3 (V1 = k V2) out of range",
                     ">= 1 (finite; the paper uses 10)");
  MotionOptions pick = approach;
  // Ma et al. 2023, eq. 3: V2 = V1 / k; only the velocity limits scale, acceleration and jerk limits stay the joints'.
  pick.speed_scale = approach.speed_scale / k;
  return pick;
}

}  // namespace pickopt::energy
