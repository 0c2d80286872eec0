#pragma once
// Joint motion time of one segment q_a -> q_b (issue 10): every joint moves rest to rest with a trapezoidal or a
// symmetric 7-phase S-curve (jerk-limited) velocity profile under its own limits; the joints are synchronised, so
// the segment takes the slowest joint's time. Ma et al. 2023 eq. 3 ("big in big") slows the pick segment.
#include "pickopt/core/errors.hpp"
#include "pickopt/core/robot.hpp"

namespace pickopt::energy {

enum class MotionProfile { Trapezoid, SCurve };

/// Time (s) for one joint to travel |distance_rad| from rest to rest (closed forms; 0 for distance 0).
/// Trapezoid (j_max unused): triangular when |d| < v^2/a, t = 2 sqrt(|d|/a); else t = |d|/v + v/a.
/// S-curve (symmetric 7 phases, jerk +-j): with t_acc = v/a + a/j when v >= a^2/j (a reached), else 2 sqrt(v/j):
///   v reached  (|d| >= v t_acc):               t = |d|/v + t_acc;
///   a reached, v not (2 a^3/j^2 < |d| < v t_acc): t = a/j + sqrt((a/j)^2 + 4|d|/a);
///   neither    (|d| <= 2 a^3/j^2):             t = 4 cbrt(|d| / (2j)).
/// InputError for a non-finite distance, or a limit the profile needs that is not positive and finite.
double joint_move_time(double distance_rad, double v_max_rad_s, double a_max_rad_s2, double j_max_rad_s3,
                       MotionProfile profile);

struct MotionOptions {
  MotionProfile profile = MotionProfile::Trapezoid;
  double speed_scale = 1.0;  ///< multiplier of every joint's velocity limit, in (0, 1]; a and j limits unchanged
};
/// InputError at `where` (key `where.key + ".speed_scale"`, or "speed_scale") when speed_scale is outside (0, 1].
void validate(const MotionOptions& opt, const InputError::Where& where = {"option", 0, ""});

struct SegmentTime {
  double time_s = 0;       ///< the slowest joint's time: the others are slowed to arrive with it
  int slowest_joint = -1;  ///< index of that joint (lowest on ties); -1 when no joint moves
};
/// Synchronised segment from -> to (rad). InputError naming robot.source and the key joints[i].max_velocity_rad_s
/// (max_acceleration_rad_s2, max_jerk_rad_s3 for the S-curve) when a needed limit is not positive and finite, at
/// key "from"/"to" when a vector's size differs from robot.dof() or an entry is not finite, and as validate(opt).
SegmentTime segment_time(const RobotModel& robot, const JointVector& from, const JointVector& to,
                         const MotionOptions& opt);

/// Ma et al. 2023, eq. 3 (V1 = k V2): the pick segment's options from the approach / drop-off options, the velocity
/// scale divided by k (the paper: k = 10). InputError at `where` for k < 1 or not finite (the pick segment is
/// never faster than the approach), or when `approach` is invalid.
MotionOptions pick_segment_options(const MotionOptions& approach, double k,
                                   const InputError::Where& where = {"option", 0, "k"});

}  // namespace pickopt::energy
