// Picking scenes and cycles (picking.hpp): tool poses at the waypoints, IK branches, unreachable fruits, the
// scene file reader.
#include "pickopt/core/picking.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <limits>

#include "pickopt/core/options.hpp"
#include "pickopt/core/robot_io.hpp"
#include "pickopt/core/text_io.hpp"
#include "pickopt/core/yaml_input.hpp"

namespace pickopt {
namespace {


/// Unit radial direction of a point in the base's xy-plane (+x for a point on the base axis).
Eigen::Vector3d radial(const Eigen::Vector3d& p) {
  Eigen::Vector3d r(p.x(), p.y(), 0);
  return r.norm() < 1e-9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d(r.normalized());
}

/// A frame with tool z along `z` and tool x along `x` (made orthogonal to z), at `p`.
Eigen::Isometry3d frame(const Eigen::Vector3d& p, const Eigen::Vector3d& z, const Eigen::Vector3d& x_hint) {
  const Eigen::Vector3d zn = z.normalized();
  const Eigen::Vector3d x = (x_hint - x_hint.dot(zn) * zn).normalized();
  Eigen::Matrix3d r;
  r.col(0) = x;
  r.col(1) = zn.cross(x);
  r.col(2) = zn;
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = r;
  t.translation() = p;
  return t;
}

Eigen::Vector3d approach_direction(const PickScene& scene, const Fruit& f) {
  return scene.approach == Approach::Horizontal ? radial(f.position_m) : Eigen::Vector3d::UnitZ();
}

Waypoint waypoint(const RobotModel& robot, const Eigen::Isometry3d& pose, const IkOptions& opt, std::string* reason) {
  Waypoint w;
  w.pose = pose;
  IkResult r = ik(robot, pose, opt);
  w.branches = std::move(r.solutions);
  if (w.branches.empty() && reason) *reason = r.reason;
  return w;
}

std::string fmt_xyz(const Eigen::Vector3d& p) { return fmt::format("({:.4g}, {:.4g}, {:.4g}) m", p.x(), p.y(), p.z()); }

}  // namespace

std::string to_string(Approach a) { return a == Approach::Horizontal ? "horizontal" : "vertical-up"; }

std::vector<Grade> ma2023_grades(std::size_t premium_drop, std::size_t level1_drop, std::size_t level2_drop) {
  // Ma et al. 2023 Table 1: boundaries midway between adjacent grades' printed extremes
  return {{"premium", 121.735, premium_drop}, {"level 1", 100.67, level1_drop}, {"level 2", 0, level2_drop}};
}

std::size_t drop_off_of(const PickScene& scene, const Fruit& fruit, const InputError::Where& where) {
  if (scene.grades.empty()) return 0;
  if (!(fruit.mass_g > 0))
    throw InputError(where, fruit.id, "the scene grades fruit by mass and this fruit has none",
                     "a fruit CSV with a mass_g column (id,x,y,z,mass_g), or a scene without grades");
  const Grade* best = nullptr;  // the grade with the largest min_mass_g the fruit meets
  for (const auto& g : scene.grades)
    if (fruit.mass_g >= g.min_mass_g && (!best || g.min_mass_g > best->min_mass_g)) best = &g;
  if (!best)
    throw InputError(where, fmt::format("{} g", fruit.mass_g), "fruit " + fruit.id + " is lighter than every grade",
                     "a grade with min_mass_g 0 (the lowest grade)");
  return best->drop_off;
}

Eigen::Isometry3d pick_pose(const PickScene& scene, const Fruit& fruit) {
  const Eigen::Vector3d z = approach_direction(scene, fruit);
  // horizontal: tool x horizontal and perpendicular to the approach; vertical-up: tool x radial
  const Eigen::Vector3d x = scene.approach == Approach::Horizontal ? Eigen::Vector3d(z.y(), -z.x(), 0) : radial(fruit.position_m);
  return frame(fruit.position_m, z, x);
}

Eigen::Isometry3d pre_pick_pose(const PickScene& scene, const Fruit& fruit) {
  Eigen::Isometry3d t = pick_pose(scene, fruit);
  t.translation() -= scene.pre_pick_offset_m * t.linear().col(2);  // back off along the approach (Ma 3.1)
  return t;
}

Eigen::Isometry3d drop_off_pose(const DropOff& d) { return frame(d.position_m, -Eigen::Vector3d::UnitZ(), radial(d.position_m)); }

void check_pick_scene(const PickScene& scene, const InputError::Where& where) {
  auto at = [&](const std::string& key) {
    InputError::Where w = where;
    w.key = key;
    return w;
  };
  if (scene.fruits.empty()) throw InputError(at("fruits"), "", "no fruits", "a fruit CSV with at least one row");
  if (!std::isfinite(scene.pre_pick_offset_m) || scene.pre_pick_offset_m < 0)
    throw InputError(at("pre_pick_offset_m"), format_number(scene.pre_pick_offset_m), "out of range", "a distance >= 0 m");
  if (!std::isfinite(scene.dwell_s) || scene.dwell_s < 0) throw InputError(at("dwell_s"), format_number(scene.dwell_s), "out of range", ">= 0 s");
  if (scene.drop_offs.empty() && !scene.grades.empty())
    throw InputError(at("grades"), "", "grades need their drop-off points", "drop_offs with one point per grade");
  for (const auto& d : scene.drop_offs)
    if (!d.position_m.allFinite()) throw InputError(at("drop_off_m"), d.name, "not a finite position", "[x, y, z] in metres");
  for (const auto& g : scene.grades) {
    if (g.drop_off >= scene.drop_offs.size())
      throw InputError(at("grades"), g.name, fmt::format("drop-off {} does not exist", g.drop_off),
                       fmt::format("0..{}", scene.drop_offs.size() - 1));
    if (!std::isfinite(g.min_mass_g) || g.min_mass_g < 0)
      throw InputError(at("grades"), format_number(g.min_mass_g), "grade " + g.name + ": min_mass_g out of range", ">= 0 g");
  }
  if (scene.initial.size() != static_cast<Eigen::Index>(scene.robot.dof()))
    throw InputError(at("initial_deg"), std::to_string(scene.initial.size()) + " values",
                     "the initial configuration needs one angle per joint", std::to_string(scene.robot.dof()) + " angles");
  if (!scene.initial.allFinite()) throw InputError(at("initial_deg"), "", "not finite", "finite angles");
}

std::optional<Eigen::Vector3d> parse_drop_off_text(const std::string& text, const InputError::Where& where) {
  if (trim(text) == "none") return std::nullopt;
  const auto cells = split_trimmed(text, ',');
  if (cells.size() != 3) throw InputError(where, text, "expected x,y,z", "three comma-separated numbers in metres, or none (continuous picking)");
  Eigen::Vector3d d;
  for (int i = 0; i < 3; ++i) d[i] = parse_real(cells[static_cast<std::size_t>(i)], where, -1e3, 1e3);
  return d;
}

JointVector parse_joint_degrees_text(const std::string& text, std::size_t dof, const InputError::Where& where) {
  const auto cells = split_trimmed(text, ',');
  if (cells.size() != dof)
    throw InputError(where, text, fmt::format("expected {} joint angles", dof), fmt::format("{} angles in degrees, comma-separated", dof));
  JointVector q(static_cast<Eigen::Index>(dof));
  for (std::size_t i = 0; i < dof; ++i) q[static_cast<Eigen::Index>(i)] = parse_real(cells[i], where, -1e4, 1e4) * M_PI / 180.0;
  return q;
}

PickCycles build_pick_cycles(const PickScene& scene, const IkOptions& ik_options) {
  check_pick_scene(scene, {scene.source, 0, ""});
  IkOptions opt = ik_options;
  opt.within_limits = true;  // a branch outside the joint limits cannot be driven
  if (!within_limits(scene.robot, scene.initial))
    throw InfeasibleError(scene.source + ": the initial configuration lies outside the joint limits of " + scene.robot.name);
  PickCycles out;
  for (const auto& d : scene.drop_offs) {
    std::string why;
    out.drop_offs.push_back(waypoint(scene.robot, drop_off_pose(d), opt, &why));
    if (out.drop_offs.back().branches.empty())
      throw InfeasibleError(fmt::format("{}: drop-off {} at {} (tool pointing down) is out of reach of {}: {}", scene.source,
                                        d.name.empty() ? std::to_string(out.drop_offs.size()) : d.name, fmt_xyz(d.position_m),
                                        scene.robot.name, why));
  }
  for (std::size_t i = 0; i < scene.fruits.size(); ++i) {
    const Fruit& f = scene.fruits[i];
    PickCycle c;
    c.fruit = i;
    c.drop_off = drop_off_of(scene, f, {scene.source, 0, "fruits"});
    std::string why;
    c.pick = waypoint(scene.robot, pick_pose(scene, f), opt, &why);
    if (c.pick.branches.empty()) {
      out.unreachable.push_back({i, f.id, "pick point " + fmt_xyz(f.position_m) + ": " + why});
      continue;
    }
    c.pre_pick = waypoint(scene.robot, pre_pick_pose(scene, f), opt, &why);
    if (c.pre_pick.branches.empty()) {
      out.unreachable.push_back({i, f.id, "pre-pick point " + fmt_xyz(c.pre_pick.pose.translation()) + ": " + why});
      continue;
    }
    out.cycles.push_back(std::move(c));
  }
  return out;
}

// ---- scene files ---------------------------------------------------------------------------------------------

PickScene parse_pick_scene(const std::string& yaml_text, const std::string& source, const std::string& base_dir, const SceneFiles& files) {
  const YAML::Node root = load_yaml(yaml_text, source);
  const YamlReader c{source};
  c.only(root, {"robot", "fruits", "approach", "pre_pick_offset_m", "drop_off_m", "drop_offs", "grades", "initial_deg", "dwell_s"}, "");
  PickScene s;
  s.source = source;
  if (!root["robot"]) throw InputError(c.at(root, "robot"), "", "missing key", "a shipped robot name (pickopt robots) or a robot file");
  const std::string robot = c.text(root["robot"], "robot");
  s.robot = files.robot ? files.robot(robot, c.at(root["robot"], "robot")) : load_robot(robot, c.at(root["robot"], "robot"));
  if (!root["fruits"]) throw InputError(c.at(root, "fruits"), "", "missing key", "a fruit CSV (id,x,y,z[,mass_g], metres)");
  std::filesystem::path fp(c.text(root["fruits"], "fruits"));
  if (fp.is_relative()) fp = std::filesystem::path(base_dir) / fp;
  s.fruits = files.fruits ? files.fruits(fp.lexically_normal().string()) : read_fruits_csv(fp.lexically_normal().string());
  if (const auto a = root["approach"]) {
    const std::string t = c.text(a, "approach");
    if (t == "horizontal") s.approach = Approach::Horizontal;
    else if (t == "vertical-up") s.approach = Approach::VerticalUp;
    else throw InputError(c.at(a, "approach"), t, "unknown approach" + did_you_mean(t, {"horizontal", "vertical-up"}), "horizontal, vertical-up");
  }
  if (const auto o = root["pre_pick_offset_m"]) s.pre_pick_offset_m = c.real(o, "pre_pick_offset_m", 0, 10);
  if (const auto d = root["dwell_s"]) s.dwell_s = c.real(d, "dwell_s", 0, 1e6);
  auto xyz = [&](const YAML::Node& n, const std::string& key) {
    if (!n.IsSequence() || n.size() != 3) throw InputError(c.at(n, key), "", "expected [x, y, z]", "three numbers in metres");
    return Eigen::Vector3d(c.real(n[0], key, -1e3, 1e3), c.real(n[1], key, -1e3, 1e3), c.real(n[2], key, -1e3, 1e3));
  };
  if (root["drop_off_m"] && root["drop_offs"])
    throw InputError(c.at(root["drop_offs"], "drop_offs"), "", "give drop_off_m or drop_offs, not both", "one fixed point or a list");
  bool continuous = false;  // drop_off_m: none -- the fruit leaves through the end-effector (Zhang's end-picker)
  if (const auto d = root["drop_off_m"]) {
    if (d.IsScalar() && d.Scalar() == "none") continuous = true;
    else s.drop_offs.push_back({"drop-off", xyz(d, "drop_off_m")});
  }
  if (const auto list = root["drop_offs"]) {
    if (!list.IsSequence() || list.size() == 0) throw InputError(c.at(list, "drop_offs"), "", "expected a list", "[{name: N, xyz_m: [x, y, z]}, ...]");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string path = fmt::format("drop_offs[{}]", i);
      c.only(list[i], {"name", "xyz_m"}, path);
      if (!list[i]["xyz_m"]) throw InputError(c.at(list[i], path + ".xyz_m"), "", "missing key", "[x, y, z] in metres");
      s.drop_offs.push_back({list[i]["name"] ? c.text(list[i]["name"], path + ".name") : std::to_string(i), xyz(list[i]["xyz_m"], path + ".xyz_m")});
    }
  }
  if (s.drop_offs.empty() && !continuous)
    throw InputError(c.at(root, "drop_off_m"), "", "missing key",
                     "drop_off_m: [x, y, z] (one fixed point), none (continuous picking), or drop_offs with grades");
  if (const auto g = root["grades"]) {
    if (!g.IsSequence() || g.size() == 0) throw InputError(c.at(g, "grades"), "", "expected a list", "[{name, min_mass_g, drop_off}, ...]");
    for (std::size_t i = 0; i < g.size(); ++i) {
      const std::string path = fmt::format("grades[{}]", i);
      c.only(g[i], {"name", "min_mass_g", "drop_off"}, path);
      Grade gr;
      gr.name = g[i]["name"] ? c.text(g[i]["name"], path + ".name") : std::to_string(i);
      if (!g[i]["min_mass_g"]) throw InputError(c.at(g[i], path + ".min_mass_g"), "", "missing key", "a mass >= 0 g");
      gr.min_mass_g = c.real(g[i]["min_mass_g"], path + ".min_mass_g", 0, 1e6);
      if (!g[i]["drop_off"]) throw InputError(c.at(g[i], path + ".drop_off"), "", "missing key", "a drop_offs name or index");
      const std::string d = c.text(g[i]["drop_off"], path + ".drop_off");
      bool found = false;
      for (std::size_t k = 0; k < s.drop_offs.size() && !found; ++k)
        if (s.drop_offs[k].name == d) gr.drop_off = k, found = true;
      if (!found) {
        std::vector<std::string> names;
        for (const auto& x : s.drop_offs) names.push_back(x.name);
        throw InputError(c.at(g[i]["drop_off"], path + ".drop_off"), d, "no drop-off of this name" + did_you_mean(d, names),
                         fmt::format("{}", fmt::join(names, ", ")));
      }
      s.grades.push_back(gr);
    }
  }
  s.initial = JointVector::Zero(static_cast<Eigen::Index>(s.robot.dof()));
  if (const auto q = root["initial_deg"]) {
    if (!q.IsSequence() || q.size() != s.robot.dof())
      throw InputError(c.at(q, "initial_deg"), "", fmt::format("expected {} joint angles", s.robot.dof()), "a list of angles in degrees");
    for (std::size_t i = 0; i < q.size(); ++i) s.initial[static_cast<Eigen::Index>(i)] = c.real(q[i], "initial_deg", -1e4, 1e4) * M_PI / 180.0;
  }
  for (std::size_t i = 0; i < s.fruits.size(); ++i) drop_off_of(s, s.fruits[i], c.at(root["fruits"], "fruits"));  // every fruit has a grade
  check_pick_scene(s, {source, 0, ""});
  return s;
}

PickScene read_pick_scene(const std::string& path) {
  const std::string text = read_text_file(path, "picking scene", "a scene YAML (robot, fruits, drop_off_m, ...)");
  const std::string dir = std::filesystem::path(path).parent_path().string();
  return parse_pick_scene(text, path, dir.empty() ? "." : dir);
}

}  // namespace pickopt
