// Multi-arm layout files, IK reach per fruit and the circle fit (layout.hpp).
#include "pickopt/allocation/layout.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <map>

#include "pickopt/core/ik.hpp"
#include "pickopt/core/robot_io.hpp"
#include "pickopt/core/text_io.hpp"
#include "pickopt/core/yaml_input.hpp"

namespace pickopt::allocation {
namespace {

constexpr double kDeg = M_PI / 180.0;

RobotModel layout_robot(const std::string& name, const std::string& base_dir, const InputError::Where& where) {
  const auto shipped = shipped_robot_names();
  if (std::find(shipped.begin(), shipped.end(), name) != shipped.end()) return load_robot(name, where);
  const bool file = name.find('/') != std::string::npos || name.ends_with(".yaml") || name.ends_with(".yml");
  std::filesystem::path p(name);
  if (file && p.is_relative()) p = std::filesystem::path(base_dir) / p;  // a robot file beside the layout
  return load_robot(p.string(), where);
}

JointVector home_of(const YamlReader& c, const YAML::Node& n, const std::string& key, const RobotModel& robot) {
  if (!n.IsSequence() || n.size() != robot.dof())
    throw InputError(c.at(n, key), "", fmt::format("expected {} joint angles for {}", robot.dof(), robot.name), "a list of angles in degrees");
  JointVector q(static_cast<Eigen::Index>(robot.dof()));
  for (std::size_t i = 0; i < n.size(); ++i) q[static_cast<Eigen::Index>(i)] = c.real(n[i], key, -1e4, 1e4) * kDeg;
  if (!within_limits(robot, q))
    throw InputError(c.at(n, key), "", fmt::format("the home configuration lies outside the joint limits of {}", robot.name),
                     "angles inside every joint's limits");
  return q;
}

/// A scene for one arm: its robot, continuous picking (no drop-off), the fruits in its base frame.
PickScene arm_scene(const Layout& l, std::size_t a, const std::vector<Fruit>& world_fruits) {
  const LayoutArm& arm = l.arms[a];
  PickScene s;
  s.source = l.source + " (" + arm.name + ")";
  s.robot = arm.robot;
  s.approach = l.approach;
  s.pre_pick_offset_m = l.pre_pick_offset_m;
  s.initial = arm.home;
  s.dwell_s = l.dwell_s;
  const Eigen::Isometry3d to_base = arm.world_to_base();
  for (Fruit f : world_fruits) {
    f.position_m = to_base * f.position_m;
    s.fruits.push_back(std::move(f));
  }
  return s;
}

/// True when the point (arm base frame) has an IK branch inside the limits at its pick and pre-pick poses.
bool reaches(const PickScene& scene, const Eigen::Vector3d& at) {
  IkOptions opt;
  opt.within_limits = true;
  const Fruit f{"probe", at, 0};
  return !ik(scene.robot, pick_pose(scene, f), opt).solutions.empty() && !ik(scene.robot, pre_pick_pose(scene, f), opt).solutions.empty();
}

}  // namespace

Eigen::Isometry3d LayoutArm::world_to_base() const {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translate(base_m);
  t.rotate(Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()));
  return t.inverse();
}

Layout parse_layout(const std::string& text, const std::string& source, const std::string& base_dir, const RobotLoader& robots) {
  const auto robot_named = [&](const std::string& name, const InputError::Where& where) {
    return robots ? robots(name, where) : layout_robot(name, base_dir, where);
  };
  const YAML::Node root = load_yaml(text, source);
  const YamlReader c{source};
  c.only(root, {"plane_height_m", "robot", "home_deg", "approach", "pre_pick_offset_m", "reach", "dwell_s", "min_base_separation_m", "row", "arms"}, "");
  Layout l;
  l.source = source;
  if (!root["plane_height_m"]) throw InputError(c.at(root, "plane_height_m"), "", "missing key", "the picking plane's height in m (world z; Zhang: 0.6)");
  l.plane_height_m = c.real(root["plane_height_m"], "plane_height_m", -100, 100);
  if (const auto a = root["approach"]) {
    const std::string t = c.text(a, "approach");
    if (t == "horizontal") l.approach = Approach::Horizontal;
    else if (t == "vertical-up") l.approach = Approach::VerticalUp;
    else throw InputError(c.at(a, "approach"), t, "unknown approach" + did_you_mean(t, {"horizontal", "vertical-up"}), "horizontal, vertical-up");
  }
  if (const auto o = root["pre_pick_offset_m"]) l.pre_pick_offset_m = c.real(o, "pre_pick_offset_m", 0, 10);
  if (const auto d = root["dwell_s"]) l.dwell_s = c.real(d, "dwell_s", 0, 1e6);
  if (const auto d = root["min_base_separation_m"]) l.min_base_separation_m = c.real(d, "min_base_separation_m", 0, 100);
  if (const auto r = root["reach"]) {
    const std::string t = c.text(r, "reach");
    if (t == "ik") l.reach = ReachModel::Ik;
    else if (t == "circle") l.reach = ReachModel::Circle;
    else throw InputError(c.at(r, "reach"), t, "unknown reach model" + did_you_mean(t, {"ik", "circle"}), "ik, circle");
  }
  const auto default_robot = [&](const YAML::Node& arm, const std::string& path) {
    if (arm && arm["robot"]) return robot_named(c.text(arm["robot"], path + ".robot"), c.at(arm["robot"], path + ".robot"));
    if (!root["robot"]) throw InputError(c.at(arm ? arm : root, path.empty() ? "robot" : path + ".robot"), "", "missing key", "a shipped robot name or a robot file (here or at the top)");
    return robot_named(c.text(root["robot"], "robot"), c.at(root["robot"], "robot"));
  };
  const auto home = [&](const YAML::Node& arm, const std::string& path, const RobotModel& robot) {
    if (arm && arm["home_deg"]) return home_of(c, arm["home_deg"], path + ".home_deg", robot);
    if (root["home_deg"]) return home_of(c, root["home_deg"], "home_deg", robot);
    JointVector q = JointVector::Zero(static_cast<Eigen::Index>(robot.dof()));
    if (!within_limits(robot, q))
      throw InputError(c.at(arm ? arm : root, path.empty() ? "home_deg" : path + ".home_deg"), "", "missing key: all zeros lie outside the joint limits of " + robot.name,
                       "home_deg: a configuration inside the limits");
    return q;
  };
  if (root["row"] && root["arms"]) throw InputError(c.at(root["arms"], "arms"), "", "give row or arms, not both", "row: {arms, spacing_m} or a list of arms");
  if (const auto row = root["row"]) {
    c.only(row, {"arms", "spacing_m"}, "row");
    if (!row["arms"]) throw InputError(c.at(row, "row.arms"), "", "missing key", fmt::format("1 to {} arms", kMaxArms));
    if (!row["spacing_m"]) throw InputError(c.at(row, "row.spacing_m"), "", "missing key", "the distance between neighbouring bases in m (Zhang: 1)");
    const auto m = c.count(row["arms"], "row.arms", 1, kMaxArms);
    const double s = c.real(row["spacing_m"], "row.spacing_m", -100, 100);
    const RobotModel robot = default_robot(YAML::Node(), "");
    const JointVector q = home(YAML::Node(), "", robot);
    for (std::size_t k = 0; k < m; ++k)
      l.arms.push_back({fmt::format("arm{}", k + 1), Eigen::Vector3d(static_cast<double>(k) * s, 0, 0), 0, robot, q, c.at(row["spacing_m"], "row.spacing_m")});
  } else if (const auto arms = root["arms"]) {
    if (!arms.IsSequence() || arms.size() == 0 || arms.size() > kMaxArms)
      throw InputError(c.at(arms, "arms"), "", "expected a list of arms", fmt::format("1 to {} arms: [{{name, base_m: [x, y, z], yaw_deg, robot, home_deg}}, ...]", kMaxArms));
    for (std::size_t i = 0; i < arms.size(); ++i) {
      const std::string path = fmt::format("arms[{}]", i);
      const YAML::Node& n = arms[i];
      c.only(n, {"name", "base_m", "yaw_deg", "robot", "home_deg"}, path);
      LayoutArm a;
      a.where = c.at(n, path);
      a.name = n["name"] ? c.text(n["name"], path + ".name") : fmt::format("arm{}", i + 1);
      if (!n["base_m"]) throw InputError(c.at(n, path + ".base_m"), "", "missing key", "[x, y, z] in metres (world)");
      const YAML::Node& b = n["base_m"];
      if (!b.IsSequence() || b.size() != 3) throw InputError(c.at(b, path + ".base_m"), "", "expected [x, y, z]", "three numbers in metres");
      for (int k = 0; k < 3; ++k) a.base_m[k] = c.real(b[static_cast<std::size_t>(k)], path + ".base_m", -1e3, 1e3);
      if (n["yaw_deg"]) a.yaw_rad = c.real(n["yaw_deg"], path + ".yaw_deg", -360, 360) * kDeg;
      a.robot = default_robot(n, path);
      a.home = home(n, path, a.robot);
      for (const auto& other : l.arms)
        if (other.name == a.name) throw InputError(c.at(n["name"] ? n["name"] : n, path + ".name"), a.name, "two arms of the same name", "distinct names");
      l.arms.push_back(std::move(a));
    }
  } else {
    throw InputError(c.at(root, "arms"), "", "missing key", "row: {arms: M, spacing_m: S} or arms: [{name, base_m, ...}, ...]");
  }
  check_layout(l);
  return l;
}

void check_layout(const Layout& l) {
  if (l.arms.empty() || l.arms.size() > kMaxArms)
    throw InputError({l.source, 0, "arms"}, std::to_string(l.arms.size()), "arm count out of range", fmt::format("1 to {} arms", kMaxArms));
  for (std::size_t i = 0; i < l.arms.size(); ++i)
    for (std::size_t j = i + 1; j < l.arms.size(); ++j) {
      const double d = (l.arms[i].base_m - l.arms[j].base_m).norm();
      if (d < l.min_base_separation_m)
        throw InputError(l.arms[j].where, format_number(d) + " m",
                         fmt::format("the bases of {} and {} overlap", l.arms[i].name, l.arms[j].name),
                         fmt::format("bases at least min_base_separation_m = {} m apart", format_number(l.min_base_separation_m)));
    }
}

Layout read_layout(const std::string& path) {
  const std::string text = read_text_file(path, "multi-arm layout", "a layout YAML (plane_height_m, robot, row or arms, ...)");
  const std::string dir = std::filesystem::path(path).parent_path().string();
  return parse_layout(text, path, dir.empty() ? "." : dir);
}

CircleFit fit_reach_circle(const Layout& l, std::size_t arm, std::size_t rays) {
  if (rays < 3) throw InputError({"option", 0, "rays"}, std::to_string(rays), "too few rays for a circle fit", ">= 3");
  const PickScene scene = arm_scene(l, arm, {});
  // the plane in the base frame: base upright, so at height plane_height_m - base z
  const double h = l.plane_height_m - l.arms[arm].base_m.z();
  constexpr double kStep = 0.005, kMaxRadius = 3.0;
  const auto probe = [&](double azimuth, double r) { return reaches(scene, Eigen::Vector3d(r * std::cos(azimuth), r * std::sin(azimuth), h)); };
  // refine a boundary between r_in (reached) and r_out (not) to 0.1 mm
  const auto refine = [&](double azimuth, double r_in, double r_out) {
    while (std::abs(r_out - r_in) > 1e-4) {
      const double mid = 0.5 * (r_in + r_out);
      (probe(azimuth, mid) ? r_in : r_out) = mid;
    }
    return 0.5 * (r_in + r_out);
  };
  std::vector<double> inner, outer;
  for (std::size_t k = 0; k < rays; ++k) {
    const double az = 2 * M_PI * static_cast<double>(k) / static_cast<double>(rays);
    double first = -1, last = -1;
    for (double r = 0; r <= kMaxRadius; r += kStep)
      if (probe(az, r)) {
        if (first < 0) first = r;
        last = r;
      }
    if (first < 0) continue;  // this ray reaches nothing
    inner.push_back(first == 0 ? 0 : refine(az, first, first - kStep));
    outer.push_back(refine(az, last, last + kStep));
  }
  CircleFit fit;
  fit.azimuths = rays;
  if (outer.empty()) return fit;  // nothing on this plane is reached
  // rays that reach nothing count as radius 0 for the spread
  for (std::size_t k = outer.size(); k < rays; ++k) inner.push_back(0), outer.push_back(0);
  const auto mean = [](const std::vector<double>& v) {
    double s = 0;
    for (const double x : v) s += x;
    return s / static_cast<double>(v.size());
  };
  fit.inner_radius_m = mean(inner);
  fit.outer_radius_m = mean(outer);
  for (std::size_t k = 0; k < rays; ++k) {
    fit.inner_spread_m = std::max(fit.inner_spread_m, std::abs(inner[k] - fit.inner_radius_m));
    fit.outer_spread_m = std::max(fit.outer_spread_m, std::abs(outer[k] - fit.outer_radius_m));
  }
  return fit;
}

LayoutProblem layout_problem(const Layout& l, const std::vector<Fruit>& fruits, const std::string& source) {
  for (std::size_t f = 0; f < fruits.size(); ++f)
    if (std::abs(fruits[f].position_m.z() - l.plane_height_m) > 1e-3)
      throw InputError({source, 0, fmt::format("row {} (fruit {}): z", f + 1, fruits[f].id)}, format_number(fruits[f].position_m.z()),
                       fmt::format("off the picking plane of {} (plane_height_m {})", l.source, format_number(l.plane_height_m)),
                       "every fruit on the plane (z within 1 mm)");
  LayoutProblem out;
  AllocationProblem& p = out.problem;
  for (const auto& f : fruits) {
    p.fruits.emplace_back(f.position_m.x(), f.position_m.y());
    p.fruit_ids.push_back(f.id);
  }
  p.reach.assign(fruits.size(), 0);
  std::map<std::string, CircleFit> fits;  // one scan per (robot, base height, home): yaw and position do not change it
  for (std::size_t a = 0; a < l.arms.size(); ++a) {
    const LayoutArm& arm = l.arms[a];
    out.scenes.push_back(arm_scene(l, a, fruits));
    out.cycles.push_back(build_pick_cycles(out.scenes.back()));
    std::vector<int> of(fruits.size(), -1);
    for (std::size_t k = 0; k < out.cycles.back().cycles.size(); ++k) of[out.cycles.back().cycles[k].fruit] = static_cast<int>(k);
    out.cycle_of.push_back(of);
    const Eigen::Vector3d home = arm.world_to_base().inverse() * fk(arm.robot, arm.home).translation();
    p.arms.push_back({arm.name, arm.base_m.head<2>(), home.head<2>()});
    CircleFit fit;
    if (l.reach == ReachModel::Circle) {
      const std::string key = fmt::format("{}|{}|{}|{}", arm.robot.source, arm.robot.name, arm.base_m.z(), fmt::join(arm.home, ","));
      if (!fits.count(key)) fits[key] = fit_reach_circle(l, a);
      fit = fits[key];
    }
    const Eigen::Isometry3d to_base = arm.world_to_base();
    for (std::size_t f = 0; f < fruits.size(); ++f) {
      const Eigen::Vector3d q = to_base * fruits[f].position_m;
      const double r = q.head<2>().norm();
      const bool by_circle = r >= fit.inner_radius_m && r <= fit.outer_radius_m && fit.outer_radius_m > 0;
      const bool by_ik = of[f] >= 0;
      fit.disagreements += by_circle != by_ik;
      if (l.reach == ReachModel::Ik ? by_ik : by_circle) p.reach[f] |= 1u << a;
    }
    fit.fruits = fruits.size();
    if (l.reach == ReachModel::Circle) out.fits.push_back(fit);
  }
  return out;
}

}  // namespace pickopt::allocation
