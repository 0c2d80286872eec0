#include "pickopt/core/robot.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "pickopt/core/errors.hpp"

namespace pickopt {
namespace {
Eigen::Isometry3d rot_x(double a) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).toRotationMatrix();
  return t;
}
Eigen::Isometry3d trans(double x, double y, double z) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(x, y, z);
  return t;
}
void check_size(const RobotModel& robot, const JointVector& q) {
  if (static_cast<std::size_t>(q.size()) != robot.dof() || robot.dof() > static_cast<std::size_t>(kMaxJoints))
    throw InputError({"joints", 0, "q"}, std::to_string(q.size()) + " values",
                     "wrong number of joint values for robot '" + robot.name + "'",
                     "exactly " + std::to_string(robot.dof()));
}
// One joint's transform: pre * Rot(axis, q + offset) * post.
Eigen::Isometry3d joint_transform(const ChainJoint& j, double q) {
  Eigen::Isometry3d r = Eigen::Isometry3d::Identity();
  r.linear() = Eigen::AngleAxisd(q + j.offset_rad, j.axis).toRotationMatrix();
  return j.pre * r * j.post;
}
}  // namespace

double RobotModel::link_length_sum_m() const {
  double sum = 0;
  for (const auto& row : dh) sum += std::abs(row.a_m) + std::abs(row.d_m);
  return sum;
}

void build_chain_from_dh(RobotModel& robot) {
  if (robot.dh.size() > static_cast<std::size_t>(kMaxJoints))
    throw InputError({robot.source.empty() ? robot.name : robot.source, 0, "dh"}, std::to_string(robot.dh.size()) + " rows",
                     "too many joints", "at most " + std::to_string(kMaxJoints));
  robot.chain.clear();
  for (const auto& row : robot.dh) {
    ChainJoint j;
    j.axis = Eigen::Vector3d::UnitZ();
    j.offset_rad = row.theta_offset_rad;
    if (robot.convention == DhConvention::Modified) {  // Zhang et al. 2024, eq. 1
      j.pre = rot_x(row.alpha_rad) * trans(row.a_m, 0, 0);
      j.post = trans(0, 0, row.d_m);
    } else {
      j.pre = Eigen::Isometry3d::Identity();
      j.post = trans(0, 0, row.d_m) * trans(row.a_m, 0, 0) * rot_x(row.alpha_rad);
    }
    robot.chain.push_back(j);
  }
}

Eigen::Isometry3d fk(const RobotModel& robot, const JointVector& q, bool with_tool) {
  check_size(robot, q);
  Eigen::Isometry3d t = robot.base;
  for (std::size_t i = 0; i < robot.chain.size(); ++i) t = t * joint_transform(robot.chain[i], q[static_cast<Eigen::Index>(i)]);
  return with_tool ? t * robot.tool : t;
}

std::vector<Eigen::Isometry3d> fk_all(const RobotModel& robot, const JointVector& q, bool with_tool) {
  check_size(robot, q);
  std::vector<Eigen::Isometry3d> frames;
  frames.reserve(robot.chain.size() + 1);
  Eigen::Isometry3d t = robot.base;
  for (std::size_t i = 0; i < robot.chain.size(); ++i) {
    t = t * joint_transform(robot.chain[i], q[static_cast<Eigen::Index>(i)]);
    frames.push_back(t);
  }
  frames.push_back(with_tool ? t * robot.tool : t);
  return frames;
}

Eigen::Matrix<double, 6, Eigen::Dynamic> jacobian(const RobotModel& robot, const JointVector& q, bool with_tool) {
  check_size(robot, q);
  const std::size_t n = robot.dof();
  Eigen::Matrix<double, 6, Eigen::Dynamic> jac(6, static_cast<Eigen::Index>(n));
  // Axis of joint i in the world: the frame before its rotation is pre_i applied to the previous frame;
  // the rotation axis is the same before and after rotating about it.
  std::vector<Eigen::Vector3d> axes(n), origins(n);
  Eigen::Isometry3d t = robot.base;
  for (std::size_t i = 0; i < n; ++i) {
    const ChainJoint& j = robot.chain[i];
    const Eigen::Isometry3d at_joint = t * j.pre;
    axes[i] = at_joint.linear() * j.axis.normalized();
    origins[i] = at_joint.translation();
    t = t * joint_transform(j, q[static_cast<Eigen::Index>(i)]);
  }
  const Eigen::Vector3d p = (with_tool ? t * robot.tool : t).translation();
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = static_cast<Eigen::Index>(i);
    jac.block<3, 1>(0, c) = axes[i].cross(p - origins[i]);
    jac.block<3, 1>(3, c) = axes[i];
  }
  return jac;
}

bool within_limits(const RobotModel& robot, const JointVector& q, double tol) {
  if (static_cast<std::size_t>(q.size()) != robot.joints.size()) return false;
  for (std::size_t i = 0; i < robot.joints.size(); ++i) {
    const double v = q[static_cast<Eigen::Index>(i)];
    if (v < robot.joints[i].lower_rad - tol || v > robot.joints[i].upper_rad + tol) return false;
  }
  return true;
}

Eigen::Isometry3d pose_from_xyz_rpy(const Eigen::Vector3d& xyz, const Eigen::Vector3d& rpy) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  t.translation() = xyz;
  return t;
}

Eigen::Isometry3d pose_from_row_major(const std::vector<double>& values, const InputError::Where& where) {
  if (values.size() != 16)
    throw InputError(where, std::to_string(values.size()) + " numbers", "a pose is a 4x4 matrix", "16 numbers, row-major");
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m(r, c) = values[static_cast<std::size_t>(4 * r + c)];
  if (!m.allFinite()) throw InputError(where, "", "the pose has a non-finite entry", "finite numbers");
  const Eigen::Matrix3d rot = m.topLeftCorner<3, 3>();
  const double ortho = (rot.transpose() * rot - Eigen::Matrix3d::Identity()).norm();
  if (ortho > 1e-6 || rot.determinant() < 0)
    throw InputError(where, fmt::format("|R^T R - I| = {:.3g}, det = {:.6g}", ortho, rot.determinant()),
                     "the 3x3 block of the pose is not a rotation", "a proper rotation (orthonormal, det +1) to 1e-6");
  if ((m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).norm() > 1e-9)
    throw InputError(where, "last row", "the last row of the pose must be 0,0,0,1", "0,0,0,1");
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = rot;
  t.translation() = m.topRightCorner<3, 1>();
  return t;
}

}  // namespace pickopt
