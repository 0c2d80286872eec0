// ceres: SE(3) refinement of p_base = R p_cam + t. ALL Ceres code of the point-pair methods lives in this one
// translation unit (autodiff templates compile slowly).
#include <ceres/autodiff_cost_function.h>
#include <ceres/covariance.h>
#include <ceres/loss_function.h>
#include <ceres/manifold.h>
#include <ceres/problem.h>
#include <ceres/solver.h>
#include <fmt/format.h>

#include <Eigen/Geometry>
#include <cmath>
#include <memory>

#include "pickopt/calibration/point_methods.hpp"
#include "pickopt/core/errors.hpp"

namespace pickopt::calibration {
namespace {

// Residual of one pair in the camera frame, e = Rᵀ(p_b − t) − p_c (same norm as R p_c + t − p_b), scaled per
// camera axis by w_k = σ_ref / σ_k so that depth-noisy z counts less; units stay metres (of the best axis).
struct PairResidual {
  PairResidual(const Eigen::Vector3d& camera, const Eigen::Vector3d& base, const Eigen::Vector3d& weight)
      : c(camera), b(base), w(weight) {}
  template <class T>
  bool operator()(const T* q_xyzw, const T* t, T* r) const {
    const Eigen::Map<const Eigen::Quaternion<T>> q(q_xyzw);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> tr(t);
    const Eigen::Matrix<T, 3, 1> e = q.conjugate() * (b.cast<T>() - tr) - c.cast<T>();
    for (int k = 0; k < 3; ++k) r[k] = e[k] * T(w[k]);
    return true;
  }
  Eigen::Vector3d c, b, w;
};

std::unique_ptr<ceres::LossFunction> make_loss(const std::string& name, double scale) {
  if (name == "huber") return std::make_unique<ceres::HuberLoss>(scale);
  if (name == "cauchy") return std::make_unique<ceres::CauchyLoss>(scale);
  if (name == "soft-l1") return std::make_unique<ceres::SoftLOneLoss>(scale);
  return nullptr;
}

}  // namespace

const OptionTable<CeresSe3::Options>& CeresSe3::Options::table() {
  using T = OptionTable<Options>;
  static const T t = T()
      .choice("loss", &Options::loss, {"none", "huber", "cauchy", "soft-l1"}, "robust loss on each pair's 3-D residual")
      .real("loss_scale_m", &Options::loss_scale_m, T::open(0), T::open(T::inf),
            "residual (m) where the robust loss starts to down-weight a pair")
      .real("sigma_x_m", &Options::sigma_x_m, T::closed(0), T::closed(1),
            "camera-frame noise sigma along x (m); all three 0 = isotropic, level estimated from the residuals")
      .real("sigma_y_m", &Options::sigma_y_m, T::closed(0), T::closed(1), "camera-frame noise sigma along y (m)")
      .real("sigma_z_m", &Options::sigma_z_m, T::closed(0), T::closed(1),
            "camera-frame noise sigma along z, the depth axis (m)")
      .boolean("covariance", &Options::covariance, "compute the 6x6 covariance with ceres::Covariance")
      .integer("max_iterations", &Options::max_iterations, 1, 10000, "Levenberg–Marquardt iterations");
  return t;
}

void CeresSe3::Options::validate() const {
  const Eigen::Vector3d sigma(sigma_x_m, sigma_y_m, sigma_z_m);
  if (sigma.maxCoeff() > 0 && !(sigma.minCoeff() > 0))
    throw InputError({"option", 0, "sigma_x_m,sigma_y_m,sigma_z_m"}, fmt::format("{}, {}, {}", sigma_x_m, sigma_y_m, sigma_z_m),
                     "per-axis noise needs all three sigmas", "all three > 0, or all three 0 (isotropic)");
}

PointFit CeresSe3::fit(const PointPairs& pairs) const {
  const Options& o = options;
  o.validate();  // `options` is a public member: it may have changed since construction
  const Eigen::Vector3d sigma(o.sigma_x_m, o.sigma_y_m, o.sigma_z_m);
  const bool noise_given = sigma.maxCoeff() > 0;
  const double sigma_ref = noise_given ? sigma.minCoeff() : 1.0;
  const Eigen::Vector3d weight = noise_given ? Eigen::Vector3d(sigma_ref / sigma.x(), sigma_ref / sigma.y(),
                                                               sigma_ref / sigma.z())
                                             : Eigen::Vector3d::Ones();

  // Start from the closed-form rigid solution (exact optimum when there is no loss and no weighting).
  const Eigen::Matrix4d T0 = Eigen::umeyama(pairs.camera, pairs.base, false);
  Eigen::Quaterniond q(Eigen::Matrix3d(T0.topLeftCorner<3, 3>()));
  q.normalize();
  double qv[4] = {q.x(), q.y(), q.z(), q.w()};
  double tv[3] = {T0(0, 3), T0(1, 3), T0(2, 3)};

  ceres::Problem::Options popt;
  popt.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  popt.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(popt);
  const std::unique_ptr<ceres::LossFunction> loss = make_loss(o.loss, o.loss_scale_m);
  ceres::EigenQuaternionManifold quaternion_manifold;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const auto c = static_cast<Eigen::Index>(i);
    auto* cost = new ceres::AutoDiffCostFunction<PairResidual, 3, 4, 3>(
        new PairResidual(pairs.camera.col(c), pairs.base.col(c), weight));
    problem.AddResidualBlock(cost, loss.get(), qv, tv);
  }
  problem.SetManifold(qv, &quaternion_manifold);

  ceres::Solver::Options sopt;
  sopt.linear_solver_type = ceres::DENSE_QR;
  sopt.max_num_iterations = o.max_iterations;
  sopt.function_tolerance = 1e-14;
  sopt.gradient_tolerance = 1e-16;
  sopt.parameter_tolerance = 1e-14;
  sopt.logging_type = ceres::SILENT;
  sopt.minimizer_progress_to_stdout = false;
  sopt.num_threads = 1;
  ceres::Solver::Summary report;
  ceres::Solve(sopt, &problem, &report);

  PointFit f;
  const Eigen::Quaterniond qs = Eigen::Quaterniond(qv[3], qv[0], qv[1], qv[2]).normalized();
  f.A = qs.toRotationMatrix();
  f.t = Eigen::Vector3d(tv[0], tv[1], tv[2]);
  f.converged = report.termination_type == ceres::CONVERGENCE;
  f.iterations = static_cast<int>(report.iterations.size());
  f.termination = std::string(ceres::TerminationTypeToString(report.termination_type)) + ": " + report.message;
  f.diagnostics["initial_cost"] = report.initial_cost;
  f.diagnostics["final_cost"] = report.final_cost;
  if (loss) {
    int downweighted = 0;
    for (std::size_t i = 0; i < pairs.size(); ++i) {
      const auto c = static_cast<Eigen::Index>(i);
      if ((f.A * pairs.camera.col(c) + f.t - pairs.base.col(c)).norm() > o.loss_scale_m) ++downweighted;
    }
    f.diagnostics["downweighted_pairs"] = downweighted;
  }
  if (!report.IsSolutionUsable())
    throw InfeasibleError("ceres: no usable solution: " + report.message);

  if (o.covariance) {
    ceres::Covariance::Options copt;
    copt.algorithm_type = ceres::DENSE_SVD;
    copt.num_threads = 1;
    ceres::Covariance covariance(copt);
    const std::vector<std::pair<const double*, const double*>> blocks{{qv, qv}, {qv, tv}, {tv, tv}};
    double tangent[36];
    if (covariance.Compute(blocks, &problem) && covariance.GetCovarianceMatrixInTangentSpace({qv, tv}, tangent)) {
      // Covariance of the whitened residuals is (JᵀJ)⁻¹; scale it by the noise variance: σ_ref² when the
      // noise is given, else the a-posteriori estimate 2·cost / (3n − 6).
      const double dof = std::max(1.0, 3.0 * static_cast<double>(pairs.size()) - 6.0);
      const double factor = noise_given ? sigma_ref * sigma_ref : 2.0 * report.final_cost / dof;
      // EigenQuaternionManifold: Plus(q, δ) = [cos|δ|, sin|δ| δ/|δ|] ⊗ q, a left rotation by ω = 2δ (base axes).
      Eigen::Matrix<double, 6, 6> J = Eigen::Matrix<double, 6, 6>::Identity();
      J.topLeftCorner<3, 3>() *= 2.0;
      const Eigen::Map<const Eigen::Matrix<double, 6, 6, Eigen::RowMajor>> ct(tangent);
      PoseCovariance pc;
      pc.matrix = factor * J * ct * J.transpose();
      pc.variance_factor = factor;
      for (int k = 0; k < 3; ++k) {
        pc.rotation_deg[k] = std::sqrt(std::max(0.0, pc.matrix(k, k))) * 180.0 / M_PI;
        pc.translation_mm[k] = std::sqrt(std::max(0.0, pc.matrix(3 + k, 3 + k))) * 1000.0;
      }
      pc.source = noise_given ? "ceres::Covariance (DENSE_SVD), scaled by the given noise sigmas"
                              : "ceres::Covariance (DENSE_SVD), scaled by the a-posteriori residual variance";
      f.covariance = pc;
    } else {
      f.warnings.push_back("ceres: covariance not computed (the Jacobian is rank deficient: degenerate point set)");
    }
  }
  return f;
}

}  // namespace pickopt::calibration
