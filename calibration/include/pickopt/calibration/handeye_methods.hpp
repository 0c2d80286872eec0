#pragma once
// The hand–eye methods behind the registry in handeye.hpp. Each follows the one registry convention of
// core/registry.hpp: kName, kSummary, an Options struct (in-class defaults) whose static table() declares those
// options once (and validate() the rules between them), explicit M(Options), which validates, and one estimate()
// call; HandEyeMethodOf<M> supplies the rest of the HandEyeMethod interface.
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
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "pickopt/calibration/handeye.hpp"

namespace pickopt::calibration {

/// Options shared by the AX = XB methods: which relative motions are formed.
struct MotionOptions {
  std::string motions = "all";     ///< "all" pairs i < j, "consecutive" (i, i+1), or "first" (0, i) as camodocal's ROS node does
  double min_rotation_deg = 5.0;   ///< drop motions whose robot or camera rotation is smaller
  double max_rotation_deg = 175.0; ///< drop motions whose robot or camera rotation is larger (axis sign ambiguous)
  void validate() const;           ///< min_rotation_deg < max_rotation_deg
};

/// The HandEyeMethod interface for a method type M with `M::Options options`: option_values() from its table.
template <class M>
struct HandEyeMethodOf : HandEyeMethod {
  std::map<std::string, std::string> option_values() const override {
    return M::Options::table().values(static_cast<const M&>(*this).options);
  }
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
struct TsaiLenz final : HandEyeMethodOf<TsaiLenz> {
  struct Options : MotionOptions {
    static const OptionTable<Options>& table();
  };
  static constexpr const char* kName = "tsai";
  static constexpr const char* kSummary = "Tsai-Lenz 1989: modified Rodrigues rotation, then linear translation (AX=XB)";
  TsaiLenz() = default;
  explicit TsaiLenz(Options o) : options(validated(std::move(o))) {}
  Options options;
  HandEyeEstimate estimate(const HandEyeProblem& problem, const std::vector<bool>& use) const override;
};

/// Park–Martin: rotation logs alpha = log R_A, beta = log R_B; R_X = argmin sum |R beta - alpha|^2, i.e.
/// (M^T M)^-1/2 M^T with M = sum beta alpha^T (Park & Martin 1994), computed by SVD with a det +1 correction.
struct ParkMartin final : HandEyeMethodOf<ParkMartin> {
  struct Options : MotionOptions {
    static const OptionTable<Options>& table();
  };
  static constexpr const char* kName = "park";
  static constexpr const char* kSummary = "Park-Martin 1994: rotation logs and orthogonal Procrustes, then linear translation (AX=XB)";
  ParkMartin() = default;
  explicit ParkMartin(Options o) : options(validated(std::move(o))) {}
  Options options;
  HandEyeEstimate estimate(const HandEyeProblem& problem, const std::vector<bool>& use) const override;
};

/// Daniilidis: unit dual quaternions, the 6x8 block per motion [a - b, [a + b]x, 0, 0; a' - b', [a' + b']x, a - b,
/// [a + b]x] stacked and solved by SVD with the two unit/orthogonality constraints (Daniilidis 1999). Quaternion
/// signs are aligned by taking each motion's rotation quaternion with w >= 0, so the scalar parts of a and b
/// agree (both cos(theta/2)); motions near a half turn, where w ~ 0 leaves the sign open, are dropped.
struct Daniilidis final : HandEyeMethodOf<Daniilidis> {
  struct Options : MotionOptions {
    static const OptionTable<Options>& table();
  };
  static constexpr const char* kName = "daniilidis";
  static constexpr const char* kSummary = "Daniilidis 1999: dual quaternions, rotation and translation together (AX=XB)";
  Daniilidis() = default;
  explicit Daniilidis(Options o) : options(validated(std::move(o))) {}
  Options options;
  HandEyeEstimate estimate(const HandEyeProblem& problem, const std::vector<bool>& use) const override;
};

/// Shah: R_A R_X = R_Z R_B as [I (x) R_A, -(R_B^T (x) I)] [vec R_X; vec R_Z] = 0, null vector by SVD, scaled to
/// det +1 and projected onto SO(3); then [R_A, -I][t_X; t_Z] = R_Z t_B - t_A by least squares (Shah 2013).
struct Shah final : HandEyeMethodOf<Shah> {
  struct Options {
    static const OptionTable<Options>& table();
  };
  static constexpr const char* kName = "shah";
  static constexpr const char* kSummary = "Shah 2013: AX=ZB closed form, Kronecker product null space and linear translation";
  Shah() = default;
  explicit Shah(Options o) : options(validated(std::move(o))) {}
  Options options;
  HandEyeEstimate estimate(const HandEyeProblem& problem, const std::vector<bool>& use) const override;
};

/// Joint refinement of X and Z on SE(3) (unit quaternions on Ceres' EigenQuaternionManifold, translations in R^3):
/// per pair the 6-vector [log(R_(ZB)^T R_(AX)) / sigma_rotation, (t_(AX) - t_(ZB)) / sigma_translation] under a robust
/// loss whose scale is in those sigma units. Starts from park (Z by averaging) or shah.
struct CeresRefinement final : HandEyeMethodOf<CeresRefinement> {
  struct Options {
    std::string init = "park";
    std::string loss = "huber";
    double loss_scale = 3.0;              ///< in units of the normalised residual
    double sigma_rotation_deg = 0.2;
    double sigma_translation_m = 0.002;
    int max_iterations = 200;
    static const OptionTable<Options>& table();
  };
  static constexpr const char* kName = "ceres";
  static constexpr const char* kSummary = "Ceres joint robust refinement of X and Z on SE(3) (AX=ZB), from park or shah";
  CeresRefinement() = default;
  explicit CeresRefinement(Options o) : options(validated(std::move(o))) {}
  Options options;
  HandEyeEstimate estimate(const HandEyeProblem& problem, const std::vector<bool>& use) const override;
};

}  // namespace pickopt::calibration
