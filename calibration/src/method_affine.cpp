// affine-ls: Zhang et al. 2024 §3.3, eq. 24 — r11..r33 and a, b, c by ordinary least squares.
#include <fmt/format.h>

#include <Eigen/Cholesky>
#include <Eigen/SVD>

#include "pickopt/calibration/point_calibration.hpp"
#include "pickopt/calibration/point_methods.hpp"
#include "pickopt/core/errors.hpp"

namespace pickopt::calibration {

const OptionTable<AffineLs::Options>& AffineLs::Options::table() {
  static const OptionTable<Options> t;  // the paper's method has no tuning knobs
  return t;
}

PointFit AffineLs::fit(const PointPairs& pairs) const {
  if (pairs.size() < kMinPairs)
    throw InputError({pairs.source, 0, ""}, std::to_string(pairs.size()) + " pairs",
                     "affine-ls fits 12 parameters and needs at least 4 pairs", ">= 4 non-coplanar pairs");
  // With an intercept, OLS of eq. 24 separates: A = (Σ b̃ c̃ᵀ)(Σ c̃ c̃ᵀ)⁻¹, t = b̄ − A c̄ on centred points.
  const Eigen::Vector3d cbar = pairs.camera.rowwise().mean(), bbar = pairs.base.rowwise().mean();
  const Eigen::Matrix3Xd c = pairs.camera.colwise() - cbar;
  const Eigen::Matrix3Xd b = pairs.base.colwise() - bbar;
  const Eigen::Matrix3d scatter = c * c.transpose();
  const PointSetCondition cond = analyse_point_set(pairs.camera);
  if (cond.planarity < 1e-6)
    throw InfeasibleError(fmt::format("affine-ls cannot fit coplanar camera points: the 3x3 block is undetermined along "
                                      "the plane normal {} (spread {:.3g} mm vs {:.3g} mm in the plane); use rigid-svd "
                                      "or another rigid method, or record points at more depths",
                                      describe_direction(cond.axes.col(2), "camera"), 1e3 * cond.spread_m[2],
                                      1e3 * cond.spread_m[0]));
  PointFit f;
  f.A = scatter.ldlt().solve(c * b.transpose()).transpose();
  f.t = bbar - f.A * cbar;
  f.termination = "closed form (normal equations of eq. 24 on centred points)";
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(f.A);
  f.diagnostics["affine_orthogonality"] = (f.A.transpose() * f.A - Eigen::Matrix3d::Identity()).norm();
  f.diagnostics["affine_det"] = f.A.determinant();
  f.diagnostics["affine_scale_max"] = svd.singularValues()[0];
  f.diagnostics["affine_scale_min"] = svd.singularValues()[2];
  if (f.diagnostics["affine_orthogonality"] > 0.05)
    f.warnings.push_back(fmt::format("the affine 3x3 block is far from a rotation (|A^T A - I| = {:.3g}, scales "
                                     "{:.4f}..{:.4f}): noise or outliers are absorbed as scale and shear",
                                     f.diagnostics["affine_orthogonality"], svd.singularValues()[2],
                                     svd.singularValues()[0]));
  return f;
}

}  // namespace pickopt::calibration
