// Outlier handling around any point-pair method: RANSAC (Fischler & Bolles 1981) on minimal 3-point samples
// scored with the closed-form rigid fit, a local refit on the consensus, then the chosen method refit on the
// inliers; and iterative trimming at median + k·1.4826·MAD of the residuals.
#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <limits>
#include <cmath>

#include "pickopt/calibration/point_calibration.hpp"
#include "pickopt/core/errors.hpp"
#include "pickopt/core/rng.hpp"

namespace pickopt::calibration {
namespace {

std::size_t count(const std::vector<int>& mask) {
  return static_cast<std::size_t>(std::count_if(mask.begin(), mask.end(), [](int m) { return m != 0; }));
}

std::vector<int> within(const std::vector<double>& residuals, double threshold) {
  std::vector<int> m(residuals.size());
  for (std::size_t i = 0; i < m.size(); ++i) m[i] = residuals[i] <= threshold ? 1 : 0;
  return m;
}

double median_of(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::vector<double> residuals_of(const PointFit& f, const PointPairs& pairs) { return pair_residuals(pairs, f.A, f.t); }

// Kabsch on three pairs (the minimal sample of a rigid transform).
void fit_three(const PointPairs& pairs, const std::array<std::size_t, 3>& idx, Eigen::Matrix3d& R, Eigen::Vector3d& t) {
  Eigen::Matrix3d c, b;
  for (int k = 0; k < 3; ++k) {
    c.col(k) = pairs.camera.col(static_cast<Eigen::Index>(idx[static_cast<std::size_t>(k)]));
    b.col(k) = pairs.base.col(static_cast<Eigen::Index>(idx[static_cast<std::size_t>(k)]));
  }
  const Eigen::Matrix4d T = Eigen::umeyama(c, b, false);
  R = T.topLeftCorner<3, 3>();
  t = T.topRightCorner<3, 1>();
}

struct RansacOutcome {
  std::vector<int> mask;
  int iterations = 0;
};

RansacOutcome ransac(const PointPairs& pairs, const OutlierOptions& o) {
  const std::size_t n = pairs.size();
  const double thr = o.ransac_threshold_m;
  const double spread = analyse_point_set(pairs.camera).spread_m[0];
  Rng rng(o.seed, 0);
  RansacOutcome out;
  std::size_t best = 0;
  double best_score = std::numeric_limits<double>::infinity();
  long long needed = o.ransac_max_iterations;
  std::vector<double> r(n);
  for (out.iterations = 0; out.iterations < needed;) {
    ++out.iterations;
    std::array<std::size_t, 3> idx{};
    idx[0] = rng.below(static_cast<std::uint32_t>(n));
    do idx[1] = rng.below(static_cast<std::uint32_t>(n)); while (idx[1] == idx[0]);
    do idx[2] = rng.below(static_cast<std::uint32_t>(n)); while (idx[2] == idx[0] || idx[2] == idx[1]);
    // Skip nearly collinear samples: twice the triangle area against the set's extent squared.
    const Eigen::Vector3d a = pairs.camera.col(static_cast<Eigen::Index>(idx[0]));
    const double area2 = (pairs.camera.col(static_cast<Eigen::Index>(idx[1])) - a)
                             .cross(pairs.camera.col(static_cast<Eigen::Index>(idx[2])) - a)
                             .norm();
    if (area2 < 1e-4 * spread * spread) continue;
    Eigen::Matrix3d R;
    Eigen::Vector3d t;
    fit_three(pairs, idx, R, t);
    std::size_t inl = 0;
    double score = 0;  // MSAC score: truncated squared residuals, breaks ties between equal counts
    for (std::size_t i = 0; i < n; ++i) {
      const auto c = static_cast<Eigen::Index>(i);
      r[i] = (R * pairs.camera.col(c) + t - pairs.base.col(c)).norm();
      if (r[i] <= thr) ++inl;
      score += std::min(r[i] * r[i], thr * thr);
    }
    if (inl > best || (inl == best && score < best_score)) {
      best = inl;
      best_score = score;
      out.mask = within(r, thr);
      // Adaptive stop: enough samples that one was all-inlier with probability `confidence`.
      const double w = static_cast<double>(inl) / static_cast<double>(n);
      const double p_good = w * w * w;
      if (p_good >= 1.0) needed = out.iterations;
      else if (p_good > 0)
        needed = std::min<long long>(o.ransac_max_iterations,
                                     static_cast<long long>(std::ceil(std::log(1 - o.ransac_confidence) / std::log(1 - p_good))));
    }
  }
  return out;
}

}  // namespace

InlierSearch find_inliers(const PointMethod& method, const PointPairs& pairs, const OutlierOptions& o) {
  InlierSearch s;
  const std::size_t n = pairs.size();
  const std::size_t need = std::max<std::size_t>(3, method.min_pairs());
  s.inliers.assign(n, 1);
  if (o.ransac_threshold_m > 0) {
    const RansacOutcome r = ransac(pairs, o);
    s.ransac_iterations = r.iterations;
    if (r.mask.empty() || count(r.mask) < need)
      throw InfeasibleError(fmt::format(
          "RANSAC found no consensus: at most {} of {} pairs lie within {:.4g} m of a rigid fit ({} needed for {}); "
          "the threshold may be below the noise level",
          r.mask.empty() ? 0 : count(r.mask), n, o.ransac_threshold_m, need, method.name()));
    s.inliers = r.mask;
    // Local optimisation: refit the rigid model on the consensus until the inlier set is stable.
    const PointMethod rigid(RigidSvd{});
    for (int round = 0; round < 5; ++round) {
      const std::vector<int> next = within(residuals_of(rigid.fit(pairs.subset(s.inliers)), pairs), o.ransac_threshold_m);
      if (next == s.inliers || count(next) < need) break;
      s.inliers = next;
    }
    // Refit the chosen method on the inliers and re-select with its own residuals.
    for (int round = 0; round < 3; ++round) {
      const std::vector<int> next = within(residuals_of(method.fit(pairs.subset(s.inliers)), pairs), o.ransac_threshold_m);
      if (next == s.inliers || count(next) < need) break;
      s.inliers = next;
    }
  }
  if (o.trim_k > 0) {
    for (s.trim_rounds = 1; s.trim_rounds <= o.trim_max_rounds; ++s.trim_rounds) {
      const std::vector<double> r = residuals_of(method.fit(pairs.subset(s.inliers)), pairs);
      std::vector<double> in;
      for (std::size_t i = 0; i < n; ++i)
        if (s.inliers[i]) in.push_back(r[i]);
      const double med = median_of(in);
      std::vector<double> dev;
      for (double v : in) dev.push_back(std::abs(v - med));
      const double mad = median_of(dev);
      const double thr = std::max(med + o.trim_k * 1.4826 * mad, o.trim_floor_m);
      const std::vector<int> next = within(r, thr);
      if (count(next) < need) {
        s.warnings.push_back(fmt::format("trimming stopped: the next round would keep only {} pairs ({} needed)",
                                         count(next), need));
        break;
      }
      if (next == s.inliers) break;
      s.inliers = next;
    }
    s.trim_rounds = std::min(s.trim_rounds, o.trim_max_rounds);
  }
  return s;
}

}  // namespace pickopt::calibration
