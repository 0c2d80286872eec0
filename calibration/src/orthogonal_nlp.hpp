#pragma once
// The constrained NLP shared by the `ipopt` and `nlopt` methods (private to calibration/src):
//   min Σ‖A p_c + t − p_b‖²  s.t.  AᵀA = I (6 equalities on the upper triangle),  det A > 0.
// It is solved in centred coordinates, s = t + A c̄ − b̄, where it separates into
//   f(A, s) = w Σ‖A c̃ + s − b̃‖² = w (tr(A S Aᵀ) − 2 tr(Aᵀ M) + n sᵀs + Σ‖b̃‖²),  S = Σ c̃ c̃ᵀ, M = Σ b̃ c̃ᵀ,
// with w = 1 / tr S making the objective dimensionless. Variables x = (A row-major [9], s [3]).
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cmath>
#include <array>
#include <string>

#include "pickopt/calibration/point_calibration.hpp"
#include "pickopt/calibration/point_pairs.hpp"

namespace pickopt::calibration::detail {

struct OrthogonalNlp {
  Eigen::Matrix3d S, M;
  Eigen::Matrix3Xd cam, base;  // centred points
  Eigen::Vector3d cbar, bbar;
  double n = 0, w = 1;

  explicit OrthogonalNlp(const PointPairs& p) {
    cbar = p.camera.rowwise().mean();
    bbar = p.base.rowwise().mean();
    cam = p.camera.colwise() - cbar;
    base = p.base.colwise() - bbar;
    S = cam * cam.transpose();
    M = base * cam.transpose();
    n = static_cast<double>(p.camera.cols());
    w = S.trace() > 0 ? 1.0 / S.trace() : 1.0;
  }
  static constexpr int kVars = 12;
  static constexpr int kCons = 6;
  /// (i, j) column pairs of the constraints (AᵀA)_ij − δ_ij, i <= j.
  static constexpr std::array<std::array<int, 2>, 6> kPairs{{{0, 0}, {0, 1}, {0, 2}, {1, 1}, {1, 2}, {2, 2}}};

  static Eigen::Matrix3d A_of(const double* x) {
    Eigen::Matrix3d A;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) A(r, c) = x[3 * r + c];
    return A;
  }
  double value(const double* x) const {
    // Summed from the residuals, not the expanded trace form: near the optimum the O(1) terms of the trace form
    // cancel to the O(noise²) objective and would leave line searches only ~1e-12 of relative precision.
    const Eigen::Matrix3d A = A_of(x);
    const Eigen::Vector3d s(x[9], x[10], x[11]);
    return w * ((A * cam).colwise() + s - base).squaredNorm();
  }
  void gradient(const double* x, double* g) const {
    const Eigen::Matrix3d A = A_of(x);
    const Eigen::Matrix3d G = 2 * w * (A * S - M);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) g[3 * r + c] = G(r, c);
    for (int k = 0; k < 3; ++k) g[9 + k] = 2 * w * n * x[9 + k];
  }
  static void constraints(const double* x, double* g) {
    for (int k = 0; k < kCons; ++k) {
      const int i = kPairs[k][0], j = kPairs[k][1];
      double v = 0;
      for (int r = 0; r < 3; ++r) v += x[3 * r + i] * x[3 * r + j];
      g[k] = v - (i == j ? 1.0 : 0.0);
    }
  }
  /// Dense 6x12 row-major Jacobian of the constraints.
  static void constraint_jacobian(const double* x, double* jac) {
    for (int k = 0; k < kCons * kVars; ++k) jac[k] = 0;
    for (int k = 0; k < kCons; ++k) {
      const int i = kPairs[k][0], j = kPairs[k][1];
      for (int r = 0; r < 3; ++r) {
        jac[k * kVars + 3 * r + i] += x[3 * r + j];
        jac[k * kVars + 3 * r + j] += x[3 * r + i];
      }
    }
  }

  /// First-order optimality on AᵀA = I: the gradient G must be A Λ with Λ symmetric, so the skew part of AᵀG
  /// (and the gradient in s) vanish at a KKT point. Returns their norm (dimensionless, like the objective).
  double stationarity(const double* x) const {
    std::array<double, 12> g{};
    gradient(x, g.data());
    Eigen::Matrix3d G;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) G(r, c) = g[static_cast<std::size_t>(3 * r + c)];
    const Eigen::Matrix3d AtG = A_of(x).transpose() * G;
    return std::sqrt((0.5 * (AtG - AtG.transpose())).squaredNorm() + g[9] * g[9] + g[10] * g[10] + g[11] * g[11]);
  }
  /// Start point: the affine least-squares block projected to a rotation (or the identity), s = 0.
  std::array<double, 12> start(const std::string& kind) const {
    Eigen::Matrix3d A = Eigen::Matrix3d::Identity();
    if (kind == "affine" && S.determinant() > 1e-12 * std::pow(S.trace(), 3))
      A = project_to_rotation(S.ldlt().solve(M.transpose()).transpose());
    std::array<double, 12> x{};
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) x[static_cast<std::size_t>(3 * r + c)] = A(r, c);
    return x;
  }
  /// Back from centred variables: t = b̄ + s − A c̄.
  Eigen::Vector3d translation(const double* x) const {
    return bbar + Eigen::Vector3d(x[9], x[10], x[11]) - A_of(x) * cbar;
  }
};

}  // namespace pickopt::calibration::detail
