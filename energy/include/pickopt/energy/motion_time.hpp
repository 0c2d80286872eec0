#pragma once
// Joint motion time of one segment q_a -> q_b (issue 10): every joint moves rest to rest with a trapezoidal or a
// symmetric 7-phase S-curve (jerk-limited) velocity profile under its own limits; the joints are synchronised, so
// the segment takes the slowest joint's time. Ma et al. 2023 eq. 3 ("big in big") slows the pick segment.
#include <array>
#include <span>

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

/// Position, velocity and acceleration of every joint at one instant (rad, rad/s, rad/s^2).
struct JointState {
  JointVector q, qd, qdd;
};

/// The synchronised segment from -> to as a function of time: the slowest joint (segment_time's) follows its own
/// rest-to-rest profile (trapezoid: 2-3 phases, S-curve: up to 7) and every other joint follows the same normalised
/// path s(t) in [0, 1], q_i(t) = from_i + (to_i - from_i) s(t), so all arrive together and the motion is a straight
/// line in joint space; duration_s() equals segment_time(...).time_s. A joint other than the slowest moves with
/// |to_i - from_i| / |to_k - from_k| times the slowest joint's velocity and acceleration, which is within its own
/// limits when its limits are at least that ratio of joint k's (true for the shipped robots' joint groups; not checked).
/// Within one phase s(t) is a polynomial of degree <= 3, so a quadrature per phase sees a smooth integrand.
/// The constructor throws as segment_time; sample() allocates nothing and clamps t to [0, duration_s()].
class SegmentTrajectory {
 public:
  SegmentTrajectory(const RobotModel& robot, const JointVector& from, const JointVector& to, const MotionOptions& opt);

  double duration_s() const { return duration_s_; }
  int slowest_joint() const { return slowest_joint_; }
  /// Phase boundaries 0 = t_0 < t_1 < ... < t_m = duration_s() (empty when no joint moves); phases of zero length
  /// are left out.
  std::span<const double> phase_boundaries_s() const { return {boundaries_.data(), phase_count_ == 0 ? 0u : phase_count_ + 1u}; }
  /// The state at time t (s). `out` is resized to dof() (no allocation: JointVector is inline).
  void sample(double t_s, JointState& out) const;
  JointState at(double t_s) const;

 private:
  struct Phase {  // normalised path at the phase start: s, ds/dt, d2s/dt2, and the constant jerk within the phase
    double s = 0, v = 0, a = 0, jerk = 0;
  };
  void add_phase(double duration_s, double jerk, double start_acceleration);
  JointVector from_, to_, delta_;
  double duration_s_ = 0;
  int slowest_joint_ = -1;
  std::size_t phase_count_ = 0;
  std::array<double, 8> boundaries_{};
  std::array<Phase, 7> phases_{};
};

/// Ma et al. 2023, eq. 3 (V1 = k V2): the pick segment's options from the approach / drop-off options, the velocity
/// scale divided by k (the paper: k = 10). InputError at `where` for k < 1 or not finite (the pick segment is
/// never faster than the approach), or when `approach` is invalid.
MotionOptions pick_segment_options(const MotionOptions& approach, double k,
                                   const InputError::Where& where = {"option", 0, "k"});

}  // namespace pickopt::energy
