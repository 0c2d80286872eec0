// rigid-svd: closed-form least squares over rotations (Kabsch 1976 / Umeyama 1991, no scale).
#include <Eigen/Geometry>

#include "pickopt/calibration/point_methods.hpp"

namespace pickopt::calibration {

const OptionTable<RigidSvd::Options>& RigidSvd::Options::table() {
  static const OptionTable<Options> t;
  return t;
}

PointFit RigidSvd::fit(const PointPairs& pairs) const {
  // Eigen::umeyama: SVD of the cross-covariance, the sign of the last singular vector flipped when det < 0.
  const Eigen::Matrix4d T = Eigen::umeyama(pairs.camera, pairs.base, false);
  PointFit f;
  f.A = T.topLeftCorner<3, 3>();
  f.t = T.topRightCorner<3, 1>();
  f.termination = "closed form (SVD of the cross-covariance, det +1 enforced)";
  return f;
}

}  // namespace pickopt::calibration
