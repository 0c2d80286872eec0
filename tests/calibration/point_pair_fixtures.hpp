#pragma once
// Shared synthetic set-ups for the point-pair calibration tests (known camera pose, fixed seeds).
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "pickopt/calibration/point_calibration.hpp"
#include "pickopt/core/rng.hpp"

namespace pickopt::test {

/// A camera looking down and sideways at the workspace from 0.9 m up: a generic, non-axis-aligned rotation.
inline Eigen::Isometry3d camera_truth() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(2.3, Eigen::Vector3d(0.3, -0.8, 0.5).normalized()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(0.45, -0.2, 0.9);
  return T;
}

inline calibration::SyntheticPairs synthetic(std::uint64_t seed, double noise_m, std::size_t outliers = 0,
                                             std::size_t pairs = 20, double outlier_m = 0.05,
                                             Eigen::Vector3d noise_axes = Eigen::Vector3d::Ones()) {
  calibration::SyntheticPairsSpec spec;
  spec.camera_in_base = camera_truth();
  spec.pairs = pairs;
  spec.noise_sigma_m = noise_m * noise_axes;
  spec.outliers = outliers;
  spec.outlier_m = outlier_m;
  Rng rng(seed, 7);
  return calibration::make_synthetic_pairs(spec, rng);
}


/// Rotation error (deg) of a result against the truth, using its nearest rotation.
inline double rotation_error_deg(const calibration::PointCalibration& r) {
  return calibration::rotation_distance(r.rotation, camera_truth().linear()) * 180.0 / M_PI;
}
/// Error (m) of the mapped centroid of the camera points: what a picking target in the middle of the workspace sees.
inline double centroid_error_m(const calibration::PointCalibration& r, const calibration::PointPairs& pairs) {
  const Eigen::Vector3d c = pairs.camera.rowwise().mean();
  return ((r.R * c + r.t) - camera_truth() * c).norm();
}

inline calibration::CalibrationRequest request(const std::string& method, Settings settings = {},
                                               calibration::OutlierOptions outliers = {}, bool loo = false) {
  calibration::CalibrationRequest q;
  q.method = method;
  q.settings = std::move(settings);
  q.outliers = outliers;
  q.leave_one_out = loo;
  return q;
}

inline Setting set(const std::string& key, const std::string& value) { return {key, value, {"test", 0, key}}; }

inline double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

}  // namespace pickopt::test
