#pragma once
// The point-pair calibration pipeline shared by every method: condition of the point set, outlier handling
// (RANSAC on minimal 3-point samples with a refit on the inliers, and iterative k·MAD trimming, combinable
// with any method), and diagnostics (per-pair residuals, RMS, max, leave-one-out prediction error).
// The library never prints: warnings go into the result.
#include <Eigen/Geometry>
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "pickopt/calibration/point_methods.hpp"
#include "pickopt/calibration/point_pairs.hpp"
#include "pickopt/core/options.hpp"

namespace pickopt::calibration {

/// Principal-axis extent of a point set (camera frame), to catch collinear and nearly coplanar recordings.
struct PointSetCondition {
  Eigen::Vector3d spread_m = Eigen::Vector3d::Zero();  ///< RMS extent along the principal axes, largest first
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();  ///< columns: the principal directions, same order
  double linearity = 0;  ///< spread[1] / spread[0]: 0 for collinear points
  double planarity = 0;  ///< spread[2] / spread[0]: 0 for coplanar points
};
PointSetCondition analyse_point_set(const Eigen::Matrix3Xd& points);
/// "camera z (0.01, -0.02, 1.00)": the nearest frame axis and the unit direction.
std::string describe_direction(const Eigen::Vector3d& direction, const std::string& frame);

/// Below these ratios of principal spreads a set is refused as collinear (spread[1]/spread[0]), or warned
/// as nearly collinear (spread[1]/spread[0]) or nearly coplanar (spread[2]/spread[0]).
inline constexpr double kCollinearRatio = 0.01;
inline constexpr double kNearlyCollinearWarnRatio = 0.1;
inline constexpr double kCoplanarWarnRatio = 0.05;
/// Throws InputError (naming `pairs.source` and the weak axis) when the camera or base points are collinear
/// or coincide; appends a warning naming the weak axis when the camera points are nearly collinear or coplanar.
PointSetCondition check_point_set(const PointPairs& pairs, std::vector<std::string>& warnings);
/// Appends a warning when the pairs are mirrored: the best orthogonal fit is a reflection (det = -1) that fits
/// at least 3x better than the best rotation, the signature of a flipped camera axis or a left-handed frame,
/// which no rigid transform can absorb. Returns true when it warned.
bool check_handedness(const PointPairs& pairs, std::vector<std::string>& warnings);

/// Outlier handling around any method.
struct OutlierOptions {
  double ransac_threshold_m = 0;   ///< > 0 enables RANSAC: a pair is an inlier when its residual <= threshold
  int ransac_max_iterations = 500;
  double ransac_confidence = 0.999;  ///< adaptive stop once P(an all-inlier sample was drawn) reaches this
  double trim_k = 0;               ///< > 0 enables trimming: drop pairs above median + k·1.4826·MAD
  double trim_floor_m = 1e-6;      ///< never trim a pair whose residual is below this
  int trim_max_rounds = 10;
  std::uint64_t seed = 1;          ///< RANSAC sampling seed (pickopt::Rng stream 0)
};

struct CalibrationRequest {
  std::string method = "rigid-svd";
  Settings settings;           ///< method options (--set key=value)
  OutlierOptions outliers;
  bool leave_one_out = true;   ///< refit without each inlier to get its prediction error
};

/// Everything `pickopt calibrate` reports.
struct PointCalibration {
  std::string method;
  std::map<std::string, std::string> options;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  ///< the fitted 3x3 block (a rotation except for affine-ls)
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  ///< nearest rotation to R (R itself for rigid methods)
  Eigen::Quaterniond quaternion = Eigen::Quaterniond::Identity();  ///< of `rotation`, w >= 0
  std::vector<double> residuals_m;   ///< |R c_i + t − b_i| for every pair, outliers included
  std::vector<int> inliers;          ///< 1 = used in the final fit
  std::size_t inlier_count = 0;
  double rms_m = 0;                  ///< over the inliers
  double max_m = 0;                  ///< over the inliers
  /// Per pair, the error predicting b_i from a fit that did not use pair i: a refit without it for inliers,
  /// the residual for outliers (already excluded). NaN when not computed.
  std::vector<double> loo_errors_m;
  double loo_rms_m = std::numeric_limits<double>::quiet_NaN();  ///< RMS of loo_errors_m over the inliers
  std::optional<PoseCovariance> covariance;
  std::map<std::string, double> diagnostics;
  std::vector<std::string> warnings;
  std::string termination;
  bool converged = true;
  int iterations = 0;
  PointSetCondition condition;      ///< of the inlier camera points
  int ransac_iterations = 0;        ///< samples drawn (0 = RANSAC off)
  int trim_rounds = 0;              ///< trimming rounds run (0 = trimming off)
  double runtime_s = 0;             ///< the whole pipeline, leave-one-out included
};

/// Calibrate: check the set, build the method (InputError for unknown methods/options), find the inliers,
/// fit, and compute the diagnostics. InfeasibleError when no consensus of at least the method's minimum
/// number of pairs exists or the inliers are degenerate.
PointCalibration calibrate_points(const PointPairs& pairs, const CalibrationRequest& request);

/// The robust layer alone, for callers that hold a method already: returns the inlier mask (and counts)
/// for `method` on `pairs`. RANSAC scores minimal samples with the closed-form rigid fit, then refits
/// `method` on the consensus; trimming then refits `method` until the mask is stable.
struct InlierSearch {
  std::vector<int> inliers;
  int ransac_iterations = 0;
  int trim_rounds = 0;
  std::vector<std::string> warnings;
};
InlierSearch find_inliers(const PointMethod& method, const PointPairs& pairs, const OutlierOptions& options);

/// |A c_i + t − b_i| per pair.
std::vector<double> pair_residuals(const PointPairs& pairs, const Eigen::Matrix3d& A, const Eigen::Vector3d& t);
/// Nearest rotation (Frobenius norm) to a 3x3 matrix, det +1 (SVD projection).
Eigen::Matrix3d project_to_rotation(const Eigen::Matrix3d& m);
/// Angle between two rotations in radians, accurate for small angles.
double rotation_distance(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b);

}  // namespace pickopt::calibration
