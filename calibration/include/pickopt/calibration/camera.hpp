#pragma once
// Pinhole camera with Brown–Conrady distortion (the model RealSense and OpenCV use): pixel + depth ->
// camera-frame point and back. Depth is the z coordinate along the optical axis (RealSense depth images),
// not the range along the ray. Camera frame: x right, y down, z forward (optical frame), metres.
#include <Eigen/Core>
#include <string>

#include "pickopt/calibration/point_pairs.hpp"

namespace pickopt::calibration {

/// Brown–Conrady coefficients in OpenCV/RealSense order (k1, k2, p1, p2, k3); all zero = no distortion.
struct BrownConrady {
  double k1 = 0, k2 = 0, p1 = 0, p2 = 0, k3 = 0;
  bool is_zero() const { return k1 == 0 && k2 == 0 && p1 == 0 && p2 == 0 && k3 == 0; }
};

struct CameraIntrinsics {
  int width = 0, height = 0;           ///< image size in pixels
  double fx = 0, fy = 0, cx = 0, cy = 0;  ///< focal lengths and principal point in pixels
  BrownConrady distortion;
};

/// Forward distortion of normalised coordinates (x, y) = (X/Z, Y/Z):
/// r² = x² + y², radial 1 + k1 r² + k2 r⁴ + k3 r⁶, tangential 2 p1 x y + p2 (r² + 2x²) and p1 (r² + 2y²) + 2 p2 x y.
Eigen::Vector2d distort(const BrownConrady& d, const Eigen::Vector2d& undistorted);

/// Inverse distortion by Newton iteration on distort() (2x2 Jacobian), to |distort(x) - xd| < tolerance.
struct UndistortResult {
  Eigen::Vector2d point = Eigen::Vector2d::Zero();
  int iterations = 0;
  bool converged = false;
  double residual = 0;  ///< |distort(point) - distorted| at the end
};
UndistortResult undistort(const BrownConrady& d, const Eigen::Vector2d& distorted, double tolerance = 1e-14,
                          int max_iterations = 50);

/// Camera point -> pixel (u, v). Throws InfeasibleError when the point is not in front of the camera (z <= 0).
Eigen::Vector2d project(const CameraIntrinsics& k, const Eigen::Vector3d& camera_point);

/// Pixel (u, v) + depth (z, metres) -> camera point. Throws InfeasibleError when depth <= 0 or the inverse
/// distortion does not converge (a pixel beyond the fold of a strongly distorting model).
Eigen::Vector3d deproject(const CameraIntrinsics& k, const Eigen::Vector2d& pixel, double depth_m);

/// The rows of a user's file as camera points: cx,cy,cz rows as they are; u,v,depth rows deprojected with `k`.
/// A pixel outside the image (0 <= u <= width, 0 <= v <= height) or one deproject() refuses is an InputError at
/// the row's location (rows.source, its line, key "u,v" resp. "u,v,depth").
Eigen::Matrix3Xd camera_points(const CameraRows& rows, const CameraIntrinsics& k);

/// Check the numbers (sizes > 0, focal lengths > 0, all finite); throws InputError naming `source`.
void validate_intrinsics(const CameraIntrinsics& k, const std::string& source);

/// Intrinsics from YAML text: keys width, height, fx, fy, cx, cy (required) and distortion (optional list
/// of 4 or 5 numbers k1, k2, p1, p2[, k3]; k3 = 0 when 4). Unknown keys, missing keys, wrong types and
/// bad values throw InputError with file, line and key.
CameraIntrinsics intrinsics_from_yaml(const std::string& yaml_text, const std::string& source);
/// Read an intrinsics YAML file.
CameraIntrinsics load_intrinsics(const std::string& path);

}  // namespace pickopt::calibration
