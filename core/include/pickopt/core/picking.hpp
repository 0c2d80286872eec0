#pragma once
// Picking scenes and picking cycles (Ma et al. 2023 sections 3-4, Fig. 5): every fruit is visited as
// previous drop-off -> pre-pick point -> pick point -> drop-off point, each waypoint a tool pose with all its IK
// branches inside the joint limits. A scene holds the robot, the fruits, how the tool meets a fruit, the pre-pick
// offset along the approach, the drop-off point(s) (one fixed point, or one per grade from the fruit mass, Ma
// Table 1) and the initial configuration (Ma: all zeros).
#include <Eigen/Geometry>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "pickopt/core/errors.hpp"
#include "pickopt/core/fruits.hpp"
#include "pickopt/core/ik.hpp"
#include "pickopt/core/robot.hpp"

namespace pickopt {

/// How the tool meets a fruit: its z axis is the approach direction.
enum class Approach {
  Horizontal,  ///< horizontal, radially outward from the base axis (Ma et al. 2023 3.1: horizontal pre-picking points)
  VerticalUp,  ///< from below, tool z up (Zhang et al. 2024 Fig. 21b: the end-picker under the pear)
};
std::string to_string(Approach a);

/// A drop-off point: the tool points down there (the gripper opens above the guide tube, Ma Fig. 6).
struct DropOff {
  std::string name;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  ///< robot base frame
};

/// A fruit grade by mass (Ma et al. 2023 Table 1): fruits with mass >= min_mass_g (and below the next grade up)
/// go to this grade's drop-off.
struct Grade {
  std::string name;
  double min_mass_g = 0;
  std::size_t drop_off = 0;  ///< index into PickScene::drop_offs
};

struct PickScene {
  std::string source;  ///< scene file (or "command line")
  RobotModel robot;
  std::vector<Fruit> fruits;
  Approach approach = Approach::Horizontal;
  double pre_pick_offset_m = 0.02;  ///< Ma 3.1: 1-3 cm indoors, 20-25 cm in the orchard
  std::vector<DropOff> drop_offs;   ///< empty: continuous picking (the fruit leaves through the end-effector)
  std::vector<Grade> grades;        ///< empty: every fruit goes to drop_offs[0]
  JointVector initial;              ///< start configuration (Ma: all zeros), size robot.dof()
  double dwell_s = 0;               ///< end-effector time per fruit beyond the motion (Zhang Table 5: ~10 s end-picker)
};

/// Ma Table 1 grade boundaries: premium from 121.735 g (between level 1's maximum 121.36 g and premium's minimum
/// 122.11 g), level 1 from 100.67 g (between level 2's maximum 100.01 g and level 1's minimum 101.33 g), level 2 below.
std::vector<Grade> ma2023_grades(std::size_t premium_drop, std::size_t level1_drop, std::size_t level2_drop);

/// The drop-off index of a fruit: its grade's (by mass), or 0 without grades. InputError at `where` when grades
/// are given and the fruit has no mass (mass_g 0).
std::size_t drop_off_of(const PickScene& scene, const Fruit& fruit, const InputError::Where& where);

/// Tool poses (base frame) of a fruit's pre-pick and pick points and of a drop-off point.
Eigen::Isometry3d pick_pose(const PickScene& scene, const Fruit& fruit);
Eigen::Isometry3d pre_pick_pose(const PickScene& scene, const Fruit& fruit);
Eigen::Isometry3d drop_off_pose(const DropOff& d);

/// One waypoint: the tool pose and every IK branch inside the joint limits that reaches it.
struct Waypoint {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  std::vector<JointVector> branches;
};

/// A reachable fruit's cycle: pre-pick and pick waypoints and the index of its drop-off.
struct PickCycle {
  std::size_t fruit = 0;  ///< index into PickScene::fruits
  Waypoint pre_pick, pick;
  std::size_t drop_off = 0;
};

struct UnreachableFruit {
  std::size_t fruit = 0;
  std::string id;
  std::string reason;  ///< which waypoint, and why (out of reach, outside the joint limits, singular)
};

/// The cycles of every reachable fruit (in file order), the unreachable ones with their reasons, and each
/// drop-off's waypoint. InfeasibleError naming the scene and the drop-off when a drop-off has no branch (no fruit
/// could be delivered there), and when the initial configuration lies outside the joint limits.
struct PickCycles {
  std::vector<PickCycle> cycles;
  std::vector<UnreachableFruit> unreachable;
  std::vector<Waypoint> drop_offs;
};
PickCycles build_pick_cycles(const PickScene& scene, const IkOptions& ik_options = {});

/// Read a scene file (YAML): robot (shipped name or file), fruits (CSV, relative to the scene file), approach
/// (horizontal | vertical-up), pre_pick_offset_m, drop_off_m: [x, y, z] or none or drop_offs + grades, initial_deg,
/// dwell_s. Every problem an InputError at file:line: key.
PickScene read_pick_scene(const std::string& path);

/// How a scene's named files are opened: empty functions read the file system (load_robot, read_fruits_csv of the
/// path resolved against base_dir); the fuzz target supplies in-memory ones.
struct SceneFiles {
  std::function<RobotModel(const std::string& name_or_path, const InputError::Where& where)> robot;
  std::function<std::vector<Fruit>(const std::string& path)> fruits;
};
PickScene parse_pick_scene(const std::string& yaml_text, const std::string& source, const std::string& base_dir = ".",
                           const SceneFiles& files = {});

/// The one-line forms of options and descriptors: a drop-off "x,y,z" in metres, or "none" (continuous picking:
/// nullopt); initial joint angles "a,b,..." in degrees, exactly `dof` of them (returned in radians). InputError at
/// `where` naming the text and what is allowed.
std::optional<Eigen::Vector3d> parse_drop_off_text(const std::string& text, const InputError::Where& where);
JointVector parse_joint_degrees_text(const std::string& text, std::size_t dof, const InputError::Where& where);

/// Check a scene built in code (or from options): sizes, finite values, offsets >= 0, drop-off indices in range.
/// InputError at `where` (with the offending key).
void check_pick_scene(const PickScene& scene, const InputError::Where& where);

}  // namespace pickopt
