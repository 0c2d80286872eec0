// Condition of a point set, residuals and rotation helpers shared by the point-pair methods.
#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <cmath>

#include "pickopt/calibration/point_calibration.hpp"
#include "pickopt/core/errors.hpp"

namespace pickopt::calibration {

PointSetCondition analyse_point_set(const Eigen::Matrix3Xd& points) {
  PointSetCondition c;
  const auto n = points.cols();
  if (n == 0) return c;
  const Eigen::Vector3d mean = points.rowwise().mean();
  const Eigen::Matrix3Xd centred = points.colwise() - mean;
  const Eigen::Matrix3d scatter = centred * centred.transpose() / static_cast<double>(n);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(scatter);  // ascending eigenvalues
  for (int k = 0; k < 3; ++k) {
    c.spread_m[k] = std::sqrt(std::max(0.0, eig.eigenvalues()[2 - k]));
    c.axes.col(k) = eig.eigenvectors().col(2 - k);
  }
  c.linearity = c.spread_m[0] > 0 ? c.spread_m[1] / c.spread_m[0] : 0;
  c.planarity = c.spread_m[0] > 0 ? c.spread_m[2] / c.spread_m[0] : 0;
  return c;
}

std::string describe_direction(const Eigen::Vector3d& direction, const std::string& frame) {
  Eigen::Vector3d d = direction.normalized();
  Eigen::Index k = 0;
  d.cwiseAbs().maxCoeff(&k);
  if (d[k] < 0) d = -d;
  const char* axis[] = {"x", "y", "z"};
  return fmt::format("{} {} ({:.2f}, {:.2f}, {:.2f})", frame, axis[k], d.x(), d.y(), d.z());
}

PointSetCondition check_point_set(const PointPairs& pairs, std::vector<std::string>& warnings) {
  const PointSetCondition cam = analyse_point_set(pairs.camera);
  const PointSetCondition base = analyse_point_set(pairs.base);
  for (const auto* c : {&cam, &base}) {
    const bool is_cam = c == &cam;
    const std::string frame = is_cam ? "camera" : "base";
    const std::string key = is_cam ? "cx,cy,cz" : "bx,by,bz";
    if (!(c->spread_m[0] > 0))
      throw InputError({pairs.source, 0, key}, "all points identical", "the " + frame + " points coincide",
                       "at least 3 distinct, non-collinear points");
    if (c->linearity < kCollinearRatio)
      throw InputError({pairs.source, 0, key},
                       fmt::format("spread {:.3g} mm along {}, {:.3g} mm across", 1e3 * c->spread_m[0],
                                   describe_direction(c->axes.col(0), frame), 1e3 * c->spread_m[1]),
                       "the " + frame + " points are collinear: the rotation about the line " +
                           describe_direction(c->axes.col(0), frame) + " is undetermined",
                       "points spread in at least two directions (a plane), better a volume");
  }
  if (cam.linearity < kNearlyCollinearWarnRatio)
    warnings.push_back(fmt::format(
        "the camera points are nearly collinear: spread {:.3g} mm along {} against {:.3g} mm across; the rotation "
        "about that line is weakly determined; record points spread over a volume",
        1e3 * cam.spread_m[0], describe_direction(cam.axes.col(0), "camera"), 1e3 * cam.spread_m[1]));
  else if (cam.planarity < kCoplanarWarnRatio)
    warnings.push_back(fmt::format(
        "the camera points are nearly coplanar: spread {:.3g} mm along the weak axis {} against {:.3g} mm in the "
        "plane; rotations tilting that plane are weakly determined and affine-ls is ill-conditioned; record points "
        "at more depths",
        1e3 * cam.spread_m[2], describe_direction(cam.axes.col(2), "camera"), 1e3 * cam.spread_m[0]));
  return cam;
}

bool check_handedness(const PointPairs& pairs, std::vector<std::string>& warnings) {
  if (pairs.size() < 4) return false;  // three points always fit a rotation and its mirror alike
  const Eigen::Vector3d mc = pairs.camera.rowwise().mean(), mb = pairs.base.rowwise().mean();
  const Eigen::Matrix3Xd c = pairs.camera.colwise() - mc, b = pairs.base.colwise() - mb;
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(b * c.transpose(), Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Matrix3d U = svd.matrixU(), V = svd.matrixV();
  auto rms = [&](const Eigen::Matrix3d& R) { return std::sqrt((R * c - b).squaredNorm() / static_cast<double>(c.cols())); };
  // Kabsch: U V^T is the best orthogonal map; when it is a reflection, U diag(1, 1, -1) V^T is the best rotation
  const Eigen::Matrix3d best = U * V.transpose();
  if (best.determinant() > 0) return false;
  const Eigen::Matrix3d D = Eigen::Vector3d(1, 1, -1).asDiagonal();
  const double rigid = rms(U * D * V.transpose()), mirror = rms(best);
  if (!(rigid > 3 * mirror)) return false;
  warnings.push_back(fmt::format(
      "the point pairs are mirrored: a reflection fits them with RMS {:.3g} mm, the best rigid transform only "
      "{:.3g} mm; one camera axis is probably flipped (a left-handed camera frame or a sign error in cx, cy or cz)",
      1e3 * mirror, 1e3 * rigid));
  return true;
}

std::vector<double> pair_residuals(const PointPairs& pairs, const Eigen::Matrix3d& A, const Eigen::Vector3d& t) {
  std::vector<double> r(pairs.size());
  for (std::size_t i = 0; i < r.size(); ++i) {
    const auto c = static_cast<Eigen::Index>(i);
    r[i] = (A * pairs.camera.col(c) + t - pairs.base.col(c)).norm();
  }
  return r;
}

Eigen::Matrix3d project_to_rotation(const Eigen::Matrix3d& m) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0) d(2, 2) = -1;
  return svd.matrixU() * d * svd.matrixV().transpose();
}

double rotation_distance(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  // atan2(|sin|, cos) of the relative rotation: accurate near 0 where acos((tr - 1) / 2) is not.
  const Eigen::Matrix3d r = a.transpose() * b;
  const Eigen::Vector3d axis_sin(r(2, 1) - r(1, 2), r(0, 2) - r(2, 0), r(1, 0) - r(0, 1));
  return std::atan2(0.5 * axis_sin.norm(), 0.5 * (r.trace() - 1));
}

}  // namespace pickopt::calibration
