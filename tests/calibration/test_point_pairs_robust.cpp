// Outliers and diagnostics: RANSAC (with refit), trimming and robust Ceres losses keep their accuracy with
// 10-20 % gross outliers while affine-ls and rigid-svd visibly do not; leave-one-out and residual diagnostics.
#include <gmock/gmock.h>

#include "pickopt/calibration/point_calibration.hpp"
#include "pickopt/core/errors.hpp"
#include "pickopt_test.hpp"
#include "point_pair_fixtures.hpp"

namespace pickopt::calibration {
namespace {

using ::testing::HasSubstr;
using test::centroid_error_m;
using test::request;
using test::rotation_error_deg;
using test::set;
using test::synthetic;

OutlierOptions ransac(double threshold_m, std::uint64_t seed = 1) {
  OutlierOptions o;
  o.ransac_threshold_m = threshold_m;
  o.seed = seed;
  return o;
}
OutlierOptions trim(double k) {
  OutlierOptions o;
  o.trim_k = k;
  return o;
}

struct Summary {
  double median_rot_deg = 0, median_centroid_m = 0;
  double exact_masks = 0;     ///< fraction of trials whose inlier mask is exactly the clean pairs
  double outliers_found = 0;  ///< fraction of trials in which every displaced pair is flagged
};

Summary monte_carlo(const CalibrationRequest& q, std::size_t outliers, double outlier_m, int trials = 40) {
  std::vector<double> rot, cen;
  int exact_masks = 0, all_found = 0;
  for (int k = 0; k < trials; ++k) {
    const auto s = synthetic(500 + static_cast<std::uint64_t>(k), 0.002, outliers, 20, outlier_m);
    const PointCalibration r = calibrate_points(s.pairs, q);
    rot.push_back(rotation_error_deg(r));
    cen.push_back(centroid_error_m(r, s.pairs));
    bool exact = true, found = true;
    for (std::size_t i = 0; i < s.is_outlier.size(); ++i) {
      exact = exact && (r.inliers[i] == 1 - s.is_outlier[i]);
      found = found && !(s.is_outlier[i] && r.inliers[i]);
    }
    exact_masks += exact;
    all_found += found;
  }
  return {test::median(rot), test::median(cen), static_cast<double>(exact_masks) / trials,
          static_cast<double>(all_found) / trials};
}

// 20 pairs, 2 mm noise; 3 (15 %) and 4 (20 %) outliers displaced by 50 mm or 100 mm. Without outliers all methods
// reach a median rotation error of ~0.2 deg and a centroid error of ~0.7 mm (test_point_pairs_methods.cpp).
TEST(RobustPointMethods, RobustMethodsKeepTheirAccuracyWhileLeastSquaresBreaks) {
  for (std::size_t outliers : {3u, 4u}) {
    for (double outlier_m : {0.05, 0.1}) {
      const std::string what = std::to_string(outliers) + " outliers of " + std::to_string(outlier_m) + " m";
      const Summary affine = monte_carlo(request("affine-ls"), outliers, outlier_m);
      const Summary rigid = monte_carlo(request("rigid-svd"), outliers, outlier_m);
      const Summary rs = monte_carlo(request("rigid-svd", {}, ransac(0.01)), outliers, outlier_m);
      const Summary ceres_rs = monte_carlo(request("ceres", {}, ransac(0.01)), outliers, outlier_m);
      const Summary cauchy =
          monte_carlo(request("ceres", {set("loss", "cauchy"), set("loss_scale_m", "0.005")}), outliers, outlier_m);
      const Summary trimmed = monte_carlo(request("rigid-svd", {}, trim(3.0)), outliers, outlier_m);
      for (const auto& [name, robust] : {std::pair{"rigid-svd + ransac", rs}, std::pair{"ceres + ransac", ceres_rs},
                                         std::pair{"ceres cauchy", cauchy}, std::pair{"rigid-svd + trim", trimmed}}) {
        EXPECT_LT(robust.median_rot_deg, 0.35) << name << ", " << what;
        EXPECT_LT(robust.median_centroid_m, 1.2e-3) << name << ", " << what;
        // "visibly": the plain least-squares fits are at least 3x worse in rotation.
        EXPECT_GT(affine.median_rot_deg, 3 * robust.median_rot_deg) << name << " vs affine-ls, " << what;
        EXPECT_GT(rigid.median_rot_deg, 3 * robust.median_rot_deg) << name << " vs rigid-svd, " << what;
      }
      EXPECT_GE(rs.exact_masks, 0.95) << what;  // RANSAC flags exactly the displaced pairs
      EXPECT_GE(ceres_rs.exact_masks, 0.95) << what;
      // Trimming flags every displaced pair, and now and then a clean pair from the tail of the noise as well.
      EXPECT_GE(trimmed.outliers_found, 0.95) << what;
      EXPECT_GE(trimmed.exact_masks, 0.7) << what;
    }
  }
}

TEST(RobustPointMethods, RansacRefitsTheChosenMethodOnTheInliers) {
  const auto s = synthetic(42, 0.002, 3);
  const PointCalibration r = calibrate_points(s.pairs, request("affine-ls", {}, ransac(0.01)));
  for (std::size_t i = 0; i < s.is_outlier.size(); ++i) EXPECT_EQ(r.inliers[i], 1 - s.is_outlier[i]) << i;
  EXPECT_EQ(r.inlier_count, 17u);
  // The final model is the affine fit of the 17 inliers, not the rigid model RANSAC scored samples with.
  const PointFit direct = make_point_method("affine-ls").fit(s.pairs.subset(r.inliers));
  EXPECT_LT((r.R - direct.A).norm(), 1e-12);
  EXPECT_LT((r.t - direct.t).norm(), 1e-12);
  EXPECT_TRUE(r.diagnostics.count("affine_orthogonality"));
  EXPECT_GT(r.ransac_iterations, 0);
  EXPECT_LE(r.ransac_iterations, 500);
  // Outliers keep their residual in the report (they are displaced by 50 mm).
  for (std::size_t i = 0; i < s.is_outlier.size(); ++i)
    if (s.is_outlier[i]) {
      EXPECT_GT(r.residuals_m[i], 0.03);
    }
  EXPECT_LT(r.max_m, 0.01);  // max over the inliers
  EXPECT_GT(r.diagnostics.at("rms_all_pairs_m"), r.rms_m);
}

TEST(RobustPointMethods, RansacIsReproducibleForASeed) {
  const auto s = synthetic(43, 0.002, 4);
  const PointCalibration a = calibrate_points(s.pairs, request("rigid-svd", {}, ransac(0.01, 7)));
  const PointCalibration b = calibrate_points(s.pairs, request("rigid-svd", {}, ransac(0.01, 7)));
  EXPECT_EQ(a.inliers, b.inliers);
  EXPECT_EQ(a.ransac_iterations, b.ransac_iterations);
  EXPECT_EQ(a.R, b.R);
  const PointCalibration c = calibrate_points(s.pairs, request("rigid-svd", {}, ransac(0.01, 8)));
  EXPECT_EQ(a.inliers, c.inliers);  // another seed, same consensus on this clear-cut set
}

TEST(RobustPointMethods, RansacWithoutConsensusIsInfeasible) {
  const auto s = synthetic(44, 0.002);
  try {
    calibrate_points(s.pairs, request("rigid-svd", {}, ransac(1e-5)));
    FAIL();
  } catch (const InfeasibleError& e) {
    EXPECT_THAT(e.what(), HasSubstr("no consensus"));
  }
}

TEST(RobustPointMethods, RansacAndTrimmingCombine) {
  const auto s = synthetic(45, 0.002, 3);
  OutlierOptions o = ransac(0.02);
  o.trim_k = 3.0;
  const PointCalibration r = calibrate_points(s.pairs, request("ipopt", {}, o));
  for (std::size_t i = 0; i < s.is_outlier.size(); ++i)
    if (s.is_outlier[i]) {
      EXPECT_EQ(r.inliers[i], 0) << i;
    }
  EXPECT_GT(r.trim_rounds, 0);
  EXPECT_LT(rotation_error_deg(r), 0.5);
}

TEST(RobustPointMethods, TrimmingKeepsCleanDataAlmostWhole) {
  // On clean Gaussian data median + 3 * 1.4826 * MAD of the residual norms keeps nearly all pairs.
  int kept = 0, total = 0;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    const auto s = synthetic(600 + seed, 0.002);
    const PointCalibration r = calibrate_points(s.pairs, request("rigid-svd", {}, trim(3.0)));
    kept += static_cast<int>(r.inlier_count);
    total += static_cast<int>(s.pairs.size());
  }
  EXPECT_GT(kept, 0.95 * total);
}

TEST(PointDiagnostics, LeaveOneOutExceedsTheFitResidual) {
  const auto s = synthetic(46, 0.002);
  const PointCalibration r = calibrate_points(s.pairs, request("rigid-svd", {}, {}, true));
  ASSERT_EQ(r.loo_errors_m.size(), s.pairs.size());
  EXPECT_GT(r.loo_rms_m, r.rms_m);  // predicting a pair the fit has not seen is harder than fitting it
  EXPECT_LT(r.loo_rms_m, 1.5 * r.rms_m);
  // Spot-check one entry against a hand refit.
  const PointFit f = make_point_method("rigid-svd").fit(s.pairs.without(5));
  EXPECT_NEAR(r.loo_errors_m[5], (f.A * s.pairs.camera.col(5) + f.t - s.pairs.base.col(5)).norm(), 1e-15);
  // Residuals, RMS and max are consistent.
  double ss = 0, mx = 0;
  for (double e : r.residuals_m) {
    ss += e * e;
    mx = std::max(mx, e);
  }
  EXPECT_NEAR(r.rms_m, std::sqrt(ss / 20), 1e-15);
  EXPECT_DOUBLE_EQ(r.max_m, mx);
}

TEST(PointDiagnostics, LeaveOneOutFlagsTheOutlierWhenAllPairsAreKept) {
  const auto s = synthetic(47, 0.001, 1, 20, 0.03);
  const PointCalibration r = calibrate_points(s.pairs, request("ceres", {}, {}, true));
  std::size_t worst = 0;
  for (std::size_t i = 0; i < r.loo_errors_m.size(); ++i)
    if (r.loo_errors_m[i] > r.loo_errors_m[worst]) worst = i;
  EXPECT_EQ(s.is_outlier[worst], 1);
  // With RANSAC the outlier is excluded; its entry is its residual under the inlier fit.
  const PointCalibration rr = calibrate_points(s.pairs, request("ceres", {}, ransac(0.01), true));
  EXPECT_EQ(rr.inliers[worst], 0);
  EXPECT_DOUBLE_EQ(rr.loo_errors_m[worst], rr.residuals_m[worst]);
}

TEST(PointDiagnostics, LeaveOneOutNeedsASparePair) {
  const auto s = synthetic(48, 0.001, 0, 4);
  const PointCalibration r = calibrate_points(s.pairs, request("affine-ls", {}, {}, true));
  EXPECT_TRUE(std::isnan(r.loo_rms_m));
  ASSERT_FALSE(r.warnings.empty());
  EXPECT_THAT(r.warnings.back(), HasSubstr("leave-one-out not computed"));
}

}  // namespace
}  // namespace pickopt::calibration
