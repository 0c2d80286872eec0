// pickopt robots | fk | ik | workspace
#include <fmt/format.h>

#include "pickopt/core/errors.hpp"
#include "pickopt/core/ik.hpp"
#include "pickopt/core/robot_io.hpp"
#include "pickopt/core/workspace.hpp"
#include "pickopt/experiments/cli.hpp"

namespace pickopt::cli {
namespace {

nlohmann::json row_major(const Eigen::Isometry3d& t) {
  nlohmann::json a = nlohmann::json::array();
  const Eigen::Matrix4d m = t.matrix();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) a.push_back(m(r, c));
  return a;
}

std::string fixed(double v, int digits = 6) { return fmt::format("{:.{}f}", v, digits); }

}  // namespace

void add_robots_command(CLI::App& app, Output& out) {
  auto* sub = app.add_subcommand("robots", "list the shipped robot descriptions");
  static Format format = Format::Table;
  add_format_option(sub, format);
  sub->callback([&out] {
    nlohmann::json list = nlohmann::json::array();
    Table table({"name", "dof", "convention", "analytic IK", "reach (m)", "description"});
    for (const auto& name : shipped_robot_names()) {
      const RobotModel r = load_robot(name);
      list.push_back({{"name", r.name}, {"dof", r.dof()}, {"analytic_ik", r.analytic_ik}, {"reach_m", r.reach_m},
                      {"description", r.description}});
      table.row({r.name, std::to_string(r.dof()), r.convention == DhConvention::Modified ? "modified D-H" : "standard D-H",
                 r.analytic_ik ? "yes" : "no", fixed(r.reach_m, 4), r.description});
    }
    if (format == Format::Json) out.json({{"robots", list}});
    else out.text += table.str();
  });
}

void add_fk_command(CLI::App& app, Output& out) {
  auto* sub = app.add_subcommand("fk", "forward kinematics: joint angles (rad) -> flange pose (m)");
  static std::string robot_name, joints;
  static Format format = Format::Table;
  sub->add_option("--robot", robot_name, "shipped robot name or robot YAML file")->required();
  sub->add_option("--joints", joints, "q1,...,qn in radians")->required();
  add_format_option(sub, format);
  sub->callback([&out] {
    const RobotModel robot = load_robot(robot_name, option_where("--robot"));
    const auto q = parse_numbers_option(joints, "--joints", robot.dof());
    const Eigen::Isometry3d t = fk(robot, Eigen::Map<const Eigen::VectorXd>(q.data(), static_cast<Eigen::Index>(q.size())));
    if (format == Format::Json) {
      out.json({{"robot", robot.name}, {"T", row_major(t)}});
      return;
    }
    out.line(fmt::format("flange pose of {} (row-major 4x4, metres):", robot.name));
    for (int r = 0; r < 4; ++r)
      out.line(fmt::format("  {:>12.6f} {:>12.6f} {:>12.6f} {:>12.6f}", t.matrix()(r, 0), t.matrix()(r, 1),
                           t.matrix()(r, 2), t.matrix()(r, 3)));
  });
}

void add_ik_command(CLI::App& app, Output& out) {
  auto* sub = app.add_subcommand("ik", "inverse kinematics: flange pose -> all joint solutions (rad)");
  static std::string robot_name, pose;
  static Format format = Format::Table;
  static bool within = false, numeric = false;
  sub->add_option("--robot", robot_name, "shipped robot name or robot YAML file")->required();
  sub->add_option("--pose", pose, "t00,t01,...,t33: 16 numbers, row-major, metres")->required();
  sub->add_flag("--within-limits", within, "keep only solutions inside the joint limits (with +-2pi copies)");
  sub->add_flag("--numeric", numeric, "use the numeric multi-start solver even when a closed form exists");
  add_format_option(sub, format);
  sub->callback([&out] {
    const RobotModel robot = load_robot(robot_name, option_where("--robot"));
    const Eigen::Isometry3d target = pose_from_row_major(parse_numbers_option(pose, "--pose", 16), option_where("--pose"));
    IkOptions opt;
    opt.within_limits = within;
    const IkResult res = numeric ? ik_numeric(robot, target, opt) : ik(robot, target, opt);
    if (format == Format::Json) {
      nlohmann::json sols = nlohmann::json::array();
      for (const auto& q : res.solutions) sols.push_back(std::vector<double>(q.data(), q.data() + q.size()));
      out.json({{"robot", robot.name}, {"solutions", sols}, {"reason", res.reason}, {"singular", res.singular}});
      return;
    }
    Table table({"#", "q1", "q2", "q3", "q4", "q5", "q6", "in limits"});
    for (std::size_t i = 0; i < res.solutions.size(); ++i) {
      std::vector<std::string> row{std::to_string(i + 1)};
      for (Eigen::Index k = 0; k < res.solutions[i].size(); ++k) row.push_back(fixed(res.solutions[i][k], 6));
      row.push_back(within_limits(robot, res.solutions[i]) ? "yes" : "no");
      table.row(row);
    }
    out.line(fmt::format("{} IK solutions for {} (radians): {}", res.solutions.size(), robot.name, res.reason));
    if (!res.solutions.empty()) out.text += table.str();
  });
}

void add_workspace_command(CLI::App& app, Output& out) {
  auto* sub = app.add_subcommand("workspace", "Monte Carlo workspace: plane radii, volume, SLI (Zhang Fig. 11, Ma eq. 2)");
  static std::string robot_name = "aubo_i5";
  static std::vector<double> heights;
  static WorkspaceOptions opt;
  static Format format = Format::Table;
  sub->add_option("--robot", robot_name, "shipped robot name or robot YAML file")->capture_default_str();
  add_real_list_option(sub, "--height", heights, "plane height(s) above the base mounting plane, m (repeatable, comma-separated); "
                                                 "default: Zhang Fig. 11 heights");
  add_integer_option(sub, "--samples", opt.samples, std::size_t{1000}, std::size_t{100'000'000}, "Monte Carlo joint samples");
  add_seed_option(sub, "--seed", opt.seed, "random seed");
  add_format_option(sub, format);
  sub->callback([&out] {
    const RobotModel robot = load_robot(robot_name, option_where("--robot"));
    std::vector<double> hs = heights;
    if (hs.empty()) hs = {0.40, 0.55, 0.60, 0.71, 0.80, 0.92};  // Zhang et al. 2024, Fig. 11 (a)-(f)
    const WorkspaceSummary s = summarize_workspace(robot, opt, hs);
    if (format == Format::Json) {
      nlohmann::json planes = nlohmann::json::array();
      for (const auto& p : s.planes) planes.push_back({{"height_m", p.height_m}, {"radius_m", p.radius_m}, {"points", p.points}});
      out.json({{"robot", robot.name}, {"samples", s.samples}, {"seed", opt.seed}, {"max_reach_m", s.max_reach_m},
                {"volume_m3", s.volume_m3}, {"sphere_volume_m3", s.sphere_volume_m3},
                {"link_length_sum_m", s.link_length_sum_m}, {"sli", s.sli}, {"sli_voxel", s.sli_voxel}, {"planes", planes}});
      return;
    }
    out.line(fmt::format("Workspace of {} ({} Monte Carlo samples, seed {})", robot.name, s.samples, opt.seed));
    Table table({"plane height (m)", "radius (m)", "points"});
    for (const auto& p : s.planes) table.row({fixed(p.height_m, 3), fixed(p.radius_m, 4), std::to_string(p.points)});
    out.text += table.str();
    out.line(fmt::format("max reach from shoulder   {:.4f} m", s.max_reach_m));
    out.line(fmt::format("volume (voxels)           {:.4f} m^3   sphere of max reach {:.4f} m^3", s.volume_m3, s.sphere_volume_m3));
    out.line(fmt::format("link length sum L         {:.4f} m", s.link_length_sum_m));
    out.line(fmt::format("SLI = L / cbrt(V)         {:.4f} (sphere V)   {:.4f} (voxel V)   [Ma et al. 2023, eq. 2]", s.sli, s.sli_voxel));
  });
}

}  // namespace pickopt::cli
