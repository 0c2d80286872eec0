// pickopt calibrate | transform: point-pair eye-to-hand calibration (Zhang et al. 2024 §3.3) and applying it.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "pickopt/calibration/camera.hpp"
#include "pickopt/calibration/point_calibration.hpp"
#include "pickopt/calibration/point_pairs.hpp"
#include "pickopt/calibration/transform_file.hpp"
#include "pickopt/core/errors.hpp"
#include "pickopt/core/file_output.hpp"
#include "pickopt/experiments/cli.hpp"

namespace pickopt::cli {
namespace {

using namespace pickopt::calibration;

nlohmann::json row_major(const Eigen::Matrix3d& m) {
  nlohmann::json a = nlohmann::json::array();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) a.push_back(m(r, c));
  return a;
}
nlohmann::json vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
nlohmann::json finite_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }
std::string mm(double metres) { return std::isfinite(metres) ? fmt::format("{:.3f}", 1e3 * metres) : "-"; }

/// "huber:0.01" -> loss=huber, loss_scale_m=0.01 (ceres only).
Settings loss_settings(const std::string& text, const std::string& method) {
  const InputError::Where where{"command line", 0, "--loss"};
  if (method != "ceres")
    throw InputError(where, text, "--loss applies to the ceres method only (method is '" + method + "')",
                     "--method ceres --loss huber:0.01, or --ransac / --trim for the other methods");
  const auto colon = text.find(':');
  Settings s{{"loss", text.substr(0, colon), where}};
  if (colon != std::string::npos) s.push_back({"loss_scale_m", text.substr(colon + 1), where});
  return s;
}

StaticTransform to_static_transform(const PointCalibration& r, const std::string& parent, const std::string& child,
                                    const std::string& source) {
  StaticTransform tf;
  tf.parent_frame = parent;
  tf.child_frame = child;
  tf.translation = r.t;
  tf.rotation = r.quaternion;
  if (r.method == "affine-ls") tf.affine = r.R;  // the rotation above is then only its nearest rotation
  tf.info["method"] = r.method;
  tf.info["pairs_file"] = source;
  tf.info["pairs"] = std::to_string(r.residuals_m.size());
  tf.info["inliers"] = std::to_string(r.inlier_count);
  tf.info["rms_m"] = fmt::format("{:.6g}", r.rms_m);
  tf.info["max_m"] = fmt::format("{:.6g}", r.max_m);
  if (std::isfinite(r.loo_rms_m)) tf.info["loo_rms_m"] = fmt::format("{:.6g}", r.loo_rms_m);
  if (r.covariance) {
    const auto& c = *r.covariance;
    tf.info["rotation_sigma_deg"] = fmt::format("{:.4g} {:.4g} {:.4g}", c.rotation_deg.x(), c.rotation_deg.y(), c.rotation_deg.z());
    tf.info["translation_sigma_mm"] =
        fmt::format("{:.4g} {:.4g} {:.4g}", c.translation_mm.x(), c.translation_mm.y(), c.translation_mm.z());
  }
  return tf;
}

nlohmann::json calibration_json(const PointCalibration& r, const PointPairs& pairs) {
  nlohmann::json j{{"method", r.method},
                   {"R", row_major(r.R)},
                   {"t", vec(r.t)},
                   {"quaternion", {r.quaternion.w(), r.quaternion.x(), r.quaternion.y(), r.quaternion.z()}},
                   {"rms_m", r.rms_m},
                   {"max_m", r.max_m},
                   {"residuals_m", r.residuals_m},
                   {"inliers", r.inliers},
                   {"loo_rms_m", finite_or_null(r.loo_rms_m)},
                   {"pairs", pairs.size()},
                   {"inlier_count", r.inlier_count},
                   {"lines", pairs.lines},
                   {"termination", r.termination},
                   {"converged", r.converged},
                   {"iterations", r.iterations},
                   {"options", r.options},
                   {"diagnostics", r.diagnostics},
                   {"ransac_iterations", r.ransac_iterations},
                   {"trim_rounds", r.trim_rounds},
                   {"runtime_s", r.runtime_s},
                   {"warnings", r.warnings}};
  nlohmann::json loo = nlohmann::json::array();
  for (double e : r.loo_errors_m) loo.push_back(finite_or_null(e));
  j["loo_errors_m"] = loo;
  if (r.method == "affine-ls") j["nearest_rotation"] = row_major(r.rotation);
  j["condition"] = {{"spread_m", vec(r.condition.spread_m)},
                    {"linearity", r.condition.linearity},
                    {"planarity", r.condition.planarity},
                    {"weak_axis", describe_direction(r.condition.axes.col(2), "camera")}};
  if (r.covariance) {
    const auto& c = *r.covariance;
    nlohmann::json m = nlohmann::json::array();
    for (int a = 0; a < 6; ++a)
      for (int b = 0; b < 6; ++b) m.push_back(c.matrix(a, b));
    j["covariance"] = {{"rotation_deg", vec(c.rotation_deg)},
                       {"translation_mm", vec(c.translation_mm)},
                       {"matrix", m},
                       {"order", "rx, ry, rz (rad, small left rotation about the base axes), tx, ty, tz (m)"},
                       {"variance_factor", c.variance_factor},
                       {"source", c.source}};
  }
  return j;
}

void calibration_table(Output& out, const PointCalibration& r, const PointPairs& pairs) {
  out.line(fmt::format("{}: camera pose in the base frame from {} pairs ({} inliers) of {}", r.method, pairs.size(),
                       r.inlier_count, pairs.source));
  out.line(r.method == "affine-ls" ? "A (raw affine 3x3 block, Zhang et al. 2024 eq. 24):" : "R:");
  for (int k = 0; k < 3; ++k) out.line(fmt::format("  {:>11.7f} {:>11.7f} {:>11.7f}", r.R(k, 0), r.R(k, 1), r.R(k, 2)));
  out.line(fmt::format("t (m): {:.6f} {:.6f} {:.6f}", r.t.x(), r.t.y(), r.t.z()));
  out.line(fmt::format("quaternion w x y z: {:.8f} {:.8f} {:.8f} {:.8f}{}", r.quaternion.w(), r.quaternion.x(),
                       r.quaternion.y(), r.quaternion.z(), r.method == "affine-ls" ? " (of the nearest rotation)" : ""));
  out.line(fmt::format("rms {} mm   max {} mm   leave-one-out rms {} mm", mm(r.rms_m), mm(r.max_m), mm(r.loo_rms_m)));
  if (r.covariance)
    out.line(fmt::format("1-sigma: rotation {:.4f} {:.4f} {:.4f} deg (base x y z), translation {:.3f} {:.3f} {:.3f} mm",
                         r.covariance->rotation_deg.x(), r.covariance->rotation_deg.y(), r.covariance->rotation_deg.z(),
                         r.covariance->translation_mm.x(), r.covariance->translation_mm.y(),
                         r.covariance->translation_mm.z()));
  for (const auto& [k, v] : r.diagnostics) out.line(fmt::format("{}: {:.6g}", k, v));
  out.line("termination: " + r.termination);
  Table table({"pair", "line", "residual (mm)", "leave-one-out (mm)", "inlier"});
  for (std::size_t i = 0; i < pairs.size(); ++i)
    table.row({std::to_string(i + 1), i < pairs.lines.size() ? std::to_string(pairs.lines[i]) : "-", mm(r.residuals_m[i]),
               mm(r.loo_errors_m[i]), r.inliers[i] ? "yes" : "NO"});
  out.text += table.str();
}

void methods_listing(Output& out, Format format) {
  const auto methods = point_methods();
  if (format == Format::Json) {
    nlohmann::json a = nlohmann::json::array();
    for (const auto& m : methods) {
      nlohmann::json opts = nlohmann::json::array();
      for (const auto& o : m.options)
        opts.push_back({{"name", o.name}, {"type", o.type}, {"default", o.default_value}, {"allowed", o.allowed}, {"doc", o.doc}});
      a.push_back({{"name", m.name}, {"summary", m.summary}, {"min_pairs", m.min_pairs}, {"options", opts}});
    }
    out.json({{"methods", a}});
    return;
  }
  for (const auto& m : methods) {
    out.line(fmt::format("{:<10} {} (at least {} pairs)", m.name, m.summary, m.min_pairs));
    for (const auto& o : m.options)
      out.line(fmt::format("    {:<16} {:<8} default {:<8} {:<26} {}", o.name, o.type, o.default_value, o.allowed, o.doc));
  }
}

}  // namespace

void add_calibrate_command(CLI::App& app, Output& out) {
  auto* sub = app.add_subcommand(
      "calibrate", "eye-to-hand calibration from point pairs, p_base = R p_cam + t (Zhang et al. 2024 §3.3)");
  static std::string pairs_file, method = "rigid-svd", loss, units = "m", out_file;
  static std::string parent = "base_link", child = "camera_link";
  static std::vector<std::string> sets;
  static OutlierOptions outliers;
  static bool no_loo = false, list = false;
  static Format format = Format::Table;
  sub->add_option("--pairs", pairs_file, "CSV of point pairs: header cx,cy,cz,bx,by,bz, or six columns in that order");
  sub->add_option("--method", method, "affine-ls, rigid-svd, ceres, ipopt, nlopt (see --list-methods)")->capture_default_str();
  sub->add_option("--loss", loss, "ceres robust loss NAME[:SCALE_M]: none, huber, cauchy, soft-l1 (e.g. huber:0.01)");
  add_positive_real_option(sub, "--ransac", outliers.ransac_threshold_m,
                           "RANSAC inlier threshold in metres (minimal 3-point samples, refit)");
  add_integer_option(sub, "--ransac-iterations", outliers.ransac_max_iterations, 1, 10'000'000,
                     "RANSAC sample limit (adaptive stop before)");
  add_positive_real_option(sub, "--trim", outliers.trim_k, "iterative trimming: drop pairs above median + K * 1.4826 * MAD");
  sub->add_option("--units", units, "unit of all six CSV columns: m or mm")->capture_default_str();
  sub->add_option("--set", sets, "method option key=value (repeatable; see --list-methods)");
  add_seed_option(sub, "--seed", outliers.seed, "RANSAC seed");
  sub->add_option("--parent-frame", parent, "parent (robot base) frame name for --format yaml / --out")->capture_default_str();
  sub->add_option("--child-frame", child, "child (camera) frame name for --format yaml / --out")->capture_default_str();
  add_output_option(sub, "--out", out_file, "write the calibration file (ROS-style YAML) atomically");
  sub->add_flag("--no-loo", no_loo, "skip the leave-one-out refits");
  sub->add_flag("--list-methods", list, "list the methods and their options, then exit");
  add_format_option(sub, format, true);
  sub->callback([&out] {
    if (list) {
      methods_listing(out, format);
      return;
    }
    if (pairs_file.empty())
      throw InputError({"command line", 0, "--pairs"}, "", "missing point-pair file", "--pairs FILE.csv");
    const LengthUnit unit = parse_length_unit(units, option_where("--units"));
    CalibrationRequest req;
    req.method = method;
    if (!loss.empty()) req.settings = loss_settings(loss, method);
    for (const auto& s : sets) req.settings.push_back(parse_setting(s, {"command line", 0, "--set"}));
    req.outliers = outliers;
    req.leave_one_out = !no_loo;
    // unknown method/options fail before the file is read
    make_point_method(req.method, req.settings, option_where("--method"));
    const PointPairs pairs = read_point_pairs(pairs_file, unit, option_where("--units"));
    for (const auto& w : pairs.warnings) out.warn(w);  // now: they explain a calibration that then fails
    const PointCalibration r = calibrate_points(pairs, req);
    for (const auto& w : r.warnings)  // the result repeats the reader's warnings
      if (std::find(pairs.warnings.begin(), pairs.warnings.end(), w) == pairs.warnings.end()) out.warn(w);
    const std::string yaml = static_transform_yaml(to_static_transform(r, parent, child, pairs_file));
    if (!out_file.empty()) write_file_atomically(out_file, yaml, option_where("--out"));
    if (format == Format::Json) out.json(calibration_json(r, pairs));
    else if (format == Format::Yaml) out.text += yaml;
    else calibration_table(out, r, pairs);
  });
}

void add_transform_command(CLI::App& app, Output& out) {
  auto* sub = app.add_subcommand(
      "transform", "map camera points or pixel+depth rows to the robot base frame (CSV cx,cy,cz,bx,by,bz, or json)");
  static std::string calibration_file, points_file, intrinsics_file, units = "m", out_file;
  static bool pixel_depth = false;
  static Format format = Format::Table;
  sub->add_option("--calibration", calibration_file, "calibration YAML written by pickopt calibrate")->required();
  sub->add_option("--points", points_file, "CSV with header cx,cy,cz or u,v,depth (headerless: cx,cy,cz)")->required();
  sub->add_option("--intrinsics", intrinsics_file, "camera intrinsics YAML (needed for u,v,depth rows)");
  sub->add_option("--units", units, "unit of cx,cy,cz and depth: m or mm (output is always metres)")->capture_default_str();
  sub->add_flag("--pixel-depth", pixel_depth, "read a headerless 3-column file as u,v,depth");
  add_output_option(sub, "--out", out_file, "write the output (CSV, or JSON with --format json) atomically to a file");
  add_format_option(sub, format);
  sub->callback([&out] {
    const LengthUnit unit = parse_length_unit(units, option_where("--units"));
    const StaticTransform tf = load_static_transform(calibration_file);
    const CameraRows rows =
        read_camera_rows(points_file, unit, pixel_depth ? CameraRows::Kind::PixelDepth : CameraRows::Kind::CameraPoint);
    if (rows.kind == CameraRows::Kind::PixelDepth && intrinsics_file.empty())
      throw InputError({points_file, 0, "u,v,depth"}, "", "pixel + depth rows need the camera intrinsics",
                       "--intrinsics FILE.yaml");
    const Eigen::Matrix3Xd camera =
        rows.kind == CameraRows::Kind::PixelDepth ? camera_points(rows, load_intrinsics(intrinsics_file)) : rows.values;
    Eigen::Matrix3Xd base(3, camera.cols());
    for (Eigen::Index i = 0; i < camera.cols(); ++i) base.col(i) = tf.apply(camera.col(i));
    std::string text;
    if (format == Format::Json) {
      nlohmann::json cam = nlohmann::json::array(), b = nlohmann::json::array();
      for (Eigen::Index i = 0; i < camera.cols(); ++i) {
        cam.push_back(vec(camera.col(i)));
        b.push_back(vec(base.col(i)));
      }
      nlohmann::json j{{"parent_frame", tf.parent_frame}, {"child_frame", tf.child_frame},
                       {"rows", rows.kind == CameraRows::Kind::PixelDepth ? "u,v,depth" : "cx,cy,cz"},
                       {"lines", rows.lines}, {"camera_m", cam}, {"base_m", b}};
      text = j.dump(2) + "\n";
    } else {
      // CSV in the point-pair layout, so the output can be read back by `pickopt calibrate`.
      text = "cx,cy,cz,bx,by,bz\n";
      for (Eigen::Index i = 0; i < camera.cols(); ++i)
        text += fmt::format("{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g}\n", camera(0, i), camera(1, i), camera(2, i),
                            base(0, i), base(1, i), base(2, i));
    }
    if (!out_file.empty()) write_file_atomically(out_file, text, option_where("--out"));
    else out.text += text;
  });
}

}  // namespace pickopt::cli
