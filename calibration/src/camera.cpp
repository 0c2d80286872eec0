#include "pickopt/calibration/camera.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <Eigen/LU>
#include <cmath>
#include <set>

#include "pickopt/core/errors.hpp"
#include "pickopt/core/yaml_input.hpp"
#include "pickopt/core/text_io.hpp"
#include "pickopt/core/options.hpp"

namespace pickopt::calibration {
namespace {

// Jacobian of distort() at (x, y), from differentiating the Brown–Conrady polynomial term by term.
Eigen::Matrix2d distort_jacobian(const BrownConrady& d, const Eigen::Vector2d& p) {
  const double x = p.x(), y = p.y(), r2 = x * x + y * y;
  const double radial = 1 + r2 * (d.k1 + r2 * (d.k2 + r2 * d.k3));
  const double dradial = d.k1 + r2 * (2 * d.k2 + 3 * d.k3 * r2);  // d radial / d r²
  Eigen::Matrix2d j;
  j(0, 0) = radial + 2 * x * x * dradial + 2 * d.p1 * y + 6 * d.p2 * x;
  j(0, 1) = 2 * x * y * dradial + 2 * d.p1 * x + 2 * d.p2 * y;
  j(1, 0) = 2 * x * y * dradial + 2 * d.p1 * x + 2 * d.p2 * y;
  j(1, 1) = radial + 2 * y * y * dradial + 6 * d.p1 * y + 2 * d.p2 * x;
  return j;
}

}  // namespace

Eigen::Vector2d distort(const BrownConrady& d, const Eigen::Vector2d& p) {
  const double x = p.x(), y = p.y(), r2 = x * x + y * y;
  const double radial = 1 + r2 * (d.k1 + r2 * (d.k2 + r2 * d.k3));
  return {x * radial + 2 * d.p1 * x * y + d.p2 * (r2 + 2 * x * x),
          y * radial + d.p1 * (r2 + 2 * y * y) + 2 * d.p2 * x * y};
}

UndistortResult undistort(const BrownConrady& d, const Eigen::Vector2d& distorted, double tolerance, int max_iterations) {
  UndistortResult r;
  r.point = distorted;
  if (d.is_zero()) {
    r.converged = true;
    return r;
  }
  const double tol = tolerance * (1 + distorted.norm());
  for (r.iterations = 0; r.iterations <= max_iterations; ++r.iterations) {
    const Eigen::Vector2d f = distort(d, r.point) - distorted;
    r.residual = f.norm();
    if (r.residual <= tol) {
      // A root beyond the fold maps to the pixel as well, but it is not the point the camera saw: only the root
      // in the monotonic region, where the (symmetric) Jacobian is positive definite as near the centre, counts.
      const Eigen::Matrix2d j = distort_jacobian(d, r.point);
      r.converged = j(0, 0) > 0 && j.determinant() > 0;
      return r;
    }
    if (r.iterations == max_iterations) break;
    const Eigen::Matrix2d j = distort_jacobian(d, r.point);
    // A vanishing Jacobian determinant is the fold of the distortion polynomial: no unique inverse there.
    if (!(std::abs(j.determinant()) > 1e-12)) break;
    r.point -= j.inverse() * f;
    if (!r.point.allFinite()) break;
  }
  r.converged = false;
  return r;
}

Eigen::Vector2d project(const CameraIntrinsics& k, const Eigen::Vector3d& p) {
  if (!(p.z() > 0))
    throw InfeasibleError(fmt::format("point ({:.6g}, {:.6g}, {:.6g}) m is not in front of the camera (z must be > 0)",
                                      p.x(), p.y(), p.z()));
  const Eigen::Vector2d xd = distort(k.distortion, Eigen::Vector2d(p.x() / p.z(), p.y() / p.z()));
  return {k.fx * xd.x() + k.cx, k.fy * xd.y() + k.cy};
}

Eigen::Vector3d deproject(const CameraIntrinsics& k, const Eigen::Vector2d& pixel, double depth_m) {
  if (!(depth_m > 0) || !std::isfinite(depth_m))
    throw InfeasibleError(fmt::format("depth {:.6g} m at pixel ({:.6g}, {:.6g}) is not a valid depth (must be > 0)",
                                      depth_m, pixel.x(), pixel.y()));
  const Eigen::Vector2d xd((pixel.x() - k.cx) / k.fx, (pixel.y() - k.cy) / k.fy);
  const UndistortResult u = undistort(k.distortion, xd);
  if (!u.converged)
    throw InfeasibleError(fmt::format("inverse distortion did not converge at pixel ({:.6g}, {:.6g}) after {} Newton "
                                      "steps (residual {:.3g}): the pixel lies beyond the fold of the distortion model",
                                      pixel.x(), pixel.y(), u.iterations, u.residual));
  return {u.point.x() * depth_m, u.point.y() * depth_m, depth_m};
}

Eigen::Matrix3Xd camera_points(const CameraRows& rows, const CameraIntrinsics& k) {
  if (rows.kind != CameraRows::Kind::PixelDepth) return rows.values;
  Eigen::Matrix3Xd camera(3, rows.values.cols());
  for (Eigen::Index i = 0; i < rows.values.cols(); ++i) {
    const auto r = static_cast<std::size_t>(i);
    const int line = r < rows.lines.size() ? rows.lines[r] : 0;
    const double u = rows.values(0, i), v = rows.values(1, i), depth = rows.values(2, i);
    if (u < 0 || u > k.width || v < 0 || v > k.height)
      throw InputError({rows.source, line, "u,v"}, fmt::format("({}, {})", u, v), "pixel outside the image",
                       fmt::format("0 <= u <= {}, 0 <= v <= {}", k.width, k.height));
    try {
      camera.col(i) = deproject(k, {u, v}, depth);
    } catch (const InfeasibleError& e) {
      throw InputError({rows.source, line, "u,v,depth"}, fmt::format("({}, {}, {})", u, v, depth), e.what());
    }
  }
  return camera;
}

void validate_intrinsics(const CameraIntrinsics& k, const std::string& source) {
  auto positive = [&](double v, const char* key) {
    if (!(v > 0) || !std::isfinite(v)) throw InputError({source, 0, key}, format_number(v), "must be positive and finite", "> 0");
  };
  if (k.width <= 0) throw InputError({source, 0, "width"}, std::to_string(k.width), "image width must be positive", "> 0 pixels");
  if (k.height <= 0) throw InputError({source, 0, "height"}, std::to_string(k.height), "image height must be positive", "> 0 pixels");
  positive(k.fx, "fx");
  positive(k.fy, "fy");
  for (auto [v, key] : {std::pair{k.cx, "cx"}, std::pair{k.cy, "cy"}, std::pair{k.distortion.k1, "distortion"},
                        std::pair{k.distortion.k2, "distortion"}, std::pair{k.distortion.p1, "distortion"},
                        std::pair{k.distortion.p2, "distortion"}, std::pair{k.distortion.k3, "distortion"}})
    if (!std::isfinite(v)) throw InputError({source, 0, key}, format_number(v), "not finite", "a finite number");
}

CameraIntrinsics intrinsics_from_yaml(const std::string& yaml_text, const std::string& source) {
  const YAML::Node root = load_yaml(yaml_text, source);
  const std::string allowed_keys = "width, height, fx, fy, cx, cy, distortion";
  if (!root.IsMap()) throw InputError({source, 1, ""}, "", "camera intrinsics must be a YAML mapping", allowed_keys);
  auto where = [&](const YAML::Node& n, const std::string& key) {
    return InputError::Where{source, n.Mark().line + 1, key};
  };
  const std::set<std::string> known{"width", "height", "fx", "fy", "cx", "cy", "distortion"};
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    if (!known.count(key)) throw InputError(where(kv.first, key), key, "unknown key in camera intrinsics", allowed_keys);
  }
  auto scalar_text = [&](const char* key) {
    const YAML::Node n = root[key];
    if (!n) throw InputError({source, 0, key}, "", "missing key", "width, height, fx, fy, cx, cy are required");
    if (!n.IsScalar()) throw InputError(where(n, key), "", "expected a number", "a finite number");
    return std::pair{n.as<std::string>(), where(n, key)};
  };
  auto number = [&](const char* key) {
    const auto [text, w] = scalar_text(key);
    return parse_finite_double(text, w);
  };
  auto focal = [&](const char* key) {
    const auto [text, w] = scalar_text(key);
    const double v = parse_finite_double(text, w);
    if (!(v > 0)) throw InputError(w, text, "focal length must be positive", "> 0 pixels");
    return v;
  };
  auto pixels = [&](const char* key) {
    const auto [text, w] = scalar_text(key);
    const double v = parse_finite_double(text, w);
    if (v != std::floor(v) || v < 1 || v > 1e6) throw InputError(w, text, "image size must be a positive whole number", "1 .. 1000000 pixels");
    return static_cast<int>(v);
  };
  CameraIntrinsics k;
  k.width = pixels("width");
  k.height = pixels("height");
  k.fx = focal("fx");
  k.fy = focal("fy");
  k.cx = number("cx");
  k.cy = number("cy");
  if (const YAML::Node d = root["distortion"]) {
    if (!d.IsSequence() || (d.size() != 4 && d.size() != 5))
      throw InputError(where(d, "distortion"), d.IsSequence() ? std::to_string(d.size()) + " values" : "not a list",
                       "distortion must be a list of Brown–Conrady coefficients", "[k1, k2, p1, p2] or [k1, k2, p1, p2, k3]");
    double c[5] = {0, 0, 0, 0, 0};
    for (std::size_t i = 0; i < d.size(); ++i) {
      if (!d[i].IsScalar()) throw InputError(where(d[i], "distortion"), "", "expected a number", "a finite number");
      c[i] = parse_finite_double(d[i].as<std::string>(), where(d[i], "distortion"));
    }
    k.distortion = {c[0], c[1], c[2], c[3], c[4]};
  }
  validate_intrinsics(k, source);
  return k;
}

CameraIntrinsics load_intrinsics(const std::string& path) {
  return intrinsics_from_yaml(read_text_file(path, "camera intrinsics file", "a readable YAML file", ""), path);
}

}  // namespace pickopt::calibration
