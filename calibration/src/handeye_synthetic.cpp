// Synthetic hand–eye pose pairs with known X and Z.
#include "pickopt/calibration/handeye_synthetic.hpp"

#include <cmath>

namespace pickopt::calibration {
namespace {

constexpr double kRadPerDeg = M_PI / 180.0;

Eigen::Vector3d normal3(Rng& rng) {
  const double x = rng.normal(), y = rng.normal(), z = rng.normal();
  return {x, y, z};
}

Eigen::Matrix3d exp_so3(const Eigen::Vector3d& w) {
  const double a = w.norm();
  if (a == 0) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(a, w / a).toRotationMatrix();
}

Eigen::Vector3d unit_vector(Rng& rng) {
  Eigen::Vector3d v = normal3(rng);
  while (v.norm() < 1e-12) v = normal3(rng);
  return v.normalized();
}

}  // namespace

Eigen::Matrix3d random_rotation(Rng& rng) {
  Eigen::Vector4d v;
  do {
    for (int k = 0; k < 4; ++k) v(k) = rng.normal();
  } while (v.norm() < 1e-12);
  v.normalize();
  return Eigen::Quaterniond(v(0), v(1), v(2), v(3)).toRotationMatrix();
}

std::vector<PosePair> make_synthetic_pose_pairs(const SyntheticHandEyeSpec& spec, Rng& rng) {
  std::vector<PosePair> out;
  for (std::size_t i = 0; i < spec.pairs; ++i) {
    Eigen::Isometry3d flange = Eigen::Isometry3d::Identity();
    // Tilt: a uniform axis and an angle uniform in [0, max_tilt], applied to the nominal orientation.
    const double tilt = rng.uniform(0.0, spec.max_tilt_deg) * kRadPerDeg;
    flange.linear() = spec.nominal_flange_rotation * Eigen::AngleAxisd(tilt, unit_vector(rng)).toRotationMatrix();
    for (int k = 0; k < 3; ++k) flange.translation()(k) = rng.uniform(spec.workspace_min(k), spec.workspace_max(k));
    Eigen::Isometry3d marker_in_camera =
        spec.setup == HandEyeSetup::EyeInHand ? (flange * spec.X).inverse() * spec.Z  // A X B = Z
                                              : spec.X.inverse() * flange * spec.Z;   // A Z = X B
    // Noise: right-multiplied small rotations and additive translations.
    marker_in_camera.linear() = marker_in_camera.linear() * exp_so3(spec.marker_rotation_noise_deg * kRadPerDeg * normal3(rng));
    marker_in_camera.translation() += spec.marker_translation_noise_m * normal3(rng);
    flange.linear() = flange.linear() * exp_so3(spec.flange_rotation_noise_deg * kRadPerDeg * normal3(rng));
    flange.translation() += spec.flange_translation_noise_m * normal3(rng);
    out.push_back({flange, marker_in_camera});
  }
  for (std::size_t k : spec.outliers) {
    if (k >= out.size()) continue;
    auto& m = out[k].marker_in_camera;
    m.linear() = m.linear() * Eigen::AngleAxisd(spec.outlier_rotation_deg * kRadPerDeg, unit_vector(rng)).toRotationMatrix();
    m.translation() += spec.outlier_translation_m * unit_vector(rng);
  }
  return out;
}

double rotation_error_rad(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return rotation_angle(a.linear().transpose() * b.linear());
}

double translation_error_m(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.translation() - b.translation()).norm();
}

}  // namespace pickopt::calibration
