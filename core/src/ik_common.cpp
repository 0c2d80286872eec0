#include <fmt/format.h>

#include <array>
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

std::vector<JointVector> turn_copies_within_limits(const RobotModel& robot, const std::vector<JointVector>& solutions) {
  constexpr double kTwoPi = 2 * M_PI;
  constexpr double kLimitTol = 1e-12;  // as within_limits()
  constexpr int kMaxCopies = 4096;
  std::vector<JointVector> kept;
  kept.reserve(solutions.size());
  for (const JointVector& q : solutions) {
    if (static_cast<std::size_t>(q.size()) != robot.joints.size())
      throw InputError({"robot", 0, "joints"}, std::to_string(robot.joints.size()),
                       "joint limits do not match the solution", std::to_string(q.size()) + " joints");
    // Per joint: the first turn offset k_min and the number of offsets whose copy q_i + 2 pi k lies inside.
    std::array<int, kMaxJoints> kmin{}, count{};
    double combinations = 1;
    bool moved = false;
    for (Eigen::Index i = 0; i < q.size(); ++i) {
      const JointSpec& s = robot.joints[static_cast<std::size_t>(i)];
      const double v = q[i];
      const auto ui = static_cast<std::size_t>(i);
      if (v >= s.lower_rad - kLimitTol && v <= s.upper_rad + kLimitTol && v - kTwoPi < s.lower_rad - kLimitTol &&
          v + kTwoPi > s.upper_rad + kLimitTol) {
        count[ui] = 1;  // the usual case, limits within one turn: the value itself only, without divisions
        continue;
      }
      const double lo = std::ceil((s.lower_rad - kLimitTol - v) / kTwoPi),
                   hi = std::floor((s.upper_rad + kLimitTol - v) / kTwoPi);
      combinations *= std::max(0.0, hi - lo + 1);
      if (!(combinations <= kMaxCopies) || std::abs(lo) > 1e6)  // also catches non-finite or absurd limits
        throw InfeasibleError(fmt::format("IK: joint limits of robot '{}' admit more than {} turn copies of one solution",
                                          robot.name, kMaxCopies));
      kmin[ui] = static_cast<int>(lo);
      count[ui] = static_cast<int>(std::max(0.0, hi - lo + 1));
      moved = true;
    }
    if (combinations == 0) continue;
    if (!moved) {  // the usual case: the value itself
      kept.push_back(q);
      continue;
    }
    const auto n = static_cast<std::size_t>(q.size());
    bool itself_inside = true;  // the solution as given first, when it lies inside
    for (std::size_t i = 0; i < n; ++i) itself_inside = itself_inside && kmin[i] <= 0 && 0 < kmin[i] + count[i];
    if (itself_inside) kept.push_back(q);
    std::array<int, kMaxJoints> idx{};
    while (true) {  // every other combination, the first joint fastest
      bool identity = itself_inside;
      for (std::size_t i = 0; i < n && identity; ++i) identity = kmin[i] + idx[i] == 0;
      if (!identity) {
        JointVector c = q;
        for (std::size_t i = 0; i < n; ++i) c[static_cast<Eigen::Index>(i)] += (kmin[i] + idx[i]) * kTwoPi;
        kept.push_back(std::move(c));
      }
      std::size_t i = 0;
      while (i < n && ++idx[i] == count[i]) idx[i++] = 0;
      if (i == n) break;
    }
  }
  return kept;
}

IkResult ik(const RobotModel& robot, const Eigen::Isometry3d& pose, const IkOptions& opt) {
  return robot.analytic_ik ? ik_analytic(robot, pose, opt) : ik_numeric(robot, pose, opt);
}

}  // namespace pickopt
