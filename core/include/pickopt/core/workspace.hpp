#pragma once
// Monte Carlo workspace analysis (Zhang et al. 2024 section 4.1, Figs. 10-11; Ma et al. 2023 eqs. 1-2).
#include <cstdint>
#include <vector>

#include "pickopt/core/robot.hpp"

namespace pickopt {

struct WorkspaceOptions {
  std::size_t samples = 200000;  ///< uniform joint samples inside the limits
  std::uint64_t seed = 1;
  double slice_half_thickness_m = 0.01;  ///< points with |z - h| below this belong to the plane at h
  double voxel_m = 0.02;                 ///< voxel edge for the volume estimate
};

struct WorkspaceCloud {
  std::vector<Eigen::Vector3d> points;  ///< flange (tool) positions, base frame, metres
};

struct PlaneReach {
  double height_m = 0;     ///< plane height above the base mounting plane
  double radius_m = 0;     ///< largest horizontal distance from the base axis among points on the plane
  std::size_t points = 0;  ///< samples on the plane
};

struct WorkspaceSummary {
  std::size_t samples = 0;
  double max_reach_m = 0;        ///< largest distance from the shoulder centre
  double volume_m3 = 0;          ///< voxel-count estimate of the reachable volume
  double sphere_volume_m3 = 0;   ///< (4/3) pi r^3 with r = max reach (the papers' "spherical" V)
  double link_length_sum_m = 0;  ///< L, Ma eq. 1
  double sli = 0;                ///< structural length index L / cbrt(V) with the sphere volume (Ma eq. 2)
  double sli_voxel = 0;          ///< the same with the voxel volume
  std::vector<PlaneReach> planes;
};

WorkspaceCloud sample_workspace(const RobotModel& robot, const WorkspaceOptions& opt);
/// Horizontal reach of the cloud on the plane z = h (Zhang Fig. 11).
PlaneReach plane_reach(const WorkspaceCloud& cloud, double height_m, double half_thickness_m);
/// Summary with plane radii at the given heights.
WorkspaceSummary summarize_workspace(const RobotModel& robot, const WorkspaceOptions& opt,
                                     const std::vector<double>& heights_m);
/// Structural length index S = L / cbrt(V) (Ma et al. 2023 eq. 2), both in the same length unit.
double structural_length_index(double link_length_sum, double volume);

}  // namespace pickopt
