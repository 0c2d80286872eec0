// Numeric IK for any revolute chain: multi-start Levenberg–Marquardt on the 6-D pose error
// r(q) = [p(q) - p_d ; log(R(q) R_d^T)] with the analytic geometric Jacobian of robot.hpp.
// Why a small own LM rather than Ceres: the problem is a dense 6 x n system whose Jacobian we already
// have in closed form, so building a ceres::Problem per start costs more than solving it; and revolute
// joints are periodic, so the joint limits are best met by shifting a converged solution by 2 pi
// (which leaves the pose unchanged) rather than by clamping at a bound, where a bounded solver stalls.
#include <Eigen/Cholesky>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <utility>

#include "pickopt/core/errors.hpp"
#include "pickopt/core/ik.hpp"
#include "pickopt/core/rng.hpp"

namespace pickopt {
namespace {

constexpr double kTwoPi = 2 * M_PI;
constexpr double kDuplicateTolRad = 1e-6;  // wrap-aware distance below which two solutions are one branch
constexpr int kMaxLmIterations = 200;
constexpr int kMaxPolishSteps = 8;

using Residual = Eigen::Matrix<double, 6, 1>;
using Jacobian = Eigen::Matrix<double, 6, Eigen::Dynamic>;

double wrap_pi(double a) { return a - kTwoPi * std::round(a / kTwoPi); }

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return s;
}

/// Rotation vector of E = R R_d^T (world frame), angle in [0, pi], via Eigen's quaternion-based AngleAxis.
Eigen::Vector3d rotation_log(const Eigen::Matrix3d& e) {
  const Eigen::AngleAxisd aa(e);
  return aa.angle() * aa.axis();
}

/// Inverse of the left Jacobian of SO(3): d log(E) = J_l^{-1}(phi) * omega for a world-frame rotation omega.
Eigen::Matrix3d left_jacobian_inverse(const Eigen::Vector3d& phi) {
  const double t = phi.norm();
  const Eigen::Matrix3d s = skew(phi);
  // coefficient 1/t^2 - cot(t/2)/(2t), written to stay finite at t -> pi; series near 0.
  const double c = t < 1e-4 ? 1.0 / 12.0 + t * t / 720.0 : 1.0 / (t * t) - std::cos(t / 2) / (2 * t * std::sin(t / 2));
  return Eigen::Matrix3d::Identity() - 0.5 * s + c * s * s;
}

struct PoseError {
  Residual r;
  Jacobian j;
};

PoseError pose_error(const RobotModel& robot, const Eigen::Isometry3d& target, const JointVector& q, bool with_jacobian) {
  PoseError e;
  const Eigen::Isometry3d t = fk(robot, q);
  const Eigen::Vector3d phi = rotation_log(t.linear() * target.linear().transpose());
  e.r.head<3>() = t.translation() - target.translation();
  e.r.tail<3>() = phi;
  if (with_jacobian) {
    e.j = jacobian(robot, q);
    e.j.bottomRows<3>() = left_jacobian_inverse(phi) * e.j.bottomRows<3>();
  }
  return e;
}

/// The acceptance test of a returned solution: |dp| and |R - R_d|_F (as in the tests' poses_near).
bool reproduces(const RobotModel& robot, const Eigen::Isometry3d& target, const JointVector& q, double tol) {
  const Eigen::Isometry3d t = fk(robot, q);
  return (t.translation() - target.translation()).norm() <= tol && (t.linear() - target.linear()).norm() <= tol;
}

/// Levenberg–Marquardt with identity damping (damped least squares), then undamped SVD Newton polishing.
/// Returns the final residual norm; q is updated in place.
double solve_from(const RobotModel& robot, const Eigen::Isometry3d& target, JointVector& q) {
  const Eigen::Index n = q.size();
  PoseError e = pose_error(robot, target, q, true);
  double cost = e.r.squaredNorm();
  double lambda = -1;
  for (int it = 0; it < kMaxLmIterations && cost > 1e-26; ++it) {
    const Eigen::MatrixXd a = e.j.transpose() * e.j;
    const Eigen::VectorXd g = e.j.transpose() * e.r;
    if (lambda < 0) lambda = 1e-3 * std::max(a.diagonal().maxCoeff(), 1e-12);
    bool accepted = false;
    while (!accepted && lambda < 1e10) {
      const Eigen::MatrixXd damped = a + lambda * Eigen::MatrixXd::Identity(n, n);
      const JointVector dq = -damped.ldlt().solve(g);
      if (dq.norm() <= 1e-15 * (1 + q.norm())) break;  // no representable progress left
      const JointVector trial = q + dq;
      PoseError et = pose_error(robot, target, trial, true);
      const double ct = et.r.squaredNorm();
      if (ct < cost) {
        q = trial;
        e = std::move(et);
        cost = ct;
        lambda = std::max(lambda / 3, 1e-14);
        accepted = true;
      } else {
        lambda *= 4;
      }
    }
    if (!accepted) break;  // a local minimum of the pose error (or a stall): give up this start
  }
  // Polish: pure Gauss–Newton steps with the SVD pseudo-inverse, kept only while they improve.
  for (int k = 0; k < kMaxPolishSteps && cost > 0; ++k) {
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(Eigen::MatrixXd(e.j), Eigen::ComputeThinU | Eigen::ComputeThinV);
    const JointVector trial = q - svd.solve(Eigen::VectorXd(e.r));
    PoseError et = pose_error(robot, target, trial, true);
    const double ct = et.r.squaredNorm();
    if (!(ct < cost)) break;
    q = trial;
    e = std::move(et);
    cost = ct;
  }
  return std::sqrt(cost);
}

/// Joint i shifted by whole turns to the copy nearest reference_i (the start); the limits are applied to the
/// distinct branches afterwards (turn_copies_within_limits).
void nearest_turns(const JointVector& reference, JointVector& q) {
  for (Eigen::Index i = 0; i < q.size(); ++i) q[i] = reference[i] + wrap_pi(q[i] - reference[i]);
}

bool same_branch(const JointVector& a, const JointVector& b) {
  for (Eigen::Index i = 0; i < a.size(); ++i)
    if (std::abs(wrap_pi(a[i] - b[i])) > kDuplicateTolRad) return false;
  return true;
}

/// Sampling interval of joint i: its limits, or [-pi, pi] when a limit is not finite.
std::pair<double, double> sample_range(const JointSpec& s) {
  if (std::isfinite(s.lower_rad) && std::isfinite(s.upper_rad) && s.lower_rad < s.upper_rad) return {s.lower_rad, s.upper_rad};
  return {-M_PI, M_PI};
}

void check_inputs(const RobotModel& robot, const Eigen::Isometry3d& pose, const IkOptions& opt, const JointVector* seed_q) {
  if (robot.dof() == 0) throw InputError({"robot", 0, "chain"}, robot.name, "robot has no joints", "at least one revolute joint");
  if (robot.joints.size() != robot.dof())
    throw InputError({"robot", 0, "joints"}, std::to_string(robot.joints.size()), "joint specs do not match the chain",
                     std::to_string(robot.dof()) + " joints");
  if (!(opt.tolerance > 0) || !std::isfinite(opt.tolerance))
    throw InputError({"option", 0, "tolerance"}, std::to_string(opt.tolerance), "IK tolerance must be positive", "> 0 (m and rad)");
  if (opt.restarts < 0)
    throw InputError({"option", 0, "restarts"}, std::to_string(opt.restarts), "negative number of restarts", ">= 0");
  if (opt.restarts == 0 && !seed_q)
    throw InputError({"option", 0, "restarts"}, "0", "no start configuration: zero restarts and no seed", ">= 1, or a seed configuration");
  if (!pose.matrix().allFinite()) throw InputError({"option", 0, "pose"}, "", "target pose is not finite", "a finite pose");
  if (seed_q && (static_cast<std::size_t>(seed_q->size()) != robot.dof() || !seed_q->allFinite()))
    throw InputError({"option", 0, "seed_q"}, std::to_string(seed_q->size()) + " values", "bad seed configuration",
                     std::to_string(robot.dof()) + " finite joint values");
}

}  // namespace

IkResult ik_numeric(const RobotModel& robot, const Eigen::Isometry3d& pose, const IkOptions& opt, const JointVector* seed_q) {
  check_inputs(robot, pose, opt, seed_q);
  const auto n = static_cast<Eigen::Index>(robot.dof());
  // Projecting the target onto a proper rotation keeps the rotation log well defined for a slightly
  // non-orthonormal input; the acceptance test still compares against the pose as given.
  Eigen::Isometry3d target = pose;
  target.linear() = Eigen::Quaterniond(pose.linear()).normalized().toRotationMatrix();

  std::vector<JointVector> starts;
  if (seed_q) starts.push_back(*seed_q);
  Rng rng(opt.seed);
  for (int k = 0; k < opt.restarts; ++k) {
    JointVector q(n);
    for (Eigen::Index i = 0; i < n; ++i) {
      const auto [lo, hi] = sample_range(robot.joints[static_cast<std::size_t>(i)]);
      q[i] = rng.uniform(lo, hi);
    }
    starts.push_back(q);
  }

  IkResult result;
  double best_residual = std::numeric_limits<double>::infinity();
  for (const JointVector& start : starts) {
    JointVector q = start;
    best_residual = std::min(best_residual, solve_from(robot, target, q));
    if (!q.allFinite()) continue;
    nearest_turns(start, q);
    if (!reproduces(robot, pose, q, opt.tolerance)) continue;
    bool duplicate = false;
    for (const auto& s : result.solutions) duplicate = duplicate || same_branch(s, q);
    if (duplicate) continue;
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(Eigen::MatrixXd(jacobian(robot, q)));
    if (svd.singularValues().minCoeff() < 1e-6) result.singular = true;
    result.solutions.push_back(q);
  }
  const std::size_t branches = result.solutions.size();
  if (opt.within_limits) result.solutions = turn_copies_within_limits(robot, result.solutions);  // as ik_analytic
  if (result.solutions.empty()) {
    std::ostringstream os;
    if (branches > 0)
      os << "no solution within the joint limits (" << branches << " branches found, all outside)";
    else
      os << "no solution found from " << starts.size() << " starts (best residual " << best_residual << ")";
    result.reason = os.str();
  } else {
    result.reason = "ok";
  }
  return result;
}

}  // namespace pickopt
