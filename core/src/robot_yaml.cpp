#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include <Eigen/Eigenvalues>

#include "pickopt/core/errors.hpp"
#include "pickopt/core/options.hpp"
#include "pickopt/core/yaml_input.hpp"
#include "pickopt/core/text_io.hpp"
#include "pickopt/core/robot_io.hpp"

namespace pickopt::embedded {
const std::map<std::string, std::string>& robot_files();  // generated from core/robots/*.yaml
}

namespace pickopt {
namespace {

constexpr double kDeg = M_PI / 180.0;

struct Reader {
  std::string source;

  InputError::Where at(const YAML::Node& n, const std::string& key) const {
    const auto m = n.Mark();
    return {source, m.is_null() ? 0 : m.line + 1, key};
  }
  YAML::Node require(const YAML::Node& map, const std::string& key, const std::string& path,
                     const std::string& allowed) const {
    if (!map.IsMap()) throw InputError(at(map, path), "", "expected a mapping", allowed);
    YAML::Node n = map[key];
    if (!n) throw InputError(at(map, path.empty() ? key : path + "." + key), "", "missing key", allowed);
    return n;
  }
  double number(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) throw InputError(at(n, key), "", "expected a number", "a finite number");
    return parse_finite_double(n.Scalar(), at(n, key));
  }
  double number_key(const YAML::Node& map, const std::string& key, const std::string& path,
                    const std::string& allowed) const {
    return number(require(map, key, path, allowed), path.empty() ? key : path + "." + key);
  }
  std::vector<double> numbers(const YAML::Node& n, const std::string& key, std::size_t count) const {
    if (!n.IsSequence() || n.size() != count)
      throw InputError(at(n, key), n.IsSequence() ? std::to_string(n.size()) + " values" : "not a list",
                       "wrong length", "a list of exactly " + std::to_string(count) + " numbers");
    std::vector<double> v;
    for (std::size_t i = 0; i < count; ++i) v.push_back(number(n[i], key + "[" + std::to_string(i) + "]"));
    return v;
  }
  std::string text(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) throw InputError(at(n, key), "", "expected text", "a string");
    return n.Scalar();
  }
  bool flag(const YAML::Node& n, const std::string& key) const {
    const std::string s = text(n, key);
    if (s == "true") return true;
    if (s == "false") return false;
    throw InputError(at(n, key), s, "expected a boolean", "true or false");
  }
  void only_keys(const YAML::Node& map, const std::set<std::string>& allowed, const std::string& path) const {
    for (const auto& kv : map) {
      const std::string k = kv.first.as<std::string>();
      if (!allowed.count(k)) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        throw InputError({source, kv.first.Mark().line + 1, path.empty() ? k : path + "." + k}, k,
                         "unknown key", list);
      }
    }
  }
  Eigen::Isometry3d pose(const YAML::Node& map, const std::string& path) const {
    only_keys(map, {"xyz_m", "rpy_deg"}, path);
    const auto xyz = numbers(require(map, "xyz_m", path, "[x, y, z] in metres"), path + ".xyz_m", 3);
    const auto rpy = numbers(require(map, "rpy_deg", path, "[roll, pitch, yaw] in degrees"), path + ".rpy_deg", 3);
    return pose_from_xyz_rpy({xyz[0], xyz[1], xyz[2]}, {rpy[0] * kDeg, rpy[1] * kDeg, rpy[2] * kDeg});
  }
};

// joints[i].link: {mass_kg, com_m: [x, y, z], inertia_kg_m2: [ixx, ixy, ixz, iyy, iyz, izz]} in chain frame i.
LinkInertial read_link(const Reader& r, const YAML::Node& n, const std::string& path) {
  r.only_keys(n, {"mass_kg", "com_m", "inertia_kg_m2"}, path);
  LinkInertial l;
  l.mass_kg = r.number_key(n, "mass_kg", path, "a mass >= 0 kg");
  if (!(l.mass_kg >= 0))
    throw InputError(r.at(n["mass_kg"], path + ".mass_kg"), format_number(l.mass_kg), "negative link mass", ">= 0 kg");
  const auto c = r.numbers(r.require(n, "com_m", path, "[x, y, z] in metres, chain frame"), path + ".com_m", 3);
  l.com_m = Eigen::Vector3d(c[0], c[1], c[2]);
  const std::string ik = path + ".inertia_kg_m2";
  const auto v = r.numbers(r.require(n, "inertia_kg_m2", path, "[ixx, ixy, ixz, iyy, iyz, izz] in kg m^2"), ik, 6);
  l.inertia_kg_m2 << v[0], v[1], v[2], v[1], v[3], v[4], v[2], v[4], v[5];
  if (!l.inertia_kg_m2.isZero(0)) {  // all zero is a point mass; otherwise a proper rigid-body inertia
    const double min_eig = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(l.inertia_kg_m2, Eigen::EigenvaluesOnly).eigenvalues()(0);
    if (!(min_eig > 0))
      throw InputError(r.at(n["inertia_kg_m2"], ik), fmt::format("smallest eigenvalue {:.6g}", min_eig),
                       "the inertia matrix is not positive definite",
                       "a positive-definite [ixx, ixy, ixz, iyy, iyz, izz] about the centre of mass, or all zero (point mass)");
  }
  l.known = true;
  return l;
}

// joints[i].motor: every key optional, 0 = unknown / none.
MotorSpec read_motor(const Reader& r, const YAML::Node& n, const std::string& path) {
  r.only_keys(n, {"torque_constant_nm_a", "resistance_ohm", "rotor_inertia_kg_m2", "coulomb_nm", "viscous_nm_s"}, path);
  auto non_negative = [&](const std::string& key, const std::string& unit) {
    if (!n[key]) return 0.0;
    const double v = r.number(n[key], path + "." + key);
    if (!(v >= 0)) throw InputError(r.at(n[key], path + "." + key), format_number(v), "must not be negative", ">= 0 " + unit + " (0 = unknown)");
    return v;
  };
  MotorSpec m;
  m.torque_constant_nm_a = non_negative("torque_constant_nm_a", "Nm/A (motor side)");
  m.winding_resistance_ohm = non_negative("resistance_ohm", "ohm");
  m.rotor_inertia_kg_m2 = non_negative("rotor_inertia_kg_m2", "kg m^2 (motor side)");
  m.coulomb_friction_nm = non_negative("coulomb_nm", "Nm (output side)");
  m.viscous_friction_nm_s = non_negative("viscous_nm_s", "Nm s/rad (output side)");
  return m;
}

JointSpec read_joint(const Reader& r, const YAML::Node& j, const std::string& path) {
  r.only_keys(j, {"name", "limits_deg", "max_velocity_rad_s", "max_acceleration_rad_s2", "max_jerk_rad_s3",
                  "rated_power_w", "gear_ratio", "rotor", "link", "motor"},
              path);
  JointSpec s;
  s.name = r.text(r.require(j, "name", path, "a joint name"), path + ".name");
  const auto lim = r.numbers(r.require(j, "limits_deg", path, "[lower, upper] in degrees"), path + ".limits_deg", 2);
  if (!(lim[0] < lim[1]))
    throw InputError(r.at(j["limits_deg"], path + ".limits_deg"), std::to_string(lim[0]) + ", " + std::to_string(lim[1]),
                     "lower limit must be below the upper limit", "lower < upper");
  s.lower_rad = lim[0] * kDeg;
  s.upper_rad = lim[1] * kDeg;
  auto positive = [&](const std::string& key, const std::string& unit) {
    const double v = r.number_key(j, key, path, "a positive number in " + unit);
    if (!(v > 0)) throw InputError(r.at(j[key], path + "." + key), std::to_string(v), "must be positive", "> 0 " + unit);
    return v;
  };
  s.max_velocity_rad_s = positive("max_velocity_rad_s", "rad/s");
  s.max_acceleration_rad_s2 = positive("max_acceleration_rad_s2", "rad/s^2");
  if (j["max_jerk_rad_s3"]) s.max_jerk_rad_s3 = positive("max_jerk_rad_s3", "rad/s^3");  // optional: 0 = unknown
  s.rated_power_w = positive("rated_power_w", "W");
  s.gear_ratio = positive("gear_ratio", "(ratio)");
  const YAML::Node rotor = r.require(j, "rotor", path, "{inner_rated_speed_rpm, outer_rated_speed_rpm, life_h}");
  const std::string rp = path + ".rotor";
  r.only_keys(rotor, {"inner_rated_speed_rpm", "outer_rated_speed_rpm", "life_h", "rated_torque_nm"}, rp);
  s.rotor.inner_rated_speed_rpm = r.number_key(rotor, "inner_rated_speed_rpm", rp, "rpm");
  s.rotor.outer_rated_speed_rpm = r.number_key(rotor, "outer_rated_speed_rpm", rp, "rpm");
  s.rotor.life_h = r.number_key(rotor, "life_h", rp, "hours");
  if (rotor["rated_torque_nm"]) {  // optional: 0 = unknown (the gear damage of energy/wear.hpp needs it)
    s.rotor.rated_torque_nm = r.number(rotor["rated_torque_nm"], rp + ".rated_torque_nm");
    if (!(s.rotor.rated_torque_nm > 0) || !std::isfinite(s.rotor.rated_torque_nm))
      throw InputError(r.at(rotor["rated_torque_nm"], rp + ".rated_torque_nm"), format_number(s.rotor.rated_torque_nm), "must be positive",
                       "> 0 Nm (the reducer's rated output torque), or leave the key out (unknown)");
  }
  if (j["link"]) s.link = read_link(r, j["link"], path + ".link");
  if (j["motor"]) s.motor = read_motor(r, j["motor"], path + ".motor");
  return s;
}

}  // namespace

RobotModel robot_from_yaml(const std::string& yaml_text, const std::string& source) {
  Reader r{source};
  const YAML::Node root = load_yaml(yaml_text, source);
  if (!root.IsMap()) throw InputError({source, 1, ""}, "", "a robot description must be a YAML mapping");
  r.only_keys(root, {"name", "description", "convention", "analytic_ik", "reach_m", "weight_reference_power_w", "dh", "joints", "base", "tool",
                    "idle_power_w", "payload_kg"}, "");
  RobotModel m;
  m.source = source;
  m.name = r.text(r.require(root, "name", "", "the robot's name"), "name");
  if (root["description"]) m.description = r.text(root["description"], "description");
  const std::string conv = r.text(r.require(root, "convention", "", "modified or standard"), "convention");
  if (conv == "modified") m.convention = DhConvention::Modified;
  else if (conv == "standard") m.convention = DhConvention::Standard;
  else throw InputError(r.at(root["convention"], "convention"), conv, "unknown D-H convention", "modified, standard");
  if (root["analytic_ik"]) m.analytic_ik = r.flag(root["analytic_ik"], "analytic_ik");
  if (root["reach_m"]) m.reach_m = r.number(root["reach_m"], "reach_m");
  if (root["weight_reference_power_w"]) {
    m.weight_reference_power_w = r.number(root["weight_reference_power_w"], "weight_reference_power_w");
    if (!(m.weight_reference_power_w > 0))
      throw InputError(r.at(root["weight_reference_power_w"], "weight_reference_power_w"), format_number(m.weight_reference_power_w),
                       "out of range", "a power > 0 W (Ma et al. 2023 Table 3 divides by 1000 W)");
  }

  for (const char* key : {"idle_power_w", "payload_kg"}) {
    if (!root[key]) continue;
    const double v = r.number(root[key], key);
    if (!(v >= 0))
      throw InputError(r.at(root[key], key), format_number(v), "must not be negative",
                       std::string(key) == "payload_kg" ? ">= 0 kg (gripper + fruit at the tool point)" : ">= 0 W");
    (std::string(key) == "payload_kg" ? m.payload_kg : m.idle_power_w) = v;
  }

  const YAML::Node dh = r.require(root, "dh", "", "a list of [alpha deg, a m, theta offset deg, d m] rows");
  if (!dh.IsSequence() || dh.size() == 0)
    throw InputError(r.at(dh, "dh"), "", "expected a non-empty list of D-H rows", "[alpha_deg, a_m, theta_deg, d_m] rows");
  if (dh.size() > static_cast<std::size_t>(kMaxJoints))
    throw InputError(r.at(dh, "dh"), std::to_string(dh.size()) + " rows", "too many joints",
                     "at most " + std::to_string(kMaxJoints) + " D-H rows");
  for (std::size_t i = 0; i < dh.size(); ++i) {
    const auto row = r.numbers(dh[i], "dh[" + std::to_string(i) + "]", 4);
    m.dh.push_back({row[0] * kDeg, row[1], row[2] * kDeg, row[3]});
  }
  const YAML::Node joints = r.require(root, "joints", "", "one entry per D-H row");
  if (!joints.IsSequence() || joints.size() != dh.size())
    throw InputError(r.at(joints, "joints"), joints.IsSequence() ? std::to_string(joints.size()) + " joints" : "not a list",
                     "joint count differs from the D-H row count", "exactly " + std::to_string(dh.size()) + " joints");
  for (std::size_t i = 0; i < joints.size(); ++i) m.joints.push_back(read_joint(r, joints[i], "joints[" + std::to_string(i) + "]"));
  if (root["base"]) m.base = r.pose(root["base"], "base");
  if (root["tool"]) m.tool = r.pose(root["tool"], "tool");
  if (m.analytic_ik && (m.dh.size() != 6 || m.convention != DhConvention::Modified))
    throw InputError(r.at(root["analytic_ik"], "analytic_ik"), "true",
                     "the closed-form IK needs a 6-row modified D-H table of the AUBO/UR family", "false");
  build_chain_from_dh(m);
  return m;
}

RobotModel load_robot_file(const std::string& path) {
  return robot_from_yaml(read_text_file(path, "robot description file", "a readable YAML file", ""), path);
}

std::vector<std::string> shipped_robot_names() {
  std::vector<std::string> names;
  for (const auto& kv : embedded::robot_files()) names.push_back(kv.first);
  return names;
}

RobotModel load_robot(const std::string& name_or_path, const InputError::Where& where) {
  const auto& files = embedded::robot_files();
  if (auto it = files.find(name_or_path); it != files.end()) return robot_from_yaml(it->second, "embedded:" + name_or_path + ".yaml");
  const bool looks_like_path = name_or_path.find('/') != std::string::npos ||
                               (name_or_path.size() > 5 && name_or_path.ends_with(".yaml")) ||
                               name_or_path.ends_with(".yml");
  if (looks_like_path) return load_robot_file(name_or_path);
  std::string list;
  for (const auto& kv : files) list += (list.empty() ? "" : ", ") + kv.first;
  throw InputError(where, name_or_path, "unknown robot", list + ", or a path to a robot YAML file");
}

}  // namespace pickopt
