// Closed-form hand–eye methods: Tsai–Lenz, Park–Martin, Daniilidis (AX = XB) and Shah (AX = ZB).
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <array>
#include <cmath>
#include <fmt/format.h>

#include "pickopt/calibration/handeye_methods.hpp"

namespace pickopt::calibration {
namespace {

constexpr double kPi = M_PI;

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return s;
}

/// Unit quaternion of a rotation with w >= 0, i.e. the representative with rotation angle in [0, pi].
Eigen::Quaterniond positive_quaternion(const Eigen::Matrix3d& r) {
  Eigen::Quaterniond q(r);
  q.normalize();
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  return q;
}

/// Rotation log as angle * axis, angle in [0, pi].
Eigen::Vector3d rotation_log(const Eigen::Matrix3d& r) {
  const Eigen::AngleAxisd aa(positive_quaternion(r));
  return aa.angle() * aa.axis();
}

template <class Opt>
void add_motion_options(OptionTable<Opt>& t) {
  using T = OptionTable<Opt>;
  t.choice("motions", &Opt::motions, {"all", "consecutive", "first"},
           "relative motions from all pairs i<j of samples, consecutive samples, or each sample against the first")
      .real("min_rotation_deg", &Opt::min_rotation_deg, T::closed(0), T::open(180),
            "drop motions whose robot or camera rotation is below this (deg)")
      .real("max_rotation_deg", &Opt::max_rotation_deg, T::open(0), T::closed(180),
            "drop motions whose rotation is above this: near 180 deg the axis sign is undetermined (deg)");
}


/// One Tsai–Lenz rotation solve in the frame re-centred by C: returns C * X~ and the angle of X~.
struct TsaiSolve {
  Eigen::Matrix3d R;
  double centred_angle = 0;
  bool well_conditioned = false;
};

TsaiSolve tsai_rotation(const std::vector<RelativeMotion>& motions, const Eigen::Matrix3d& C) {
  Eigen::MatrixXd M(3 * motions.size(), 3);
  Eigen::VectorXd rhs(3 * motions.size());
  for (std::size_t k = 0; k < motions.size(); ++k) {
    // Modified Rodrigues vector P = 2 sin(theta/2) n = 2 * vec(q) with w >= 0 (Tsai & Lenz 1989).
    const Eigen::Vector3d pa = C.transpose() * (2.0 * positive_quaternion(motions[k].A.linear()).vec());
    const Eigen::Vector3d pb = 2.0 * positive_quaternion(motions[k].B.linear()).vec();
    const auto r = static_cast<Eigen::Index>(3 * k);
    M.block<3, 3>(r, 0) = skew(pa + pb);  // skew(P_A + P_B) P' = P_B - P_A
    rhs.segment<3>(r) = pb - pa;
  }
  const Eigen::BDCSVD<Eigen::MatrixXd> svd(M, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const auto& s = svd.singularValues();
  TsaiSolve out;
  out.well_conditioned = s(2) > 1e-8 * s(0);
  const Eigen::Vector3d g = svd.solve(rhs);  // Gibbs vector tan(theta/2) n of X~
  const double gn = g.norm();
  Eigen::Matrix3d Rt = Eigen::Matrix3d::Identity();
  if (gn > 0) Rt = Eigen::AngleAxisd(2.0 * std::atan(gn), g / gn).toRotationMatrix();
  out.centred_angle = 2.0 * std::atan(gn);
  out.R = C * Rt;
  return out;
}

}  // namespace

void MotionOptions::validate() const {
  if (min_rotation_deg >= max_rotation_deg)
    throw InputError({"option", 0, "min_rotation_deg"}, fmt::format("{} >= {}", min_rotation_deg, max_rotation_deg),
                     "min_rotation_deg must be below max_rotation_deg", "min_rotation_deg < max_rotation_deg");
}

const OptionTable<TsaiLenz::Options>& TsaiLenz::Options::table() {
  static const OptionTable<Options> t = [] {
    OptionTable<Options> tab;
    add_motion_options(tab);
    return tab;
  }();
  return t;
}

HandEyeEstimate TsaiLenz::estimate(const HandEyeProblem& problem, const std::vector<bool>& use) const {
  options.validate();  // `options` is a public member: it may have changed since construction
  const auto motions = relative_motions(problem, use, options);
  // Fixed re-centring rotations tried only when the system is singular in the current frame (X~ of exactly 180 deg).
  static const std::array<Eigen::Matrix3d, 3> fallback{
      Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix(),
      Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d(-3, 1, 2).normalized()).toRotationMatrix(),
      Eigen::AngleAxisd(kPi / 3, Eigen::Vector3d(2, -1, 1).normalized()).toRotationMatrix()};
  Eigen::Matrix3d C = Eigen::Matrix3d::Identity();
  std::size_t next_fallback = 0;
  bool solved = false;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  for (int attempt = 0; attempt < 6 && !solved; ++attempt) {
    const TsaiSolve s = tsai_rotation(motions, C);
    if (!s.well_conditioned) {
      if (next_fallback == fallback.size()) break;
      C = C * fallback[next_fallback++];
      continue;
    }
    R = s.R;
    if (s.centred_angle <= kPi / 2) solved = true;
    else C = s.R;  // re-centre on the estimate: the next X~ is near identity, far from the tan(theta/2) pole
  }
  if (!solved)
    throw InfeasibleError("tsai: the rotation of X is not determined by the motions (their rotation axes are "
                          "(nearly) parallel); record poses turning about at least two different axes");
  HandEyeEstimate est;
  est.X.linear() = nearest_rotation(R);
  est.X.translation() = solve_translation_axxb(motions, est.X.linear());
  est.Z = average_fixed_transform(problem, est.X, use);
  est.motions_used = motions.size();
  return est;
}

const OptionTable<ParkMartin::Options>& ParkMartin::Options::table() {
  static const OptionTable<Options> t = [] {
    OptionTable<Options> tab;
    add_motion_options(tab);
    return tab;
  }();
  return t;
}

HandEyeEstimate ParkMartin::estimate(const HandEyeProblem& problem, const std::vector<bool>& use) const {
  options.validate();  // `options` is a public member: it may have changed since construction
  const auto motions = relative_motions(problem, use, options);
  // Park & Martin 1994: R_X = (M^T M)^-1/2 M^T, M = sum beta alpha^T; equivalently U V^T of sum alpha beta^T.
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  for (const auto& m : motions) H += rotation_log(m.A.linear()) * rotation_log(m.B.linear()).transpose();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  if (svd.singularValues()(1) <= 1e-9 * svd.singularValues()(0))
    throw InfeasibleError("park: the rotation of X is not determined by the motions (their rotation axes are "
                          "(nearly) parallel); record poses turning about at least two different axes");
  HandEyeEstimate est;
  est.X.linear() = nearest_rotation(H);
  est.X.translation() = solve_translation_axxb(motions, est.X.linear());
  est.Z = average_fixed_transform(problem, est.X, use);
  est.motions_used = motions.size();
  return est;
}

const OptionTable<Daniilidis::Options>& Daniilidis::Options::table() {
  static const OptionTable<Options> t = [] {
    OptionTable<Options> tab;
    add_motion_options(tab);
    return tab;
  }();
  return t;
}

HandEyeEstimate Daniilidis::estimate(const HandEyeProblem& problem, const std::vector<bool>& use) const {
  options.validate();  // `options` is a public member: it may have changed since construction
  const auto motions = relative_motions(problem, use, options);
  Eigen::MatrixXd T = Eigen::MatrixXd::Zero(6 * static_cast<Eigen::Index>(motions.size()), 8);
  for (std::size_t k = 0; k < motions.size(); ++k) {
    // Both real parts with w >= 0: a and b then have equal scalar parts cos(theta/2), as a = q b q* requires.
    const Eigen::Quaterniond qa = positive_quaternion(motions[k].A.linear());
    const Eigen::Quaterniond qb = positive_quaternion(motions[k].B.linear());
    // Dual parts q' = 1/2 (0, t) q.
    const Eigen::Quaterniond da = Eigen::Quaterniond(0, 0.5 * motions[k].A.translation().x(), 0.5 * motions[k].A.translation().y(),
                                                     0.5 * motions[k].A.translation().z()) * qa;
    const Eigen::Quaterniond db = Eigen::Quaterniond(0, 0.5 * motions[k].B.translation().x(), 0.5 * motions[k].B.translation().y(),
                                                     0.5 * motions[k].B.translation().z()) * qb;
    const auto r = static_cast<Eigen::Index>(6 * k);
    // Daniilidis 1999: [a - b, [a + b]x, 0, 0; a' - b', [a' + b']x, a - b, [a + b]x] (q, q') = 0, q = (w, x, y, z).
    T.block<3, 1>(r, 0) = qa.vec() - qb.vec();
    T.block<3, 3>(r, 1) = skew(qa.vec() + qb.vec());
    T.block<3, 1>(r + 3, 0) = da.vec() - db.vec();
    T.block<3, 3>(r + 3, 1) = skew(da.vec() + db.vec());
    T.block<3, 1>(r + 3, 4) = qa.vec() - qb.vec();
    T.block<3, 3>(r + 3, 5) = skew(qa.vec() + qb.vec());
  }
  const Eigen::BDCSVD<Eigen::MatrixXd> svd(T, Eigen::ComputeThinV);
  const auto& s = svd.singularValues();
  if (s(5) <= 1e-9 * s(0))
    throw InfeasibleError("daniilidis: the motions do not determine X (the stacked 6x8 system has rank below 6); "
                          "record poses turning about at least two different axes");
  const Eigen::Matrix<double, 8, 1> v7 = svd.matrixV().col(6), v8 = svd.matrixV().col(7);
  const Eigen::Vector4d u1 = v7.head<4>(), w1 = v7.tail<4>(), u2 = v8.head<4>(), w2 = v8.tail<4>();
  // q = l1 u1 + l2 u2, q' = l1 w1 + l2 w2 with q.q' = 0 (quadratic form M) and |q| = 1 (quadratic form N).
  Eigen::Matrix2d Mq, Nq;
  Mq << u1.dot(w1), 0.5 * (u1.dot(w2) + u2.dot(w1)), 0.5 * (u1.dot(w2) + u2.dot(w1)), u2.dot(w2);
  Nq << u1.dot(u1), u1.dot(u2), u1.dot(u2), u2.dot(u2);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(Mq);
  const double m1 = eig.eigenvalues()(0), m2 = eig.eigenvalues()(1);
  const Eigen::Vector2d e1 = eig.eigenvectors().col(0), e2 = eig.eigenvectors().col(1);
  std::vector<Eigen::Vector2d> candidates;
  if (m1 <= 0 && m2 >= 0 && m2 - m1 > 0) {
    const double y1 = std::sqrt(m2 / (m2 - m1)), y2 = std::sqrt(-m1 / (m2 - m1));
    candidates = {y1 * e1 + y2 * e2, y1 * e1 - y2 * e2};
  } else {
    candidates = {std::abs(m1) <= std::abs(m2) ? e1 : e2};  // noise made q.q' = 0 unreachable: closest direction
  }
  Eigen::Vector2d best = candidates.front();
  for (const auto& c : candidates)
    if (c.dot(Nq * c) > best.dot(Nq * best)) best = c;
  const double scale = 1.0 / std::sqrt(best.dot(Nq * best));
  Eigen::Vector4d q = scale * (best(0) * u1 + best(1) * u2);
  Eigen::Vector4d qd = scale * (best(0) * w1 + best(1) * w2);
  q.normalize();
  qd -= q.dot(qd) * q;
  const Eigen::Quaterniond qr(q(0), q(1), q(2), q(3));
  const Eigen::Quaterniond qdual(qd(0), qd(1), qd(2), qd(3));
  HandEyeEstimate est;
  est.X.linear() = qr.toRotationMatrix();
  est.X.translation() = 2.0 * (qdual * qr.conjugate()).vec();  // t = 2 q' q*
  est.Z = average_fixed_transform(problem, est.X, use);
  est.motions_used = motions.size();
  return est;
}

const OptionTable<Shah::Options>& Shah::Options::table() {
  static const OptionTable<Options> t;
  return t;
}

HandEyeEstimate Shah::estimate(const HandEyeProblem& problem, const std::vector<bool>& use) const {
  std::vector<std::size_t> idx;
  for (std::size_t i = 0; i < problem.size(); ++i)
    if (use[i]) idx.push_back(i);
  const auto n = static_cast<Eigen::Index>(idx.size());
  // Shah 2013: vec(R_A R_X) = (I (x) R_A) vec R_X, vec(R_Z R_B) = (R_B^T (x) I) vec R_Z (column-major vec).
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(9 * n, 18);
  for (Eigen::Index k = 0; k < n; ++k) {
    const Eigen::Matrix3d Ra = problem.A[idx[static_cast<std::size_t>(k)]].linear();
    const Eigen::Matrix3d RbT = problem.B[idx[static_cast<std::size_t>(k)]].linear().transpose();
    for (int b = 0; b < 3; ++b) {
      K.block<3, 3>(9 * k + 3 * b, 3 * b) = Ra;
      for (int c = 0; c < 3; ++c) K.block<3, 3>(9 * k + 3 * b, 9 + 3 * c) = -RbT(b, c) * Eigen::Matrix3d::Identity();
    }
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(K, Eigen::ComputeThinV);
  const auto& s = svd.singularValues();
  if (s(16) <= 1e-9 * s(0))
    throw InfeasibleError("shah: the rotations do not determine X and Z (null space of dimension > 1); record poses "
                          "turning about at least two different axes");
  const Eigen::Matrix<double, 18, 1> v = svd.matrixV().col(17);
  const Eigen::Matrix3d Xraw = Eigen::Map<const Eigen::Matrix3d>(v.data());
  const Eigen::Matrix3d Zraw = Eigen::Map<const Eigen::Matrix3d>(v.data() + 9);
  const double det = Xraw.determinant();
  const double alpha = (det < 0 ? -1.0 : 1.0) / std::cbrt(std::abs(det));  // scale so that det R_X = +1
  HandEyeEstimate est;
  est.X.linear() = nearest_rotation(alpha * Xraw);
  est.Z.linear() = nearest_rotation(alpha * Zraw);
  // R_A t_X + t_A = R_Z t_B + t_Z  =>  [R_A, -I] [t_X; t_Z] = R_Z t_B - t_A.
  Eigen::MatrixXd L(3 * n, 6);
  Eigen::VectorXd rhs(3 * n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const auto i = idx[static_cast<std::size_t>(k)];
    L.block<3, 3>(3 * k, 0) = problem.A[i].linear();
    L.block<3, 3>(3 * k, 3) = -Eigen::Matrix3d::Identity();
    rhs.segment<3>(3 * k) = est.Z.linear() * problem.B[i].translation() - problem.A[i].translation();
  }
  const Eigen::BDCSVD<Eigen::MatrixXd> tsvd(L, Eigen::ComputeThinU | Eigen::ComputeThinV);
  if (tsvd.singularValues()(5) <= 1e-9 * tsvd.singularValues()(0))
    throw InfeasibleError("shah: the translations of X and Z are not determined (robot rotations about one axis only)");
  const Eigen::VectorXd t = tsvd.solve(rhs);
  est.X.translation() = t.head<3>();
  est.Z.translation() = t.tail<3>();
  return est;
}

}  // namespace pickopt::calibration
