#pragma once
// The hand–eye methods behind the registry in handeye.hpp. Each is a small value type with an Options struct
// (in-class defaults), one static OptionTable declaring those options once, and one estimate() call.
//
// AX = XB methods (tsai, park, daniilidis) eliminate Z with relative motions: from A_i X = Z B_i and
// A_j X = Z B_j,  (A_j^-1 A_i) X = X (B_j^-1 B_i).  By default every pair i < j of used samples forms a motion
// (n(n-1)/2 of them): this keeps the large inter-pose rotations that make the rotation axes well spread, and
// does not depend on the recording order the way consecutive motions do. Motions whose rotation is smaller than
// min_rotation_deg carry little axis information and are dropped; so are motions within (180 - max_rotation_deg)
// of a half turn, where the sign of the rotation axis (and of the quaternion) is not determined by the data.
// Z is then the SE(3) mean of the implied Z_i (average_fixed_transform).
//
// AX = ZB methods (shah, ceres) use the pairs directly and estimate X and Z together.
#include <string>
#include <vector>

#include "pickopt/calibration/handeye.hpp"

namespace pickopt::calibration {

/// Options shared by the AX = XB methods: which relative motions are formed.
struct MotionOptions {
  std::string motions = "all";     ///< "all" pairs i < j, "consecutive" (i, i+1), or "first" (0, i) as camodocal's ROS node does
  double min_rotation_deg = 5.0;   ///< drop motions whose robot or camera rotation is smaller
  double max_rotation_deg = 175.0; ///< drop motions whose robot or camera rotation is larger (axis sign ambiguous)
};

/// One relative motion A X = X B between used samples i and j.
struct RelativeMotion {
  Eigen::Isometry3d A;
  Eigen::Isometry3d B;
  std::size_t i = 0, j = 0;
};
/// The motions selected by `options` among the used pairs; throws InfeasibleError when fewer than 2 remain.
std::vector<RelativeMotion> relative_motions(const HandEyeProblem& problem, const std::vector<bool>& use,
                                             const MotionOptions& options);

/// Translation of X from (R_A - I) t_X = R_X t_B - t_A stacked over the motions (Tsai & Lenz 1989, step 2;
/// Park & Martin 1994 use the same system). Throws InfeasibleError when the rotation axes are all parallel.
Eigen::Vector3d solve_translation_axxb(const std::vector<RelativeMotion>& motions, const Eigen::Matrix3d& R_X);

/// Tsai–Lenz: modified Rodrigues vectors P = 2 sin(theta/2) n, skew(P_A + P_B) P' = P_B - P_A for the Gibbs vector
/// P' = tan(theta_X/2) n_X (Tsai & Lenz 1989, step 1). P' diverges when X turns by 180 degrees, so the system is
/// re-centred: solved for X~ = C^T X with motions (C^T R_A C, R_B), C the previous estimate, until |theta_X~| <= 90 deg.
struct TsaiLenz {
  struct Options : MotionOptions {};
  static constexpr const char* name = "tsai";
  static constexpr const char* summary = "Tsai-Lenz 1989: modified Rodrigues rotation, then linear translation (AX=XB)";
  static const OptionTable<Options>& options_table();
  Options options;
  HandEyeEstimate estimate(const HandEyeProblem& problem, const std::vector<bool>& use) const;
};

/// Park–Martin: rotation logs alpha = log R_A, beta = log R_B; R_X = argmin sum |R beta - alpha|^2, i.e.
/// (M^T M)^-1/2 M^T with M = sum beta alpha^T (Park & Martin 1994), computed by SVD with a det +1 correction.
struct ParkMartin {
  struct Options : MotionOptions {};
  static constexpr const char* name = "park";
  static constexpr const char* summary = "Park-Martin 1994: rotation logs and orthogonal Procrustes, then linear translation (AX=XB)";
  static const OptionTable<Options>& options_table();
  Options options;
  HandEyeEstimate estimate(const HandEyeProblem& problem, const std::vector<bool>& use) const;
};

/// Daniilidis: unit dual quaternions, the 6x8 block per motion [a - b, [a + b]x, 0, 0; a' - b', [a' + b']x, a - b,
/// [a + b]x] stacked and solved by SVD with the two unit/orthogonality constraints (Daniilidis 1999). Quaternion
/// signs are aligned by taking each motion's rotation quaternion with w >= 0, so the scalar parts of a and b
/// agree (both cos(theta/2)); motions near a half turn, where w ~ 0 leaves the sign open, are dropped.
struct Daniilidis {
  struct Options : MotionOptions {};
  static constexpr const char* name = "daniilidis";
  static constexpr const char* summary = "Daniilidis 1999: dual quaternions, rotation and translation together (AX=XB)";
  static const OptionTable<Options>& options_table();
  Options options;
  HandEyeEstimate estimate(const HandEyeProblem& problem, const std::vector<bool>& use) const;
};

/// Shah: R_A R_X = R_Z R_B as [I (x) R_A, -(R_B^T (x) I)] [vec R_X; vec R_Z] = 0, null vector by SVD, scaled to
/// det +1 and projected onto SO(3); then [R_A, -I][t_X; t_Z] = R_Z t_B - t_A by least squares (Shah 2013).
struct Shah {
  struct Options {};
  static constexpr const char* name = "shah";
  static constexpr const char* summary = "Shah 2013: AX=ZB closed form, Kronecker product null space and linear translation";
  static const OptionTable<Options>& options_table();
  Options options;
  HandEyeEstimate estimate(const HandEyeProblem& problem, const std::vector<bool>& use) const;
};

/// Joint refinement of X and Z on SE(3) (unit quaternions on Ceres' EigenQuaternionManifold, translations in R^3):
/// per pair the 6-vector [log(R_(ZB)^T R_(AX)) / sigma_rotation, (t_(AX) - t_(ZB)) / sigma_translation] under a robust
/// loss whose scale is in those sigma units. Starts from park (Z by averaging) or shah.
struct CeresRefinement {
  struct Options {
    std::string init = "park";
    std::string loss = "huber";
    double loss_scale = 3.0;              ///< in units of the normalised residual
    double sigma_rotation_deg = 0.2;
    double sigma_translation_m = 0.002;
    int max_iterations = 200;
  };
  static constexpr const char* name = "ceres";
  static constexpr const char* summary = "Ceres joint robust refinement of X and Z on SE(3) (AX=ZB), from park or shah";
  static const OptionTable<Options>& options_table();
  Options options;
  HandEyeEstimate estimate(const HandEyeProblem& problem, const std::vector<bool>& use) const;
};

}  // namespace pickopt::calibration
