// Ceres joint refinement of X and Z for A_i X = Z B_i on SE(3). All Ceres (autodiff) code of the hand–eye part
// lives in this one translation unit.
#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <cmath>
#include <fmt/format.h>

#include "pickopt/calibration/handeye_methods.hpp"

namespace pickopt::calibration {
namespace {

/// Residual of one pair: E = (Z B)^-1 (A X) should be the identity. 6-vector [rotation vector of E / sigma_r,
/// (t_(AX) - t_(ZB)) / sigma_t]. Parameters: q_X (Eigen x,y,z,w), t_X, q_Z, t_Z.
struct PairResidual {
  PairResidual(const Eigen::Isometry3d& A, const Eigen::Isometry3d& B, double inv_sigma_r, double inv_sigma_t)
      : qa(A.linear()), ta(A.translation()), qb(B.linear()), tb(B.translation()), wr(inv_sigma_r), wt(inv_sigma_t) {}

  template <class T>
  bool operator()(const T* qx_p, const T* tx_p, const T* qz_p, const T* tz_p, T* r) const {
    using Q = Eigen::Quaternion<T>;
    using V = Eigen::Matrix<T, 3, 1>;
    const Eigen::Map<const Q> qx(qx_p), qz(qz_p);
    const Eigen::Map<const V> tx(tx_p), tz(tz_p);
    const Q qA = qa.cast<T>(), qB = qb.cast<T>();
    const Q qp = qA * qx;                              // rotation of A X
    const V tp = qA * tx + ta.cast<T>();               // translation of A X
    const Q qq = qz * qB;                              // rotation of Z B
    const V tq = qz * tb.cast<T>() + tz;               // translation of Z B
    const Q qe = qq.conjugate() * qp;
    const T wxyz[4] = {qe.w(), qe.x(), qe.y(), qe.z()};
    T aa[3];
    ceres::QuaternionToAngleAxis(wxyz, aa);  // handles w < 0 (angle kept in [-pi, pi])
    for (int k = 0; k < 3; ++k) r[k] = T(wr) * aa[k];
    for (int k = 0; k < 3; ++k) r[3 + k] = T(wt) * (tp[k] - tq[k]);
    return true;
  }

  Eigen::Quaterniond qa;
  Eigen::Vector3d ta;
  Eigen::Quaterniond qb;
  Eigen::Vector3d tb;
  double wr, wt;
};

ceres::LossFunction* make_loss(const std::string& name, double scale) {
  if (name == "huber") return new ceres::HuberLoss(scale);
  if (name == "cauchy") return new ceres::CauchyLoss(scale);
  if (name == "soft-l1") return new ceres::SoftLOneLoss(scale);
  return nullptr;  // "none": plain least squares
}

}  // namespace

const OptionTable<CeresRefinement::Options>& CeresRefinement::Options::table() {
  using T = OptionTable<Options>;
  static const T t = [] {
    T tab;
    tab.choice("init", &Options::init, {"park", "shah"}, "starting point: park (Z by averaging) or shah")
        .choice("loss", &Options::loss, {"none", "huber", "cauchy", "soft-l1"}, "robust loss on each pair's residual")
        .real("loss_scale", &Options::loss_scale, T::open(0), T::closed(T::inf),
              "robust loss scale in units of the normalised residual (sigmas)")
        .real("sigma_rotation_deg", &Options::sigma_rotation_deg, T::open(0), T::closed(180),
              "expected rotation error of one pair (deg): weights rotation against translation")
        .real("sigma_translation_m", &Options::sigma_translation_m, T::open(0), T::closed(T::inf),
              "expected translation error of one pair (m)")
        .integer("max_iterations", &Options::max_iterations, 1, 100000, "Levenberg-Marquardt iterations at most");
    return tab;
  }();
  return t;
}

HandEyeEstimate CeresRefinement::estimate(const HandEyeProblem& problem, const std::vector<bool>& use) const {
  HandEyeEstimate start = options.init == "shah" ? Shah{}.estimate(problem, use) : ParkMartin{}.estimate(problem, use);

  Eigen::Quaterniond qx(start.X.linear()), qz(start.Z.linear());
  qx.normalize();
  qz.normalize();
  Eigen::Vector3d tx = start.X.translation(), tz = start.Z.translation();

  ceres::Problem cp;
  cp.AddParameterBlock(qx.coeffs().data(), 4, new ceres::EigenQuaternionManifold);
  cp.AddParameterBlock(qz.coeffs().data(), 4, new ceres::EigenQuaternionManifold);
  cp.AddParameterBlock(tx.data(), 3);
  cp.AddParameterBlock(tz.data(), 3);
  const double inv_sr = 1.0 / (options.sigma_rotation_deg * M_PI / 180.0);
  const double inv_st = 1.0 / options.sigma_translation_m;
  std::size_t used = 0;
  for (std::size_t i = 0; i < problem.size(); ++i) {
    if (!use[i]) continue;
    auto* cost = new ceres::AutoDiffCostFunction<PairResidual, 6, 4, 3, 4, 3>(
        new PairResidual(problem.A[i], problem.B[i], inv_sr, inv_st));
    cp.AddResidualBlock(cost, make_loss(options.loss, options.loss_scale), qx.coeffs().data(), tx.data(),
                        qz.coeffs().data(), tz.data());
    ++used;
  }
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = options.max_iterations;
  so.function_tolerance = 1e-14;
  so.gradient_tolerance = 1e-14;
  so.parameter_tolerance = 1e-14;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  so.num_threads = 1;
  ceres::Solver::Summary solver_summary;
  ceres::Solve(so, &cp, &solver_summary);
  if (!solver_summary.IsSolutionUsable())
    throw InfeasibleError("ceres: the refinement failed: " + solver_summary.message);

  HandEyeEstimate est;
  qx.normalize();
  qz.normalize();
  est.X.linear() = qx.toRotationMatrix();
  est.X.translation() = tx;
  est.Z.linear() = qz.toRotationMatrix();
  est.Z.translation() = tz;
  est.note = fmt::format("ceres {} after {} iterations over {} pairs, cost {:.6g} -> {:.6g} (from {})",
                         ceres::TerminationTypeToString(solver_summary.termination_type), solver_summary.iterations.size(), used,
                         solver_summary.initial_cost, solver_summary.final_cost, options.init);
  return est;
}

}  // namespace pickopt::calibration
