// Hand–eye pipeline shared by every method: canonical form, relative motions, SE(3) averaging, per-pair
// deviations, the k*MAD inlier mask with refits, and the method registry (one line per method).
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <numeric>

#include "pickopt/calibration/handeye.hpp"
#include "pickopt/calibration/handeye_methods.hpp"

namespace pickopt::calibration {
namespace {

constexpr double kDegPerRad = 180.0 / M_PI;

double median(std::vector<double> v) {
  const std::size_t n = v.size();
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(n / 2), v.end());
  const double hi = v[n / 2];
  if (n % 2) return hi;
  return 0.5 * (hi + *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(n / 2)));
}

/// median + k * 1.4826 * MAD (the MAD scaled to a normal sigma), never below `floor`.
double robust_threshold(const std::vector<double>& d, double k, double floor) {
  const double med = median(d);
  std::vector<double> dev(d.size());
  for (std::size_t i = 0; i < d.size(); ++i) dev[i] = std::abs(d[i] - med);
  return std::max(floor, med + k * 1.4826 * median(dev));
}

std::string option_names(const std::vector<OptionInfo>& options) {
  std::string s;
  for (const auto& o : options) s += (s.empty() ? "" : ", ") + o.name;
  return s.empty() ? std::string("(this one takes no options)") : s;
}

}  // namespace

HandEyeSetup parse_handeye_setup(const std::string& text, const InputError::Where& where) {
  if (text == "eye-in-hand") return HandEyeSetup::EyeInHand;
  if (text == "eye-to-hand") return HandEyeSetup::EyeToHand;
  throw InputError(where, text, "unknown hand-eye setup", "eye-in-hand|eye-to-hand");
}

std::string to_string(HandEyeSetup setup) { return setup == HandEyeSetup::EyeInHand ? "eye-in-hand" : "eye-to-hand"; }

HandEyeProblem canonical_problem(const std::vector<PosePair>& pairs, HandEyeSetup setup) {
  HandEyeProblem p;
  for (const auto& s : pairs) {
    p.A.push_back(setup == HandEyeSetup::EyeInHand ? s.flange_in_base : s.flange_in_base.inverse());
    p.B.push_back(s.marker_in_camera.inverse());
  }
  return p;
}

Eigen::Matrix3d nearest_rotation(const Eigen::Matrix3d& m) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  d(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
  return svd.matrixU() * d * svd.matrixV().transpose();
}

double rotation_angle(const Eigen::Matrix3d& r) {
  // atan2(|sin|, cos) from the skew part and the trace: accurate at both ends, unlike acos((tr - 1) / 2).
  const Eigen::Vector3d s(r(2, 1) - r(1, 2), r(0, 2) - r(2, 0), r(1, 0) - r(0, 1));
  const double sin_part = 0.5 * s.norm();
  const double cos_part = 0.5 * (r.trace() - 1.0);
  if (cos_part < -0.9) {
    // Near a half turn the skew part vanishes; use the quaternion, whose w is accurate there.
    const Eigen::Quaterniond q(r);
    return 2.0 * std::atan2(q.vec().norm(), std::abs(q.w()));
  }
  return std::atan2(sin_part, cos_part);
}

Eigen::Isometry3d average_fixed_transform(const HandEyeProblem& problem, const Eigen::Isometry3d& X,
                                          const std::vector<bool>& use) {
  Eigen::Matrix3d sum_r = Eigen::Matrix3d::Zero();
  Eigen::Vector3d sum_t = Eigen::Vector3d::Zero();
  std::size_t n = 0;
  for (std::size_t i = 0; i < problem.size(); ++i) {
    if (!use[i]) continue;
    const Eigen::Isometry3d zi = problem.A[i] * X * problem.B[i].inverse();
    sum_r += zi.linear();
    sum_t += zi.translation();
    ++n;
  }
  Eigen::Isometry3d z = Eigen::Isometry3d::Identity();
  if (n == 0) return z;
  z.linear() = nearest_rotation(sum_r);
  z.translation() = sum_t / static_cast<double>(n);
  return z;
}

void handeye_deviations(const HandEyeProblem& problem, const Eigen::Isometry3d& X, const Eigen::Isometry3d& Z,
                        std::vector<double>& rotation_deg, std::vector<double>& translation_m) {
  rotation_deg.assign(problem.size(), 0.0);
  translation_m.assign(problem.size(), 0.0);
  for (std::size_t i = 0; i < problem.size(); ++i) {
    const Eigen::Isometry3d zi = problem.A[i] * X * problem.B[i].inverse();
    rotation_deg[i] = rotation_angle(Z.linear().transpose() * zi.linear()) * kDegPerRad;
    translation_m[i] = (zi.translation() - Z.translation()).norm();
  }
}

std::vector<RelativeMotion> relative_motions(const HandEyeProblem& problem, const std::vector<bool>& use,
                                             const MotionOptions& options) {
  std::vector<std::size_t> idx;
  for (std::size_t i = 0; i < problem.size(); ++i)
    if (use[i]) idx.push_back(i);
  const double lo = options.min_rotation_deg / kDegPerRad, hi = options.max_rotation_deg / kDegPerRad;
  std::vector<RelativeMotion> out;
  auto add = [&](std::size_t i, std::size_t j) {
    RelativeMotion m{problem.A[j].inverse() * problem.A[i], problem.B[j].inverse() * problem.B[i], i, j};
    const double a = rotation_angle(m.A.linear()), b = rotation_angle(m.B.linear());
    if (std::min(a, b) >= lo && std::max(a, b) <= hi) out.push_back(m);
  };
  if (options.motions == "consecutive") {
    for (std::size_t k = 1; k < idx.size(); ++k) add(idx[k - 1], idx[k]);
  } else if (options.motions == "first") {
    for (std::size_t k = 1; k < idx.size(); ++k) add(idx[0], idx[k]);
  } else {
    for (std::size_t a = 0; a < idx.size(); ++a)
      for (std::size_t b = a + 1; b < idx.size(); ++b) add(idx[a], idx[b]);
  }
  if (out.size() < 2)
    throw InfeasibleError(fmt::format(
        "only {} relative motion(s) with a rotation between {} and {} degrees among {} used pose pairs; AX=XB needs at "
        "least 2 with non-parallel axes (record poses that turn the flange more, or lower min_rotation_deg)",
        out.size(), options.min_rotation_deg, options.max_rotation_deg, idx.size()));
  return out;
}

Eigen::Vector3d solve_translation_axxb(const std::vector<RelativeMotion>& motions, const Eigen::Matrix3d& R_X) {
  // Tsai & Lenz 1989 step 2: (R_A - I) t_X = R_X t_B - t_A, stacked.
  Eigen::MatrixXd M(3 * motions.size(), 3);
  Eigen::VectorXd rhs(3 * motions.size());
  for (std::size_t k = 0; k < motions.size(); ++k) {
    const auto r = static_cast<Eigen::Index>(3 * k);
    M.block<3, 3>(r, 0) = motions[k].A.linear() - Eigen::Matrix3d::Identity();
    rhs.segment<3>(r) = R_X * motions[k].B.translation() - motions[k].A.translation();
  }
  const Eigen::BDCSVD<Eigen::MatrixXd> svd(M, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const auto& s = svd.singularValues();
  if (s(2) < 1e-6 * std::max(1.0, s(0)))
    throw InfeasibleError(fmt::format("the translation of X is not determined: the robot rotation axes are (nearly) "
                                      "parallel (singular values {:.3g}, {:.3g}, {:.3g}); rotate about two different axes",
                                      s(0), s(1), s(2)));
  return svd.solve(rhs);
}

const OptionTable<HandEyeOptions>& handeye_options_table() {
  using T = OptionTable<HandEyeOptions>;
  static const T table = [] {
    T t;
    t.real("outlier_k", &HandEyeOptions::outlier_k, T::open(0), T::closed(T::inf),
           "a pair is an outlier when a deviation exceeds median + k * 1.4826 * MAD")
        .real("min_rotation_threshold_deg", &HandEyeOptions::min_rotation_threshold_deg, T::closed(0), T::closed(180),
              "rotation deviations below this are never outliers (deg)")
        .real("min_translation_threshold_m", &HandEyeOptions::min_translation_threshold_m, T::closed(0), T::closed(T::inf),
              "translation deviations below this are never outliers (m)")
        .boolean("refit", &HandEyeOptions::refit, "refit on the inliers until the mask is stable")
        .integer("max_refits", &HandEyeOptions::max_refits, 0, 100, "at most this many refits");
    return t;
  }();
  return table;
}

const HandEyeMethodRegistry& handeye_method_registry() {
  static const HandEyeMethodRegistry registry = [] {
    HandEyeMethodRegistry r("hand-eye method", "|");
    r.add<TsaiLenz>();
    r.add<ParkMartin>();
    r.add<Daniilidis>();
    r.add<Shah>();
    r.add<CeresRefinement>();
    return r;
  }();
  return registry;
}

std::vector<HandEyeMethodInfo> handeye_methods() {
  std::vector<HandEyeMethodInfo> out;
  for (const auto& m : handeye_method_registry().list()) out.push_back({m.name, m.summary, m.options});
  return out;
}

std::unique_ptr<HandEyeMethod> make_handeye_method(const std::string& name, const Settings& settings,
                                                   const InputError::Where& where) {
  return handeye_method_registry().create(name, settings, where);
}

HandEyeResult calibrate_handeye(const std::vector<PosePair>& pairs, HandEyeSetup setup, const std::string& method_name,
                                const Settings& settings, const InputError::Where& method_where) {
  const auto& info = handeye_method_registry().info(method_name, method_where);
  // Route each setting to the pipeline table or the method's table; a key neither knows is an error naming both.
  Settings common, own;
  const auto pipeline_keys = handeye_options_table().describe();
  for (const auto& s : settings) {
    const bool is_common = std::any_of(pipeline_keys.begin(), pipeline_keys.end(), [&](const OptionInfo& o) { return o.name == s.key; });
    const bool is_own = std::any_of(info.options.begin(), info.options.end(), [&](const OptionInfo& o) { return o.name == s.key; });
    if (is_common) common.push_back(s);
    else if (is_own) own.push_back(s);
    else
      throw InputError(s.where, s.key, "unknown option for hand-eye method '" + method_name + "'",
                       "method: " + option_names(info.options) + "; pipeline: " + handeye_options_table().known_names());
  }
  HandEyeOptions opt;
  handeye_options_table().apply(opt, common);
  const auto method = handeye_method_registry().create(method_name, own, method_where);

  if (pairs.size() < 3)
    throw InputError({"pose pairs", 0, ""}, std::to_string(pairs.size()) + " pair(s)",
                     "too few pose pairs for hand-eye calibration", "at least 3 (10 or more with varied rotations recommended)");
  const HandEyeProblem problem = canonical_problem(pairs, setup);

  HandEyeResult res;
  res.method = method_name;
  res.setup = setup;
  std::vector<bool> use(pairs.size(), true);
  HandEyeEstimate est = method->estimate(problem, use);
  std::vector<bool> mask;
  std::vector<std::vector<bool>> fitted{use};  // masks already fitted: a repeat means the refits cycle
  bool settled = true;
  for (int round = 0;; ++round) {
    handeye_deviations(problem, est.X, est.Z, res.rotation_deviation_deg, res.translation_deviation_m);
    res.rotation_threshold_deg = robust_threshold(res.rotation_deviation_deg, opt.outlier_k, opt.min_rotation_threshold_deg);
    res.translation_threshold_m = robust_threshold(res.translation_deviation_m, opt.outlier_k, opt.min_translation_threshold_m);
    mask.assign(pairs.size(), false);
    for (std::size_t i = 0; i < pairs.size(); ++i)
      mask[i] = res.rotation_deviation_deg[i] <= res.rotation_threshold_deg &&
                res.translation_deviation_m[i] <= res.translation_threshold_m;
    const auto inliers = static_cast<std::size_t>(std::count(mask.begin(), mask.end(), true));
    if (!opt.refit || mask == use || inliers < 3) break;
    if (round >= opt.max_refits || std::find(fitted.begin(), fitted.end(), mask) != fitted.end()) {
      settled = false;
      break;
    }
    use = mask;
    fitted.push_back(mask);
    est = method->estimate(problem, use);
    ++res.refits;
  }
  res.X = est.X;
  res.Z = est.Z;
  res.inliers = mask;
  res.motions_used = est.motions_used;
  res.note = est.note;
  if (!settled)
    res.note += fmt::format("{}the inlier mask did not settle after {} refit(s) (max_refits reached or the masks cycle); the mask "
                            "shown is that of the final estimate",
                            res.note.empty() ? "" : "; ", res.refits);
  double sr = 0, st = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    if (!mask[i]) continue;
    sr += res.rotation_deviation_deg[i] * res.rotation_deviation_deg[i];
    st += res.translation_deviation_m[i] * res.translation_deviation_m[i];
    ++n;
  }
  if (n > 0) {
    res.rotation_spread_deg = std::sqrt(sr / static_cast<double>(n));
    res.translation_spread_m = std::sqrt(st / static_cast<double>(n));
  }
  res.options = method->option_values();
  for (const auto& [k, v] : handeye_options_table().values(opt)) res.options[k] = v;
  return res;
}

}  // namespace pickopt::calibration
