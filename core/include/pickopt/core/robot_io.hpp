#pragma once
// Robot descriptions as YAML files (core/robots/*.yaml are embedded in the library) and URDF import.
#include <string>
#include <vector>

#include "pickopt/core/errors.hpp"
#include "pickopt/core/robot.hpp"

namespace pickopt {

/// Parse a robot description from YAML text; `source` names the file in error messages.
/// Throws InputError with file, line and key on any missing, mistyped or out-of-range entry.
RobotModel robot_from_yaml(const std::string& yaml_text, const std::string& source);
/// Read a robot description file.
RobotModel load_robot_file(const std::string& path);
/// Names of the shipped (embedded) robot descriptions, sorted.
std::vector<std::string> shipped_robot_names();
/// A shipped robot by name, or a robot YAML file path; an unknown name is an InputError at `where` (the location
/// of the name: a descriptor key, a command-line option) listing the choices.
RobotModel load_robot(const std::string& name_or_path, const InputError::Where& where = {"", 0, "robot"});

/// Load the serial chain of a URDF between two named links (e.g. "aubo_base" -> "wrist3_Link").
/// Revolute and continuous joints become chain joints; fixed joints are folded into the transforms.
/// Fixed joints after the last movable one go into its `post` (fk(q, false) = tip_link pose, tool = identity);
/// continuous joints get limits [-2 pi, 2 pi]; acceleration, rated power (0 = unknown) and gear ratio (1) are not in URDF.
/// Limits and velocities come from the URDF. Throws InputError on a missing file, a parse error,
/// unknown links, a branch that does not connect them, or unsupported (prismatic/floating) joints.
RobotModel load_urdf_chain(const std::string& path, const std::string& base_link, const std::string& tip_link);

}  // namespace pickopt
