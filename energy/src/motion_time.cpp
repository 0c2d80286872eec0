#include "pickopt/energy/motion_time.hpp"

#include <algorithm>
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

bool limits_ok(const JointSpec& js, MotionProfile profile) {
  return positive_finite(js.max_velocity_rad_s) && positive_finite(js.max_acceleration_rad_s2) &&
         (profile != MotionProfile::SCurve || positive_finite(js.max_jerk_rad_s3));
}

// segment_time's limit checks with their messages (InputError at joints[i].<limit>); called when limits_ok fails.
void check_joint_limits(const RobotModel& robot, std::size_t i, MotionProfile profile) {
  const JointSpec& js = robot.joints[i];
  const std::string path = "joints[" + std::to_string(i) + "].";
  const std::string joint = "joint '" + js.name + "' ";
  check_limit(js.max_velocity_rad_s, {robot.source, 0, path + "max_velocity_rad_s"}, joint + "velocity limit", "rad/s",
              profile);
  check_limit(js.max_acceleration_rad_s2, {robot.source, 0, path + "max_acceleration_rad_s2"},
              joint + "acceleration limit", "rad/s^2", profile);
  if (profile == MotionProfile::SCurve)
    check_limit(js.max_jerk_rad_s3, {robot.source, 0, path + "max_jerk_rad_s3"},
                joint + "jerk limit (0 = unknown)", "rad/s^3", profile);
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
    if (!limits_ok(js, opt.profile)) check_joint_limits(robot, i, opt.profile);  // builds the messages only on failure
    const auto k = static_cast<Eigen::Index>(i);
    const double t = joint_move_time(to[k] - from[k], js.max_velocity_rad_s * opt.speed_scale,
                                     js.max_acceleration_rad_s2, js.max_jerk_rad_s3, opt.profile);
    if (t > out.time_s) out = {t, static_cast<int>(i)};
  }
  return out;
}

SegmentTrajectory::SegmentTrajectory(const RobotModel& robot, const JointVector& from, const JointVector& to,
                                     const MotionOptions& opt)
    : from_(from), to_(to), delta_(to - from) {
  const SegmentTime st = segment_time(robot, from, to, opt);
  duration_s_ = st.time_s;
  slowest_joint_ = st.slowest_joint;
  if (st.slowest_joint < 0 || !(st.time_s > 0)) return;
  const JointSpec& js = robot.joints[static_cast<std::size_t>(st.slowest_joint)];
  const double d = std::abs(delta_[st.slowest_joint]);
  const double v = js.max_velocity_rad_s * opt.speed_scale, a = js.max_acceleration_rad_s2;
  // The slowest joint's profile in its own units (rad), normalised by d to s in [0, 1].
  if (opt.profile == MotionProfile::Trapezoid) {
    if (d < v * v / a) {  // triangular, as trapezoid_time
      const double ta = std::sqrt(d / a);
      add_phase(ta, 0, a / d);
      add_phase(ta, 0, -a / d);
    } else {
      add_phase(v / a, 0, a / d);
      add_phase(d / v - v / a, 0, 0);
      add_phase(v / a, 0, -a / d);
    }
  } else {
    const double j = js.max_jerk_rad_s3;
    double tj = a / j, ta = 0, tv = 0;  // jerk, constant-acceleration and cruise times, as scurve_time's cases
    const double t_acc = v * j >= a * a ? v / a + tj : 2 * std::sqrt(v / j);
    if (d >= v * t_acc) {
      if (v * j >= a * a) ta = v / a - tj;
      else tj = std::sqrt(v / j);
      tv = d / v - t_acc;
    } else if (d <= 2 * a * a * a / (j * j)) {
      tj = std::cbrt(d / (2 * j));
    } else {
      ta = (std::sqrt(tj * tj + 4 * d / a) - tj) / 2 - tj;  // d = a (tj + ta)(2 tj + ta)
    }
    const double jn = j / d, cont = std::nan("");
    add_phase(tj, jn, 0);
    add_phase(ta, 0, cont);
    add_phase(tj, -jn, cont);
    add_phase(tv, 0, cont);
    add_phase(tj, -jn, cont);
    add_phase(ta, 0, cont);
    add_phase(tj, jn, cont);
  }
  boundaries_[phase_count_] = duration_s_;  // the closed form's time; the sum of the phases differs by rounding only
}

// Appends a phase starting where the previous one ends; start_acceleration NaN = continue the previous acceleration.
void SegmentTrajectory::add_phase(double duration_s, double jerk, double start_acceleration) {
  if (!(duration_s > 0)) return;
  Phase p;
  double t0 = 0;
  if (phase_count_ > 0) {
    const Phase& q = phases_[phase_count_ - 1];
    const double h = boundaries_[phase_count_] - boundaries_[phase_count_ - 1];
    p.s = q.s + q.v * h + q.a * h * h / 2 + q.jerk * h * h * h / 6;
    p.v = q.v + q.a * h + q.jerk * h * h / 2;
    p.a = q.a + q.jerk * h;
    t0 = boundaries_[phase_count_];
  }
  if (!std::isnan(start_acceleration)) p.a = start_acceleration;
  p.jerk = jerk;
  phases_[phase_count_] = p;
  boundaries_[phase_count_] = t0;
  boundaries_[++phase_count_] = t0 + duration_s;
}

void SegmentTrajectory::sample(double t_s, JointState& out) const {
  double s = 0, v = 0, a = 0;
  if (phase_count_ > 0) {
    const double t = std::clamp(t_s, 0.0, duration_s_);
    std::size_t k = 0;
    while (k + 1 < phase_count_ && t >= boundaries_[k + 1]) ++k;
    const Phase& p = phases_[k];
    const double h = t - boundaries_[k];
    s = p.s + p.v * h + p.a * h * h / 2 + p.jerk * h * h * h / 6;
    v = p.v + p.a * h + p.jerk * h * h / 2;
    a = p.a + p.jerk * h;
    if (t >= duration_s_) {  // arrive exactly: q(T) = to
      out.q = to_;
      out.qd.setZero(to_.size());
      out.qdd.setZero(to_.size());
      return;
    }
  }
  out.q = from_ + delta_ * s;
  out.qd = delta_ * v;
  out.qdd = delta_ * a;
}

JointState SegmentTrajectory::at(double t_s) const {
  JointState out;
  sample(t_s, out);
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
