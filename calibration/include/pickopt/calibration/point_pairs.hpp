#pragma once
// Point pairs for eye-to-hand calibration (Zhang et al. 2024, §3.3): the same physical point measured in
// the camera frame (depth camera) and in the robot base frame (teach pendant). Readers for the CSV files
// users record, and a synthetic generator with known truth for tests and benchmarks.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "pickopt/core/errors.hpp"
#include "pickopt/core/rng.hpp"

namespace pickopt::calibration {

enum class LengthUnit { Metre, Millimetre };
/// "m" or "mm"; anything else is an InputError at `where` (where the unit was given).
LengthUnit parse_length_unit(const std::string& text, const InputError::Where& where = {"", 0, "units"});

/// n correspondences p_base = R p_cam + t; one column per pair, metres.
struct PointPairs {
  Eigen::Matrix3Xd camera;
  Eigen::Matrix3Xd base;
  std::vector<int> lines;             ///< 1-based source line of each pair (0 for synthetic data)
  std::string source = "synthetic";   ///< file path for messages
  std::vector<std::string> warnings;  ///< reader warnings (carried into the calibration result)

  std::size_t size() const { return static_cast<std::size_t>(camera.cols()); }
  /// The pairs with mask[i] != 0, in order (lines and source kept).
  PointPairs subset(const std::vector<int>& mask) const;
  /// All pairs but pair `skip`.
  PointPairs without(std::size_t skip) const;
};

/// Parse point pairs from CSV text. Accepted layouts: a header naming the six columns cx,cy,cz,bx,by,bz (in
/// any order), or six numeric columns without a header in that order. Blank lines and lines starting with
/// '#' are skipped. `unit` is the unit of all six columns (mm values are divided by 1000).
/// Errors (InputError with file and line): wrong column count, non-numeric cells, NaN/Inf, fewer than 3
/// pairs, unknown header names, and mixed units (camera and base distances differing by ~1000x, or values
/// that look like the other unit), with a hint naming `units_where.key`, where the caller lets the unit be set.
PointPairs parse_point_pairs(const std::string& csv_text, const std::string& source, LengthUnit unit,
                             const InputError::Where& units_where = {"", 0, "units"});
/// Read a point-pair CSV file.
PointPairs read_point_pairs(const std::string& path, LengthUnit unit,
                            const InputError::Where& units_where = {"", 0, "units"});

/// Rows to transform to the base frame: camera points (cx,cy,cz) or pixel + depth (u,v,depth).
struct CameraRows {
  enum class Kind { CameraPoint, PixelDepth };
  Kind kind = Kind::CameraPoint;
  Eigen::Matrix3Xd values;  ///< camera points in metres, or (u px, v px, depth m)
  std::vector<int> lines;
  std::string source;
};
/// Parse rows with header cx,cy,cz or u,v,depth; headerless 3-column files are read as `headerless`.
/// `unit` applies to cx,cy,cz and to depth (pixels are pixels). Depth must be > 0.
CameraRows parse_camera_rows(const std::string& csv_text, const std::string& source, LengthUnit unit,
                             CameraRows::Kind headerless = CameraRows::Kind::CameraPoint);
CameraRows read_camera_rows(const std::string& path, LengthUnit unit,
                            CameraRows::Kind headerless = CameraRows::Kind::CameraPoint);

/// Synthetic pairs with a known camera pose: camera points in a box in front of the camera, base points
/// = R p + t, Gaussian noise added to the camera points per camera axis, and gross outliers displaced by
/// exactly `outlier_m` in a random direction in the base frame.
struct SyntheticPairsSpec {
  Eigen::Isometry3d camera_in_base = Eigen::Isometry3d::Identity();
  std::size_t pairs = 20;
  Eigen::Vector3d box_min{-0.3, -0.2, 0.6};  ///< camera-frame box of the true points, metres
  Eigen::Vector3d box_max{0.3, 0.2, 1.2};
  Eigen::Vector3d noise_sigma_m{0.002, 0.002, 0.002};  ///< per camera axis (depth z usually noisier)
  std::size_t outliers = 0;
  double outlier_m = 0.05;
};
struct SyntheticPairs {
  PointPairs pairs;
  std::vector<int> is_outlier;  ///< 1 for the displaced pairs
};
SyntheticPairs make_synthetic_pairs(const SyntheticPairsSpec& spec, Rng& rng);

}  // namespace pickopt::calibration
