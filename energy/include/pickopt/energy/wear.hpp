#pragma once
// Joint wear (issue 11): Ma et al. 2023's rotor loss ratios (section 6, eq. 7, Table 9), load-aware strain-wave
// gear damage (Harmonic Drive's rating rule), and a wear ledger that accumulates both across tasks with a
// forecast of what is left until a service threshold.
//
// Rotation wear. Per joint the output-side (outer rotor) rotation sum |delta theta| and the motor-side (inner rotor)
// rotation = outer x the reduction factor (the joint's gear_ratio, or WearOptions::inner_factor). A rotor's life
// angle is rated speed x life x 360 deg (Ma: 1000 h at 1000 rpm inner and 30 rpm outer: 2.16e10 and 6.48e8 deg); the
// loss ratio is S = rotation / life angle (eq. 7; a fraction here, Ma prints percent). Ma's Table 9 implies an
// inner factor of 1000 per joint degree (inner ratios 30x the outer ones while the life angles differ by 33.3x,
// ../shared/papers/README.md), which the text does not state; pickopt takes the robot's gear ratio.
//
// Gear damage. The rating rule L50 = L_n (n_N / n_av) (T_N / T_av)^3 makes the life used by a move
// D = integral |n_in(t)| |tau(t)|^3 dt / (L_n n_N T_N^3) (n in rpm, t in hours, tau output-side in Nm, T_N the rated
// output torque): D = 1 is the rated life. Ma's loss ratio is the case tau = T_N throughout.
#include <cstdint>
#include <string>
#include <vector>

#include "pickopt/core/errors.hpp"
#include "pickopt/core/robot.hpp"

namespace pickopt::energy {

struct WearOptions {
  double inner_factor = 0;  ///< inner rotation per output degree; 0 = each joint's gear_ratio
};

/// The wear of one joint over a task (or accumulated in a ledger).
struct JointWear {
  std::string name;
  double outer_rotation_deg = 0;  ///< output side, sum |delta theta|
  double inner_rotation_deg = 0;  ///< motor side: outer x the reduction factor
  double outer_loss_ratio = 0;    ///< outer rotation / outer life angle (Ma eq. 7, a fraction)
  double inner_loss_ratio = 0;    ///< inner rotation / inner life angle
  double gear_damage = 0;         ///< fraction of the gear's rated life used (0 when no torques were given)
};

/// Rotation wear along a path of configurations (radians, in order: e.g. the start, then every waypoint of a
/// plan). InputError naming robot.source and the joint when a rotor's rated speeds or life are not positive, or a
/// reduction factor is not positive; when a configuration has the wrong size.
std::vector<JointWear> rotation_wear(const RobotModel& robot, const std::vector<JointVector>& path, const WearOptions& options = {});

/// The gear rating of one joint (Harmonic Drive catalogue terms).
struct GearRating {
  double rated_torque_nm = 0;         ///< T_N, output side
  double rated_input_speed_rpm = 0;   ///< n_N (the inner rotor's rated speed)
  double rated_life_h = 0;            ///< L_n
};
/// Life used by running `dt_s` seconds at input speed n_in (rpm) under output torque tau (Nm):
/// |n_in| |tau|^3 (dt_s / 3600) / (L_n n_N T_N^3). InputError (where) when the rating is not positive.
double gear_damage(const GearRating& rating, double input_speed_rpm, double torque_nm, double dt_s,
                   const InputError::Where& where = {"robot", 0, "rotor"});

/// The gear rating of joint i: T_N = rotor.rated_torque_nm, n_N = rotor.inner_rated_speed_rpm, L_n = rotor.life_h
/// (so that at tau = T_N the damage equals the inner rotor's loss ratio, Ma's measure). InputError naming robot.source
/// and joints[i].rotor.rated_torque_nm (or .rotor) and the joint when a value is unknown or not positive.
GearRating gear_rating(const RobotModel& robot, std::size_t i);
/// True when every joint has a rated torque (and so gear damage can be computed).
bool has_gear_ratings(const RobotModel& robot);

/// Gear damage per joint of a move from its cubic load (MoveEnergy::cubic_load, the dynamics model's integral of
/// |qd_i| |tau_i|^3): D_i = integral |n_in| |tau_i|^3 dt / (L_n n_N T_N^3) with n_in = reduction factor x |qd_i| in rpm
/// and t in hours. The reduction factor is the loss ratios' (WearOptions::inner_factor, else the gear ratio).
/// Built once per robot (InputError as gear_rating for any joint, and for a bad reduction factor).
class GearDamageModel {
 public:
  explicit GearDamageModel(const RobotModel& robot, const WearOptions& options = {});
  /// Per joint damage (fractions of the rated life); std::invalid_argument when cubic_load has the wrong size
  /// (a ma-proxy MoveEnergy has none).
  JointVector damage(const JointVector& cubic_load) const;
  /// Sum over the joints.
  double total(const JointVector& cubic_load) const { return damage(cubic_load).sum(); }

 private:
  JointVector scale_;  // per joint: factor (60 / 2 pi) / 3600 / (L_n n_N T_N^3)
};

/// Adds b's rotations, loss ratios and damage to a's (same joints in the same order; std::invalid_argument otherwise).
void accumulate(std::vector<JointWear>& a, const std::vector<JointWear>& b);

/// What identifies a robot in a ledger: its name, joint names, reduction factors and life angles (a ledger of
/// another robot, or of the same name with other rotors, is refused).
std::string wear_fingerprint(const RobotModel& robot, const WearOptions& options = {});

/// One task added to a ledger.
struct LedgerTask {
  std::string source;      ///< the plan file (or what the task was)
  double task_time_s = 0;  ///< the task's duration (motion + dwell)
  std::vector<JointWear> joints;
};

/// The wear of one robot accumulated across tasks. File: JSON (format "pickopt-wear-ledger", version 1), rewritten
/// atomically on every change (write to a temporary file, then rename), so an interrupted write leaves the previous
/// ledger intact.
struct WearLedger {
  std::string robot;
  std::string fingerprint;
  std::vector<JointWear> joints;  ///< accumulated
  std::vector<LedgerTask> tasks;
  double hours() const;           ///< sum of the tasks' times
};

/// A new, empty ledger for the robot.
WearLedger new_wear_ledger(const RobotModel& robot, const WearOptions& options = {});
/// Read a ledger; InputError naming the file and key for anything else (a truncated file, another format or version,
/// joints and totals that disagree).
WearLedger read_wear_ledger(const std::string& path);
/// Write atomically; InputError (where) when the file cannot be written.
void write_wear_ledger(const std::string& path, const WearLedger& ledger, const InputError::Where& where);
/// Add a task; InputError (where) when the task's robot or fingerprint is not the ledger's, or its joints differ.
void add_task(WearLedger& ledger, const std::string& robot, const std::string& fingerprint, const LedgerTask& task,
              const InputError::Where& where);

/// Per joint: the tasks and hours left at the ledger's mean wear per task until the first of its three measures
/// (inner loss ratio, outer loss ratio, gear damage) reaches `threshold` (a fraction of the rated life, e.g. 0.9).
struct JointForecast {
  std::string name;
  std::string limiting;               ///< "inner rotor", "outer rotor" or "gear" (the measure that gets there first)
  double used = 0;                    ///< that measure now
  double tasks_left = 0;              ///< +inf when no task wore the joint
  double hours_left = 0;
};
std::vector<JointForecast> forecast(const WearLedger& ledger, double threshold, const InputError::Where& where = {"option", 0, "threshold"});

}  // namespace pickopt::energy
