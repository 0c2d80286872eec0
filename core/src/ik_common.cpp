#include <cmath>

#include "pickopt/core/errors.hpp"
#include "pickopt/core/ik.hpp"

namespace pickopt {

double weighted_joint_distance(const JointVector& q, const JointVector& reference, const Eigen::VectorXd& weights) {
  if (q.size() != reference.size() || q.size() != weights.size())
    throw InputError({"option", 0, "weights"}, std::to_string(weights.size()), "size mismatch in the joint metric",
                     std::to_string(q.size()) + " weights");
  return (weights.array() * (q - reference).array().abs()).sum();  // Zhang et al. 2024, end of section 2.1.2
}

int closest_solution(const std::vector<JointVector>& solutions, const JointVector& reference, const Eigen::VectorXd& weights) {
  int best = -1;
  double best_d = INFINITY;
  for (std::size_t i = 0; i < solutions.size(); ++i) {
    const double d = weighted_joint_distance(solutions[i], reference, weights);
    if (d < best_d) {
      best_d = d;
      best = static_cast<int>(i);
    }
  }
  return best;
}

IkResult ik(const RobotModel& robot, const Eigen::Isometry3d& pose, const IkOptions& opt) {
  return robot.analytic_ik ? ik_analytic(robot, pose, opt) : ik_numeric(robot, pose, opt);
}

}  // namespace pickopt
