#pragma once
// Serial-chain robot models: built from modified (Craig) or standard D-H tables, or from a URDF chain.
// Every joint is revolute: T_i = pre_i * Rot(axis_i, q_i + offset_i) * post_i, which covers all three
// sources with one forward-kinematics routine.
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "pickopt/core/errors.hpp"

namespace pickopt {

enum class DhConvention { Modified, Standard };

/// One D-H row, SI units. Modified (Craig): Rx(alpha_{i-1}) Tx(a_{i-1}) Rz(theta_i) Tz(d_i) (Zhang eq. 1).
/// Standard: Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i).
struct DhRow {
  double alpha_rad = 0;
  double a_m = 0;
  double theta_offset_rad = 0;
  double d_m = 0;
};

/// Rotor model of a joint's reducer (Ma et al. 2023, section 6): rated speeds and life of the rotors, and the
/// reducer's rated output torque for the load-aware gear damage (energy/wear.hpp: T_N, with n_N the inner rotor's
/// rated speed and L_n the life).
struct RotorSpec {
  double inner_rated_speed_rpm = 0;
  double outer_rated_speed_rpm = 0;
  double life_h = 0;
  double rated_torque_nm = 0;  ///< T_N, output side; 0 = unknown (no gear damage). YAML joints[i].rotor.rated_torque_nm
};

/// Mass properties of the link joint i moves (with every link fixed to it), expressed in chain frame i: the frame
/// F_i = F_{i-1} * pre_i * Rot(axis_i, q_i + offset_i) * post_i of RobotModel::chain, i.e. fk_all()[i]
/// (for a modified D-H table the D-H frame i, for a URDF chain the child link's frame of joint i, the last one
/// moved by the trailing fixed joints). Robot YAML key joints[i].link; URDF <inertial>.
struct LinkInertial {
  double mass_kg = 0;
  Eigen::Vector3d com_m = Eigen::Vector3d::Zero();             ///< centre of mass in frame i
  Eigen::Matrix3d inertia_kg_m2 = Eigen::Matrix3d::Zero();     ///< about the centre of mass, axes of frame i
  bool known = false;                                          ///< false: the description gives no inertial
};

/// Drive of a joint (motor + reducer) for the electrical energy model; every field 0 = unknown / none.
/// Robot YAML key joints[i].motor.
struct MotorSpec {
  double torque_constant_nm_a = 0;     ///< K, motor side (output torque = gear_ratio * K * current)
  double winding_resistance_ohm = 0;   ///< R (copper loss R i^2)
  double rotor_inertia_kg_m2 = 0;      ///< J_m, motor side; reflected to the output as gear_ratio^2 * J_m
  double coulomb_friction_nm = 0;      ///< output side, tau_c sign(qd)
  double viscous_friction_nm_s = 0;    ///< output side, b qd
};

struct JointSpec {
  std::string name;
  double lower_rad = -M_PI;
  double upper_rad = M_PI;
  double max_velocity_rad_s = 0;
  double max_acceleration_rad_s2 = 0;
  double max_jerk_rad_s3 = 0;         ///< 0 = unknown (optional in the robot YAML, absent from URDF)
  double rated_power_w = 0;
  double gear_ratio = 1;
  RotorSpec rotor;
  LinkInertial link;                  ///< the link this joint moves, in chain frame i (see LinkInertial)
  MotorSpec motor;
};

/// One revolute joint of a general chain: pre * Rot(axis, q + offset) * post.
struct ChainJoint {
  Eigen::Isometry3d pre = Eigen::Isometry3d::Identity();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  double offset_rad = 0;
  Eigen::Isometry3d post = Eigen::Isometry3d::Identity();
};

struct RobotModel {
  std::string name;
  std::string description;
  std::string source;                 ///< file (or "embedded:NAME") the model was read from
  DhConvention convention = DhConvention::Modified;
  std::vector<DhRow> dh;              ///< empty for URDF-loaded chains
  std::vector<JointSpec> joints;
  std::vector<ChainJoint> chain;      ///< the kinematics actually used by fk()/jacobian()
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();  ///< world <- robot base
  Eigen::Isometry3d tool = Eigen::Isometry3d::Identity();  ///< flange <- tool point
  double reach_m = 0;                 ///< documented reach, 0 when unknown
  /// Joint weights are rated power / this (Ma et al. 2023 Table 3: 200 W -> 0.200, i.e. 1000 W); YAML key
  /// weight_reference_power_w. energy::rated_power_weights can also normalise by the sum (a named option).
  double weight_reference_power_w = 1000;
  bool analytic_ik = false;           ///< true when the AUBO/UR-family closed form applies
  double idle_power_w = 0;            ///< P0: electronics power while the arm is on (YAML idle_power_w)
  double payload_kg = 0;              ///< point mass at the tool point (gripper + fruit; YAML payload_kg)

  std::size_t dof() const { return chain.size(); }
  /// Sum of link lengths and offsets, L = sum(a_i + d_i) (Ma et al. 2023, eq. 1).
  double link_length_sum_m() const;
};

/// Most joints a chain may have: joint vectors live inline (no heap allocation per configuration).
inline constexpr int kMaxJoints = 12;
/// Joint angles (rad) or rates of one configuration, size dof() <= kMaxJoints.
using JointVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxJoints, 1>;

/// Build the chain (RobotModel::chain) from the D-H table and convention.
void build_chain_from_dh(RobotModel& robot);

/// Flange (or tool, when with_tool) pose in the world frame. q.size() must equal dof().
Eigen::Isometry3d fk(const RobotModel& robot, const JointVector& q, bool with_tool = true);
/// Poses of every joint frame after its rotation (size dof()), world frame, plus the final pose.
std::vector<Eigen::Isometry3d> fk_all(const RobotModel& robot, const JointVector& q, bool with_tool = true);
/// Geometric Jacobian (6 x dof): rows 0-2 linear velocity of the tool point, rows 3-5 angular velocity,
/// both in the world frame.
Eigen::Matrix<double, 6, Eigen::Dynamic> jacobian(const RobotModel& robot, const JointVector& q,
                                                   bool with_tool = true);

/// True when every q_i lies inside [lower_i, upper_i] (inclusive, with tolerance tol).
bool within_limits(const RobotModel& robot, const JointVector& q, double tol = 1e-12);

/// Build an Isometry from xyz (m) and roll-pitch-yaw (rad, URDF convention: R = Rz(y) Ry(p) Rx(r)).
Eigen::Isometry3d pose_from_xyz_rpy(const Eigen::Vector3d& xyz, const Eigen::Vector3d& rpy);
/// A pose given by a user as 16 numbers, a row-major 4x4 homogeneous transform (metres). The 3x3 block must be a
/// proper rotation (orthonormal, det +1) to 1e-6 and the last row 0,0,0,1 to 1e-9; otherwise, or for another count
/// or a non-finite entry, an InputError at `where` (where the pose was given).
Eigen::Isometry3d pose_from_row_major(const std::vector<double>& values, const InputError::Where& where = {"", 0, "pose"});

}  // namespace pickopt
