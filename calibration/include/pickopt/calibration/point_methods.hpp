#pragma once
// Point-pair eye-to-hand methods for p_base = R p_cam + t (Zhang et al. 2024, §3.3). Each method is a small
// value type following the one registry convention of core/registry.hpp:  static constexpr kName, kSummary (and
// optionally kMinPairs);  struct Options with in-class defaults and static const OptionTable<Options>& table()
// declaring them once (optional validate() for rules between options);  explicit M(Options), which validates;  and
// one call
//   PointFit fit(const PointPairs& pairs) const.
// The registry (point_method_registry / make_point_method / point_methods) builds them by name from settings; the
// pipeline in point_calibration.hpp adds outlier handling and diagnostics around any of them. See calibration/README.md.
#include <Eigen/Core>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "pickopt/calibration/point_pairs.hpp"
#include "pickopt/core/errors.hpp"
#include "pickopt/core/options.hpp"
#include "pickopt/core/registry.hpp"

namespace pickopt::calibration {

/// Uncertainty of a 6-DoF estimate. Order (ωx, ωy, ωz [rad], tx, ty, tz [m]); ω is a small rotation about the
/// base-frame axes applied on the left (R_true ≈ Exp(ω) R), t the translation in the base frame.
struct PoseCovariance {
  Eigen::Matrix<double, 6, 6> matrix = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Vector3d rotation_deg = Eigen::Vector3d::Zero();    ///< 1-σ about base x, y, z
  Eigen::Vector3d translation_mm = Eigen::Vector3d::Zero();  ///< 1-σ along base x, y, z
  double variance_factor = 1;  ///< σ² that scaled (JᵀJ)⁻¹: a-posteriori (no noise given) or σ_ref² (noise given)
  std::string source;          ///< how it was obtained, e.g. "ceres::Covariance (DENSE_SVD)"
};

/// One fit of one method on a set of pairs.
struct PointFit {
  Eigen::Matrix3d A = Eigen::Matrix3d::Identity();  ///< the rotation; affine-ls: the raw 3x3 block
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  bool converged = true;
  int iterations = 0;
  std::string termination = "closed form";
  std::optional<PoseCovariance> covariance;
  std::map<std::string, double> diagnostics;  ///< method-specific numbers, e.g. affine_orthogonality
  std::vector<std::string> warnings;
};

/// Fewest pairs method M accepts: M::kMinPairs when declared, else 3 (a rotation and a translation).
template <class M>
constexpr std::size_t point_method_min_pairs() {
  if constexpr (requires { M::kMinPairs; }) return M::kMinPairs;
  else return 3;
}

/// Type-erased method (pagmo style): any value type with the members listed at the top of this file.
class PointMethod {
 public:
  template <class M>
  explicit PointMethod(M method) : self_(std::make_shared<const Model<M>>(std::move(method))) {}
  PointFit fit(const PointPairs& pairs) const { return self_->fit(pairs); }
  const std::string& name() const { return self_->name; }
  std::size_t min_pairs() const { return self_->min_pairs; }
  /// Option values as key -> text (for result rows).
  const std::map<std::string, std::string>& option_values() const { return self_->values; }

 private:
  struct Concept {
    std::string name;
    std::size_t min_pairs = 3;
    std::map<std::string, std::string> values;
    virtual ~Concept() = default;
    virtual PointFit fit(const PointPairs& pairs) const = 0;
  };
  template <class M>
  struct Model final : Concept {
    explicit Model(M m) : method(std::move(m)) {
      name = M::kName;
      min_pairs = point_method_min_pairs<M>();
      values = M::Options::table().values(method.options);
    }
    PointFit fit(const PointPairs& pairs) const override { return method.fit(pairs); }
    M method;
  };
  std::shared_ptr<const Concept> self_;
};

/// Zhang et al. 2024 §3.3, eq. 24: the 12 affine parameters (3x3 block r11..r33 and a, b, c) by ordinary least
/// squares. The block is not constrained to a rotation; diagnostics report ‖AᵀA − I‖_F and det A.
struct AffineLs {
  static constexpr const char* kName = "affine-ls";
  static constexpr const char* kSummary = "Zhang et al. 2024 eq. 24: 12-parameter affine ordinary least squares";
  static constexpr std::size_t kMinPairs = 4;
  struct Options {
    static const OptionTable<Options>& table();
  };
  AffineLs() = default;
  explicit AffineLs(Options o) : options(validated(std::move(o))) {}
  Options options;
  PointFit fit(const PointPairs& pairs) const;
};

/// Closed-form least squares over rotations (Kabsch / Umeyama without scale), det +1 enforced.
struct RigidSvd {
  static constexpr const char* kName = "rigid-svd";
  static constexpr const char* kSummary = "closed-form least squares over rotations (Kabsch/Umeyama SVD)";
  struct Options {
    static const OptionTable<Options>& table();
  };
  RigidSvd() = default;
  explicit RigidSvd(Options o) : options(validated(std::move(o))) {}
  Options options;
  PointFit fit(const PointPairs& pairs) const;
};

/// Refinement on SE(3) with Ceres: quaternion on ceres::EigenQuaternionManifold plus translation, a robust
/// loss on each pair's 3-D residual, optional per-axis camera-frame noise, and ceres::Covariance.
struct CeresSe3 {
  static constexpr const char* kName = "ceres";
  static constexpr const char* kSummary = "SE(3) refinement with robust loss and covariance (Ceres)";
  struct Options {
    std::string loss = "none";  ///< none | huber | cauchy | soft-l1
    double loss_scale_m = 0.01;
    double sigma_x_m = 0;  ///< camera-frame noise per axis; all 0 = isotropic, unknown level
    double sigma_y_m = 0;
    double sigma_z_m = 0;
    bool covariance = true;
    int max_iterations = 100;
    static const OptionTable<Options>& table();
    void validate() const;  ///< per-axis sigmas: all three > 0 or all three 0
  };
  CeresSe3() = default;
  explicit CeresSe3(Options o) : options(validated(std::move(o))) {}
  Options options;
  PointFit fit(const PointPairs& pairs) const;
};

/// The constrained NLP min Σ‖A p_c + t − p_b‖² s.t. AᵀA = I (6 equalities), det A > 0, with Ipopt and exact
/// gradient, constraint Jacobian and Hessian of the Lagrangian; started from the projected affine solution.
struct IpoptOrthogonal {
  static constexpr const char* kName = "ipopt";
  static constexpr const char* kSummary = "constrained NLP (A^T A = I, det A > 0) with Ipopt, exact derivatives";
  struct Options {
    double tol = 1e-12;
    int max_iter = 500;
    std::string hessian = "exact";  ///< exact | limited-memory
    std::string start = "affine";   ///< affine (projected affine-ls) | identity
    static const OptionTable<Options>& table();
  };
  IpoptOrthogonal() = default;
  explicit IpoptOrthogonal(Options o) : options(validated(std::move(o))) {}
  Options options;
  PointFit fit(const PointPairs& pairs) const;
};

/// The same NLP as `ipopt` through NLopt: SLSQP, or AUGLAG with an L-BFGS inner solver.
struct NloptOrthogonal {
  static constexpr const char* kName = "nlopt";
  static constexpr const char* kSummary = "constrained NLP (A^T A = I) with NLopt SLSQP or AUGLAG+L-BFGS";
  struct Options {
    std::string algorithm = "slsqp";  ///< slsqp | auglag-lbfgs
    double xtol_rel = 1e-12;
    double constraint_tol = 1e-12;
    int max_evaluations = 20000;
    std::string start = "affine";  ///< affine | identity
    static const OptionTable<Options>& table();
  };
  NloptOrthogonal() = default;
  explicit NloptOrthogonal(Options o) : options(validated(std::move(o))) {}
  Options options;
  PointFit fit(const PointPairs& pairs) const;
};

/// The point-pair methods by name; the extra of each entry is its minimum number of pairs.
using PointMethodRegistry = Registry<PointMethod, std::size_t>;
/// Every method shipped with pickopt, in registration order (point_registry.cpp: one line per method).
const PointMethodRegistry& point_method_registry();

/// What a listing shows of one method (PointMethodRegistry::Info with its extra named).
struct PointMethodInfo {
  std::string name;
  std::string summary;
  std::size_t min_pairs = 3;
  std::vector<OptionInfo> options;
};

/// The registered point-pair methods, in registration order.
std::vector<PointMethodInfo> point_methods();
/// Build a method by name with key=value settings. An unknown name is an InputError at `where` (the location of
/// the name: a descriptor key, a command-line option) listing the registered ones; unknown keys and bad values are
/// InputErrors at the setting's location naming key, value and what is allowed.
PointMethod make_point_method(const std::string& name, const Settings& settings = {},
                              const InputError::Where& where = {"", 0, "method"});

}  // namespace pickopt::calibration
