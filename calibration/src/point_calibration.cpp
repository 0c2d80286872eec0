// The point-pair pipeline: condition check, inliers, final fit, residuals and leave-one-out diagnostics.
#include "pickopt/calibration/point_calibration.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "pickopt/core/errors.hpp"

namespace pickopt::calibration {
namespace {

double median_of(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Name the pairs the fit kept whose residual stands out (above median + 5·1.4826·MAD and 3x the median), so
// users learn which recordings are bad even when they asked for no outlier handling.
void flag_suspects(PointCalibration& out, const PointPairs& pairs) {
  std::vector<double> in;
  for (std::size_t i = 0; i < pairs.size(); ++i)
    if (out.inliers[i]) in.push_back(out.residuals_m[i]);
  if (in.size() < 5) return;
  const double med = median_of(in);
  std::vector<double> dev;
  for (double r : in) dev.push_back(std::abs(r - med));
  const double threshold = std::max(med + 5 * 1.4826 * median_of(dev), 3 * med);
  std::string list;
  int count = 0;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    if (!out.inliers[i] || out.residuals_m[i] <= threshold) continue;
    const int line = i < pairs.lines.size() ? pairs.lines[i] : 0;
    list += fmt::format("{}{} {} ({:.1f} mm)", count ? ", " : "", line > 0 ? "line" : "pair",
                        line > 0 ? line : static_cast<int>(i + 1), 1e3 * out.residuals_m[i]);
    ++count;
  }
  if (count)
    out.warnings.push_back(fmt::format("{} pair{} stand{} out from the median residual {:.1f} mm: {}; suspected "
                                       "outliers (see the robust options: RANSAC, trimming, a robust loss)",
                                       count, count > 1 ? "s" : "", count > 1 ? "" : "s", 1e3 * med, list));
}

}  // namespace

PointCalibration calibrate_points(const PointPairs& pairs, const CalibrationRequest& request) {
  const auto t0 = std::chrono::steady_clock::now();
  const PointMethod method = make_point_method(request.method, request.settings);
  PointCalibration out;
  out.method = method.name();
  out.options = method.option_values();
  out.warnings = pairs.warnings;
  if (pairs.size() < method.min_pairs())
    throw InputError({pairs.source, 0, ""}, std::to_string(pairs.size()) + " pairs",
                     "too few point pairs for " + method.name(),
                     fmt::format("at least {} non-collinear pairs", method.min_pairs()));
  check_point_set(pairs, out.warnings);
  check_handedness(pairs, out.warnings);

  const InlierSearch search = find_inliers(method, pairs, request.outliers);
  out.inliers = search.inliers;
  out.ransac_iterations = search.ransac_iterations;
  out.trim_rounds = search.trim_rounds;
  out.warnings.insert(out.warnings.end(), search.warnings.begin(), search.warnings.end());
  const PointPairs used = pairs.subset(out.inliers);
  out.inlier_count = used.size();
  if (out.inlier_count < pairs.size()) {
    // The inlier subset may be degenerate even when the whole set is not.
    std::vector<std::string> subset_warnings;
    try {
      out.condition = check_point_set(used, subset_warnings);
    } catch (const InputError& e) {
      throw InfeasibleError(fmt::format("the {} inliers of {} pairs are degenerate: {}", out.inlier_count, pairs.size(),
                                        e.what()));
    }
    for (auto& w : subset_warnings) out.warnings.push_back("inliers: " + w);
  } else {
    out.condition = analyse_point_set(pairs.camera);
  }

  const PointFit fit = method.fit(used);
  out.R = fit.A;
  out.t = fit.t;
  out.rotation = project_to_rotation(fit.A);
  out.quaternion = Eigen::Quaterniond(out.rotation).normalized();
  if (out.quaternion.w() < 0) out.quaternion.coeffs() *= -1;
  out.covariance = fit.covariance;
  out.diagnostics = fit.diagnostics;
  out.termination = fit.termination;
  out.converged = fit.converged;
  out.iterations = fit.iterations;
  out.warnings.insert(out.warnings.end(), fit.warnings.begin(), fit.warnings.end());

  out.residuals_m = pair_residuals(pairs, fit.A, fit.t);
  double ss = 0;
  for (std::size_t i = 0; i < pairs.size(); ++i)
    if (out.inliers[i]) {
      ss += out.residuals_m[i] * out.residuals_m[i];
      out.max_m = std::max(out.max_m, out.residuals_m[i]);
    }
  out.rms_m = std::sqrt(ss / static_cast<double>(out.inlier_count));
  flag_suspects(out, pairs);
  if (out.inlier_count < pairs.size()) {
    // RMS over all pairs with the inlier fit, for comparison with methods that keep every pair.
    double all = 0;
    for (double r : out.residuals_m) all += r * r;
    out.diagnostics["rms_all_pairs_m"] = std::sqrt(all / static_cast<double>(pairs.size()));
  }

  // Leave-one-out: refit on the inliers without pair i and predict it; outliers are already left out.
  out.loo_errors_m.assign(pairs.size(), std::numeric_limits<double>::quiet_NaN());
  if (request.leave_one_out) {
    if (used.size() <= method.min_pairs()) {
      out.warnings.push_back(fmt::format("leave-one-out not computed: {} inliers leave {} pairs, {} needs {}",
                                         used.size(), used.size() - 1, method.name(), method.min_pairs()));
    } else {
      double loo_ss = 0;
      std::size_t loo_n = 0, failed = 0;
      std::size_t k = 0;  // index among the inliers
      for (std::size_t i = 0; i < pairs.size(); ++i) {
        const auto c = static_cast<Eigen::Index>(i);
        if (!out.inliers[i]) {
          out.loo_errors_m[i] = out.residuals_m[i];
          continue;
        }
        try {
          const PointFit f = method.fit(used.without(k));
          const double e = (f.A * pairs.camera.col(c) + f.t - pairs.base.col(c)).norm();
          out.loo_errors_m[i] = e;
          loo_ss += e * e;
          ++loo_n;
        } catch (const std::exception&) {
          ++failed;  // e.g. the remaining pairs are degenerate for this method
        }
        ++k;
      }
      if (failed)
        out.warnings.push_back(fmt::format("leave-one-out: {} of {} refits failed (degenerate remaining pairs)", failed,
                                           used.size()));
      if (loo_n) out.loo_rms_m = std::sqrt(loo_ss / static_cast<double>(loo_n));
    }
  }
  out.runtime_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace pickopt::calibration
