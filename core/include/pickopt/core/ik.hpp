#pragma once
// Inverse kinematics: the closed form for the AUBO-i5 / UR family (three parallel middle axes,
// Zhang et al. 2024 eqs. 3-23) and a numeric multi-start solver for any chain, behind one interface.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "pickopt/core/robot.hpp"

namespace pickopt {

struct IkOptions {
  bool within_limits = false;      ///< keep only solutions inside the joint limits (adds +-2pi copies)
  double tolerance = 1e-9;         ///< every returned branch reproduces the pose to this (m and rad)
  int singular_samples = 8;        ///< samples of the one-parameter family at a singular wrist
  // numeric IK only
  int restarts = 16;               ///< random starts (plus the seed configuration if given)
  std::uint64_t seed = 1;          ///< seed of the random starts
};

struct IkResult {
  std::vector<JointVector> solutions;  ///< each verified by FK
  std::string reason;                  ///< why there are none / notes (singular wrist, ...); "ok" otherwise
  bool singular = false;               ///< a wrist or elbow singularity was met
};

/// The closed form prepared for one robot: its chain is read and checked once (InfeasibleError when the robot
/// has analytic_ik: false or not the AUBO/UR pattern), then solve() does only the per-pose work. Keeps its own
/// copy of the robot; cheap to copy and safe to share between threads.
class AnalyticIk {
 public:
  explicit AnalyticIk(const RobotModel& robot);
  /// All analytic solutions (up to 8; more at a singular wrist, sampled) for the flange/tool pose.
  IkResult solve(const Eigen::Isometry3d& pose, const IkOptions& opt = {}) const;
  const RobotModel& robot() const;

  struct Prepared;

 private:
  std::shared_ptr<const Prepared> prepared_;
};

/// AnalyticIk(robot).solve(pose, opt) for a single pose.
IkResult ik_analytic(const RobotModel& robot, const Eigen::Isometry3d& pose, const IkOptions& opt = {});
/// Numeric IK for any chain: multi-start Levenberg–Marquardt on the pose error (seed_q first, then opt.restarts
/// random starts in the limits); one solution per branch modulo 2 pi, each nearest its start, or with
/// within_limits every +-2 pi copy inside the limits (turn_copies_within_limits, as ik_analytic).
IkResult ik_numeric(const RobotModel& robot, const Eigen::Isometry3d& pose, const IkOptions& opt = {},
                    const JointVector* seed_q = nullptr);
/// Analytic when available, numeric otherwise.
IkResult ik(const RobotModel& robot, const Eigen::Isometry3d& pose, const IkOptions& opt = {});

/// Each solution with every +-2 pi k copy of its joints that lies inside the joint limits, all combinations, in
/// order: the solution itself first when it lies inside, then its other copies, the first joint varying fastest
/// (a solution with no copy inside is dropped). InfeasibleError when the limits admit more than 4096 copies
/// of one solution; InputError when a solution's size differs from the robot's joint count.
std::vector<JointVector> turn_copies_within_limits(const RobotModel& robot, const std::vector<JointVector>& solutions);

/// Weighted joint distance sum_i w_i |q_i - r_i| (Zhang: "according to the size of the angle spinor").
double weighted_joint_distance(const JointVector& q, const JointVector& reference, const Eigen::VectorXd& weights);
/// Index of the solution closest to `reference` under the weighted metric; -1 when empty.
int closest_solution(const std::vector<JointVector>& solutions, const JointVector& reference,
                     const Eigen::VectorXd& weights);

}  // namespace pickopt
