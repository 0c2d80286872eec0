#pragma once
// The calibration file written by `pickopt calibrate --format yaml` and read by `pickopt transform`:
// a static transform in the layout of a ROS geometry_msgs/TransformStamped (what `ros2 topic echo /tf_static`
// prints), parent = robot base, child = camera, translation in metres, rotation quaternion x y z w, so
// p_parent = R(q) p_child + translation. A `pickopt:` block adds how it was obtained; for affine-ls it holds the
// raw 3x3 block, which `transform` then applies instead of the (nearest-rotation) quaternion.
#include <Eigen/Geometry>
#include <map>
#include <optional>
#include <string>

#include "pickopt/core/errors.hpp"

namespace pickopt::calibration {

struct StaticTransform {
  std::string parent_frame = "base_link";
  std::string child_frame = "camera_link";
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
  std::optional<Eigen::Matrix3d> affine;   ///< when set, p_parent = affine p_child + translation
  std::map<std::string, std::string> info;  ///< method, rms_m, ... written under `pickopt:`

  Eigen::Vector3d apply(const Eigen::Vector3d& child_point) const;
};

/// A tf2 frame id we can write and read back: 1..256 printable characters (InputError at `where` otherwise).
void check_frame_name(const std::string& name, const InputError::Where& where);

/// YAML text (numbers with 17 significant digits, so reading it back is exact).

std::string static_transform_yaml(const StaticTransform& transform);
/// Parse; InputError with file, line and key for missing keys, non-numbers, a zero quaternion, or an affine
/// block that is not 9 numbers. The quaternion is normalised.
StaticTransform static_transform_from_yaml(const std::string& yaml_text, const std::string& source);
StaticTransform load_static_transform(const std::string& path);

}  // namespace pickopt::calibration
