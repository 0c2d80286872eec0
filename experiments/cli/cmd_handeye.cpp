// pickopt handeye: pose-pair hand–eye calibration (AX = XB / AX = ZB), see calibration/handeye.hpp.
#include <fmt/format.h>

#include <algorithm>

#include "pickopt/calibration/handeye.hpp"
#include "pickopt/calibration/handeye_io.hpp"
#include "pickopt/core/errors.hpp"
#include "pickopt/core/options.hpp"
#include "pickopt/experiments/cli.hpp"

namespace pickopt::cli {
namespace {

using calibration::HandEyeSetup;

nlohmann::json rotation_row_major(const Eigen::Matrix3d& r) {
  nlohmann::json a = nlohmann::json::array();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) a.push_back(r(i, j));
  return a;
}

/// Unit quaternion [w, x, y, z] with w >= 0.
nlohmann::json quaternion_wxyz(const Eigen::Matrix3d& r) {
  Eigen::Quaterniond q(r);
  q.normalize();
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  return nlohmann::json::array({q.w(), q.x(), q.y(), q.z()});
}

nlohmann::json vec3(const Eigen::Vector3d& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); }

std::string x_meaning(HandEyeSetup s) {
  return s == HandEyeSetup::EyeToHand ? "camera pose in the robot base frame" : "camera pose in the flange frame";
}
std::string z_meaning(HandEyeSetup s) {
  return s == HandEyeSetup::EyeToHand ? "marker pose in the flange frame" : "marker pose in the robot base frame";
}

std::string methods_help() {
  std::string s = "Methods (--method) and their options (--set key=value):\n";
  for (const auto& m : calibration::handeye_methods()) {
    s += fmt::format("  {:<11} {}\n", m.name, m.summary);
    for (const auto& o : m.options)
      s += fmt::format("      {:<28} {} {} (default {}): {}\n", o.name, o.type, o.allowed, o.default_value, o.doc);
  }
  s += "Pipeline options for every method (--set key=value):\n";
  for (const auto& o : calibration::handeye_options_table().describe())
    s += fmt::format("      {:<28} {} {} (default {}): {}\n", o.name, o.type, o.allowed, o.default_value, o.doc);
  s += "Pose files: MoveIt pose_samples.json, OpenCV/camodocal YAML (T1_i, T2_i), or CSV (see calibration/handeye_io.hpp):\n"
       "  one row per pair: [t,]fx,fy,fz,fqx,fqy,fqz,fqw,mx,my,mz,mqx,mqy,mqz,mqw (flange in base, marker in camera)\n"
       "  or two streams --poses robot.csv --poses2 camera.csv, each [t,]x,y,z,qx,qy,qz,qw, paired by row order.\n";
  return s;
}

std::string fixed(double v, int digits) { return fmt::format("{:.{}f}", v, digits); }

}  // namespace

void add_handeye_command(CLI::App& app, Output& out) {
  auto* sub = app.add_subcommand("handeye", "hand-eye calibration from robot/marker pose pairs (AX=XB, AX=ZB)");
  static std::string poses, poses2, setup_text, method;
  static std::vector<std::string> sets;
  static Format format = Format::Table;
  sub->add_option("--poses", poses, "pose-pair file (.json MoveIt, .yml camodocal, .csv), or the robot stream CSV")->required();
  sub->add_option("--poses2", poses2, "camera stream CSV when --poses is the robot stream");
  sub->add_option("--setup", setup_text, "eye-in-hand (camera on the flange) or eye-to-hand (camera fixed)")->required();
  sub->add_option("--method", method, "tsai | park | daniilidis | shah | ceres")->required();
  sub->add_option("--set", sets, "method or pipeline option key=value (repeatable)");
  add_format_option(sub, format);
  sub->footer(methods_help());
  sub->callback([&out] {
    const HandEyeSetup setup = calibration::parse_handeye_setup(setup_text, {"command line", 0, "--setup"});
    Settings settings;
    for (const auto& s : sets) settings.push_back(parse_setting(s, {"command line", 0, "--set"}));
    const auto pairs = calibration::read_pose_pairs(poses, poses2, option_where("--poses2"));
    const auto r = calibration::calibrate_handeye(pairs, setup, method, settings, option_where("--method"));
    std::vector<int> inliers;
    for (bool b : r.inliers) inliers.push_back(b ? 1 : 0);
    const auto inlier_count = static_cast<std::size_t>(std::count(r.inliers.begin(), r.inliers.end(), true));
    if (format == Format::Json) {
      nlohmann::json opts = nlohmann::json::object();
      for (const auto& [k, v] : r.options) opts[k] = v;
      out.json({{"method", r.method},
                {"setup", calibration::to_string(setup)},
                {"X_is", x_meaning(setup)},
                {"R", rotation_row_major(r.X.linear())},
                {"t", vec3(r.X.translation())},
                {"quaternion", quaternion_wxyz(r.X.linear())},
                {"Z", {{"is", z_meaning(setup)},
                       {"R", rotation_row_major(r.Z.linear())},
                       {"t", vec3(r.Z.translation())},
                       {"quaternion", quaternion_wxyz(r.Z.linear())}}},
                {"rotation_spread_deg", r.rotation_spread_deg},
                {"translation_spread_m", r.translation_spread_m},
                {"inliers", inliers},
                {"pairs", pairs.size()},
                {"inlier_count", inlier_count},
                {"rotation_deviation_deg", r.rotation_deviation_deg},
                {"translation_deviation_m", r.translation_deviation_m},
                {"rotation_threshold_deg", r.rotation_threshold_deg},
                {"translation_threshold_m", r.translation_threshold_m},
                {"motions_used", r.motions_used},
                {"refits", r.refits},
                {"note", r.note},
                {"options", opts}});
      return;
    }
    out.line(fmt::format("hand-eye calibration, {} ({}), method {}: {} of {} pose pairs inliers{}", calibration::to_string(setup),
                         poses, r.method, inlier_count, pairs.size(),
                         r.motions_used ? fmt::format(", {} relative motions", r.motions_used) : std::string()));
    auto block = [&out](const std::string& title, const Eigen::Isometry3d& t) {
      out.line(title);
      const Eigen::Matrix4d m = t.matrix();
      for (int i = 0; i < 4; ++i)
        out.line(fmt::format("  {:>11.6f} {:>11.6f} {:>11.6f} {:>11.6f}", m(i, 0), m(i, 1), m(i, 2), m(i, 3)));
      const auto q = quaternion_wxyz(t.linear());
      out.line(fmt::format("  quaternion (w,x,y,z) = ({:.6f}, {:.6f}, {:.6f}, {:.6f})", q[0].get<double>(), q[1].get<double>(),
                           q[2].get<double>(), q[3].get<double>()));
    };
    block("X = " + x_meaning(setup) + " (metres):", r.X);
    block("Z = " + z_meaning(setup) + " (metres):", r.Z);
    out.line(fmt::format("spread of the implied Z over the inliers (RMS): rotation {:.4f} deg, translation {:.2f} mm",
                         r.rotation_spread_deg, 1e3 * r.translation_spread_m));
    out.line(fmt::format("outlier thresholds: rotation {:.3f} deg, translation {:.2f} mm; refits {}", r.rotation_threshold_deg,
                         1e3 * r.translation_threshold_m, r.refits));
    if (!r.note.empty()) out.line(r.note);
    Table table({"pair", "rotation dev (deg)", "translation dev (mm)", "inlier"});
    for (std::size_t i = 0; i < pairs.size(); ++i)
      table.row({std::to_string(i), fixed(r.rotation_deviation_deg[i], 3), fixed(1e3 * r.translation_deviation_m[i], 2),
                 r.inliers[i] ? "yes" : "NO"});
    out.text += table.str();
  });
}

}  // namespace pickopt::cli
