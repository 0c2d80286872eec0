#pragma once
// Multi-arm layout files (issue 12; Zhang et al. 2024 4.1): where the arms stand, which robot each is, its home
// configuration, the picking plane, and how reach is decided.
//
//   plane_height_m: 0.6          # the picking plane, world z (Zhang: 0.6 m above the vehicle); every fruit on it
//   robot: aubo_i5               # default robot of every arm: a shipped name or a robot YAML (relative to this file)
//   home_deg: [0, 0, 0, 0, 0, 0] # default home configuration (tour start and end); default all zeros
//   approach: vertical-up        # how the tool meets a fruit: vertical-up (Zhang Fig. 21b) | horizontal (Ma 3.1)
//   pre_pick_offset_m: 0.1       # the pre-pick point before each fruit along the approach
//   reach: ik                    # ik: a fruit is reached when its pick and pre-pick poses have an IK branch inside
//                                #     the joint limits; circle: the annulus fitted to the IK reach (fast; its error
//                                #     against IK on the given fruits is reported)
//   dwell_s: 0                   # end-effector time per fruit (the time objective)
//   min_base_separation_m: 0.2   # bases closer than this overlap (an assumed footprint)
//   row: {arms: 3, spacing_m: 1.0}   # bases at (k S, 0, 0), k = 0..M-1, names arm1..armM; or
//   arms:                        # explicit arms
//     - {name: left, base_m: [0, 0, 0], yaw_deg: 0, robot: aubo_i5, home_deg: [...]}
//
// World frame: z up; every base stands upright (its z axis along world z) at base_m, turned yaw_deg about z.
// Fruits are given in the world frame. An arm's home on the plane (the distance objective's tour end points) is its
// home configuration's tool position projected onto the plane.
#include <Eigen/Geometry>
#include <functional>
#include <string>
#include <vector>

#include "pickopt/allocation/allocation.hpp"
#include "pickopt/core/picking.hpp"
#include "pickopt/core/robot.hpp"

namespace pickopt::allocation {

enum class ReachModel { Ik, Circle };

struct LayoutArm {
  std::string name;
  Eigen::Vector3d base_m = Eigen::Vector3d::Zero();  ///< world position of the base frame's origin
  double yaw_rad = 0;                                ///< base frame turned about world z
  RobotModel robot;
  JointVector home;                                  ///< rad
  InputError::Where where;                           ///< where the arm was given (errors about it)
  /// World -> this arm's base frame.
  Eigen::Isometry3d world_to_base() const;
};

struct Layout {
  std::string source;
  double plane_height_m = 0.6;
  std::vector<LayoutArm> arms;
  Approach approach = Approach::VerticalUp;
  double pre_pick_offset_m = 0.1;
  ReachModel reach = ReachModel::Ik;
  double dwell_s = 0;
  double min_base_separation_m = 0.2;
};

/// Read / parse a layout (format above). Every problem an InputError at file:line: key with what is allowed:
/// unknown keys, no arms or both `row` and `arms`, bases closer than min_base_separation_m (naming both arms), a home
/// with the wrong joint count or outside the joint limits, a robot that cannot be loaded.
/// `robots`, when given, loads every robot the layout names (the fuzz target's in-memory loader); else shipped names
/// and robot files relative to base_dir.
using RobotLoader = std::function<RobotModel(const std::string& name_or_path, const InputError::Where& where)>;
Layout read_layout(const std::string& path);
Layout parse_layout(const std::string& yaml_text, const std::string& source, const std::string& base_dir = ".", const RobotLoader& robots = {});
/// The checks of a layout built in code: 1..kMaxArms arms, bases at least min_base_separation_m apart (InputError at
/// the later arm's `where`).
void check_layout(const Layout& layout);

/// The annulus fitted to one arm's IK reach on the plane: along `azimuths` rays from the base axis the reachable
/// radii are scanned (5 mm steps, boundaries refined to 0.1 mm); inner / outer = the mean of the rays' first / last
/// reachable radius; spread = how far the rays' radii stray from them (the circle's own error), and on the problem's
/// fruits the count whose circle verdict differs from IK's.
struct CircleFit {
  double inner_radius_m = 0, outer_radius_m = 0;
  double inner_spread_m = 0, outer_spread_m = 0;  ///< max |ray radius - mean| over the rays
  std::size_t azimuths = 0;
  std::size_t disagreements = 0;  ///< fruits reached by IK but not by the circle, or the other way
  std::size_t fruits = 0;
};
/// Scan one arm (as above). `rays` >= 3.
CircleFit fit_reach_circle(const Layout& layout, std::size_t arm, std::size_t rays = 24);

/// A layout with its fruits: the allocation problem (plane distance costs; reach by the layout's model) and, per arm,
/// the scene in its base frame (fruits in file order, initial = home) with every fruit's IK waypoints, for time costs.
struct LayoutProblem {
  AllocationProblem problem;
  std::vector<PickScene> scenes;          ///< per arm
  std::vector<PickCycles> cycles;         ///< per arm: build_pick_cycles(scenes[a])
  std::vector<std::vector<int>> cycle_of; ///< per arm, per fruit: index into cycles[a].cycles, -1 when IK fails
  std::vector<CircleFit> fits;            ///< per arm, with reach: circle (empty with ik)
};
/// InputError at the fruits' source (row, id, z) for a fruit off the plane (|z - plane_height_m| > 1 mm).
LayoutProblem layout_problem(const Layout& layout, const std::vector<Fruit>& fruits, const std::string& fruits_source);

}  // namespace pickopt::allocation
