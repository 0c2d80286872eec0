#pragma once
// Pose-pair hand–eye calibration (AX = XB, AX = ZB) for both camera mountings.
//
// Input: N recorded samples, each the flange pose in the robot base frame (from the controller) and the
// marker pose in the camera frame (from a detector). Two unknown rigid transforms are constant:
//   eye-in-hand  (camera on the flange, marker fixed):  X = camera pose in the flange frame,
//                                                        Z = marker pose in the base frame;
//   eye-to-hand  (camera fixed, marker on the flange):  X = camera pose in the base frame,
//                                                        Z = marker pose in the flange frame.
// Both setups are reduced to one canonical form A_i X = Z B_i (Shah 2013's AX = ZB):
//   eye-in-hand:  A_i = flange_in_base_i,          B_i = marker_in_camera_i^-1
//   eye-to-hand:  A_i = flange_in_base_i^-1,       B_i = marker_in_camera_i^-1
// so that Z_i = A_i X B_i^-1 is "the fixed transform implied by pair i" and must be the same for every pair.
//
// Methods are registered by name (handeye_method_registry(), the one registry convention of core/registry.hpp);
// each declares its options once with OptionTable, and the pipeline around them (inlier mask, refit, spreads) is
// shared. See handeye_methods.hpp for the methods.
#include <Eigen/Geometry>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "pickopt/core/errors.hpp"
#include "pickopt/core/options.hpp"
#include "pickopt/core/registry.hpp"

namespace pickopt::calibration {

enum class HandEyeSetup { EyeInHand, EyeToHand };

/// "eye-in-hand" | "eye-to-hand"; throws InputError naming `where` otherwise.
HandEyeSetup parse_handeye_setup(const std::string& text, const InputError::Where& where);
std::string to_string(HandEyeSetup setup);

/// One recorded sample. Poses map child coordinates to parent coordinates (p_parent = T * p_child).
struct PosePair {
  Eigen::Isometry3d flange_in_base = Eigen::Isometry3d::Identity();    ///< robot: base -> flange (end effector)
  Eigen::Isometry3d marker_in_camera = Eigen::Isometry3d::Identity();  ///< detector: camera -> marker
};

/// The canonical A_i X = Z B_i form of a data set (see the file comment).
struct HandEyeProblem {
  std::vector<Eigen::Isometry3d> A;
  std::vector<Eigen::Isometry3d> B;
  std::size_t size() const { return A.size(); }
};
HandEyeProblem canonical_problem(const std::vector<PosePair>& pairs, HandEyeSetup setup);

/// What a method returns for the pairs it was allowed to use.
struct HandEyeEstimate {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d Z = Eigen::Isometry3d::Identity();
  std::size_t motions_used = 0;  ///< relative motions used (AX = XB methods); 0 for methods that use pairs directly
  std::string note;              ///< e.g. the Ceres termination message
};

/// A hand–eye method: one required call. `use[i]` says whether pair i may be used (at least 3 are).
/// The methods of handeye_methods.hpp derive from HandEyeMethodOf<M>, which supplies option_values().
class HandEyeMethod {
 public:
  virtual ~HandEyeMethod() = default;
  virtual HandEyeEstimate estimate(const HandEyeProblem& problem, const std::vector<bool>& use) const = 0;
  /// Option values as key -> text (for result rows).
  virtual std::map<std::string, std::string> option_values() const = 0;
};

/// The hand-eye methods by name.
using HandEyeMethodRegistry = Registry<std::unique_ptr<HandEyeMethod>>;
/// The registered methods, in registration order: tsai, park, daniilidis, shah, ceres (handeye_core.cpp).
const HandEyeMethodRegistry& handeye_method_registry();

struct HandEyeMethodInfo {
  std::string name;
  std::string summary;
  std::vector<OptionInfo> options;
};

/// The registered methods: tsai, park, daniilidis, shah, ceres.
std::vector<HandEyeMethodInfo> handeye_methods();
/// Build a method by name with key=value settings. An unknown name is an InputError at `where` (the location of the
/// name) listing the registered ones; unknown keys and bad values are InputErrors at the setting's location.
std::unique_ptr<HandEyeMethod> make_handeye_method(const std::string& name, const Settings& settings = {},
                                                   const InputError::Where& where = {"", 0, "method"});

/// Options of the pipeline shared by every method (inlier mask and refit).
struct HandEyeOptions {
  double outlier_k = 3.0;                    ///< a pair is an outlier above median + k * 1.4826 * MAD of a deviation
  double min_rotation_threshold_deg = 0.05;  ///< never call a rotation deviation below this an outlier
  double min_translation_threshold_m = 0.0005;  ///< never call a translation deviation below this an outlier
  bool refit = true;  ///< refit on the inliers until the mask is stable (stops, with a note, when a mask repeats)
  int max_refits = 5;
};
const OptionTable<HandEyeOptions>& handeye_options_table();

/// Everything the `handeye` command reports.
struct HandEyeResult {
  std::string method;
  HandEyeSetup setup = HandEyeSetup::EyeToHand;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();  ///< camera in flange (eye-in-hand) / in base (eye-to-hand)
  Eigen::Isometry3d Z = Eigen::Isometry3d::Identity();  ///< marker in base (eye-in-hand) / in flange (eye-to-hand)
  /// Per pair i: Z_i = A_i X B_i^-1; rotation deviation = angle(Z^-1 Z_i), translation deviation = |t(Z_i) - t(Z)|.
  std::vector<double> rotation_deviation_deg;
  std::vector<double> translation_deviation_m;
  std::vector<bool> inliers;      ///< both deviations within their robust thresholds
  double rotation_threshold_deg = 0;
  double translation_threshold_m = 0;
  double rotation_spread_deg = 0;     ///< RMS of the rotation deviations over the inliers
  double translation_spread_m = 0;    ///< RMS of the translation deviations over the inliers
  std::size_t motions_used = 0;
  int refits = 0;                     ///< how many times the method was rerun on an inlier subset
  std::string note;
  std::map<std::string, std::string> options;  ///< method and pipeline option values
};

/// Settings may hold pipeline keys (handeye_options_table) and method keys; unknown keys throw InputError.
/// An unknown method is an InputError at `method_where` (the location of the name).
/// Fewer than 3 pairs throws InputError; degenerate motion (e.g. all rotations about one axis) InfeasibleError.
HandEyeResult calibrate_handeye(const std::vector<PosePair>& pairs, HandEyeSetup setup, const std::string& method,
                                const Settings& settings = {}, const InputError::Where& method_where = {"", 0, "method"});

/// Per-pair deviations of the implied fixed transform from Z (degrees, metres); see HandEyeResult.
void handeye_deviations(const HandEyeProblem& problem, const Eigen::Isometry3d& X, const Eigen::Isometry3d& Z,
                        std::vector<double>& rotation_deg, std::vector<double>& translation_m);

/// Mean on SE(3) of the implied Z_i = A_i X B_i^-1 over the used pairs: chordal L2 rotation mean (SVD projection
/// of the summed rotation matrices, free of quaternion sign issues) and the arithmetic mean of the translations.
Eigen::Isometry3d average_fixed_transform(const HandEyeProblem& problem, const Eigen::Isometry3d& X,
                                          const std::vector<bool>& use);

/// Nearest rotation (Frobenius) to a 3x3 matrix, det +1.
Eigen::Matrix3d nearest_rotation(const Eigen::Matrix3d& m);
/// Angle of a rotation in radians, [0, pi], accurate near 0 and pi.
double rotation_angle(const Eigen::Matrix3d& r);

}  // namespace pickopt::calibration
