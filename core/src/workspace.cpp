#include "pickopt/core/workspace.hpp"

#include <cmath>
#include <unordered_set>

#include "pickopt/core/errors.hpp"
#include "pickopt/core/rng.hpp"

namespace pickopt {
namespace {
// The shoulder centre: the joint-2 frame origin at q = 0, projected onto the joint-1 axis.
Eigen::Vector3d shoulder_centre(const RobotModel& robot) {
  const auto frames = fk_all(robot, JointVector::Zero(static_cast<Eigen::Index>(robot.dof())), false);
  const Eigen::Isometry3d j1 = robot.base * robot.chain.front().pre;
  const Eigen::Vector3d axis = j1.linear() * robot.chain.front().axis.normalized();
  const Eigen::Vector3d p = frames.size() > 1 ? frames[1].translation() : frames[0].translation();
  return j1.translation() + axis * axis.dot(p - j1.translation());
}
}  // namespace

WorkspaceCloud sample_workspace(const RobotModel& robot, const WorkspaceOptions& opt) {
  if (opt.samples == 0) throw InputError({"option", 0, "samples"}, "0", "need at least one sample", ">= 1");
  WorkspaceCloud cloud;
  cloud.points.reserve(opt.samples);
  Rng rng(opt.seed, 0);
  JointVector q(static_cast<Eigen::Index>(robot.dof()));
  for (std::size_t s = 0; s < opt.samples; ++s) {
    for (std::size_t i = 0; i < robot.dof(); ++i)  // uniform in the joint limits (Zhang et al. 2024, section 4.1)
      q[static_cast<Eigen::Index>(i)] = rng.uniform(robot.joints[i].lower_rad, robot.joints[i].upper_rad);
    cloud.points.push_back(fk(robot, q).translation());
  }
  return cloud;
}

PlaneReach plane_reach(const WorkspaceCloud& cloud, double height_m, double half_thickness_m) {
  PlaneReach r;
  r.height_m = height_m;
  for (const auto& p : cloud.points) {
    if (std::abs(p.z() - height_m) > half_thickness_m) continue;
    ++r.points;
    r.radius_m = std::max(r.radius_m, std::hypot(p.x(), p.y()));
  }
  return r;
}

double structural_length_index(double link_length_sum, double volume) {
  if (!(volume > 0)) throw InfeasibleError("structural length index needs a positive workspace volume");
  return link_length_sum / std::cbrt(volume);  // Ma et al. 2023, eq. 2
}

WorkspaceSummary summarize_workspace(const RobotModel& robot, const WorkspaceOptions& opt,
                                     const std::vector<double>& heights_m) {
  if (!(opt.voxel_m > 0)) throw InputError({"option", 0, "voxel_m"}, std::to_string(opt.voxel_m), "must be positive", "> 0 m");
  const WorkspaceCloud cloud = sample_workspace(robot, opt);
  WorkspaceSummary s;
  s.samples = cloud.points.size();
  const Eigen::Vector3d centre = shoulder_centre(robot);
  std::unordered_set<std::uint64_t> voxels;
  for (const auto& p : cloud.points) {
    s.max_reach_m = std::max(s.max_reach_m, (p - centre).norm());
    const auto key = [&](double v) { return static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(v / opt.voxel_m)) + (1 << 20)); };
    voxels.insert((key(p.x()) << 42) | (key(p.y()) << 21) | key(p.z()));
  }
  s.volume_m3 = static_cast<double>(voxels.size()) * std::pow(opt.voxel_m, 3);
  s.sphere_volume_m3 = 4.0 / 3.0 * M_PI * std::pow(s.max_reach_m, 3);
  s.link_length_sum_m = robot.link_length_sum_m();
  s.sli = structural_length_index(s.link_length_sum_m, s.sphere_volume_m3);
  s.sli_voxel = structural_length_index(s.link_length_sum_m, s.volume_m3);
  for (double h : heights_m) s.planes.push_back(plane_reach(cloud, h, opt.slice_half_thickness_m));
  return s;
}

}  // namespace pickopt
