#pragma once
// Synthetic hand–eye data with known X and Z (tests, benchmarks, Monte Carlo studies). Reproducible: every draw
// comes from the caller's pickopt::Rng with the mappings documented in core/rng.hpp.
#include <vector>

#include "pickopt/calibration/handeye.hpp"
#include "pickopt/core/rng.hpp"

namespace pickopt::calibration {

struct SyntheticHandEyeSpec {
  HandEyeSetup setup = HandEyeSetup::EyeToHand;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();  ///< the true X (meaning as in HandEyeResult)
  Eigen::Isometry3d Z = Eigen::Isometry3d::Identity();  ///< the true Z
  std::size_t pairs = 20;
  /// Flange orientations: a nominal rotation turned by a random rotation of angle up to this (deg); 180 = uniform-ish.
  double max_tilt_deg = 45.0;
  Eigen::Matrix3d nominal_flange_rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d workspace_min{0.3, -0.3, 0.2};  ///< flange positions uniform in this box (m)
  Eigen::Vector3d workspace_max{0.7, 0.3, 0.6};
  double marker_rotation_noise_deg = 0.0;   ///< per-axis normal rotation noise on marker_in_camera (deg)
  double marker_translation_noise_m = 0.0;  ///< per-axis normal translation noise on marker_in_camera (m)
  double flange_rotation_noise_deg = 0.0;   ///< per-axis normal rotation noise on flange_in_base (deg)
  double flange_translation_noise_m = 0.0;  ///< per-axis normal translation noise on flange_in_base (m)
  std::vector<std::size_t> outliers;        ///< pairs whose marker pose is turned by outlier_rotation_deg
  double outlier_rotation_deg = 20.0;
  double outlier_translation_m = 0.0;       ///< and shifted by this along a random direction
};

/// Exact pairs from X, Z and random flange poses, then the requested noise and outliers.
std::vector<PosePair> make_synthetic_pose_pairs(const SyntheticHandEyeSpec& spec, Rng& rng);

/// A rotation drawn uniformly on SO(3) (normalised 4-D normal vector as a quaternion).
Eigen::Matrix3d random_rotation(Rng& rng);

/// Rotation angle between two rotations (rad) and translation distance (m) between two poses.
double rotation_error_rad(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b);
double translation_error_m(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b);

}  // namespace pickopt::calibration
