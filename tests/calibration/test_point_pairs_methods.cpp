// Point-pair methods on synthetic pairs with a known camera pose: accuracy per noise level (Monte Carlo, fixed
// seeds), agreement of the constrained NLPs with the closed form, affine diagnostics, Ceres covariance against
// the empirical spread, and the registry's errors.
#include <gmock/gmock.h>

#include <cctype>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "pickopt/calibration/point_calibration.hpp"
#include "pickopt/core/errors.hpp"
#include "pickopt_test.hpp"
#include "point_pair_fixtures.hpp"

namespace pickopt::calibration {
namespace {

using ::testing::HasSubstr;
using test::camera_truth;
using test::centroid_error_m;
using test::request;
using test::rotation_error_deg;
using test::set;
using test::synthetic;

// Every registered method: the property tests below iterate the registry, so a new method cannot skip them.
const std::vector<std::string> kMethods = point_method_registry().name_list();

std::string param_name(std::string s) {
  for (char& ch : s)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return s;
}

class EveryPointMethod : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryPointMethod, NoiseFreePairsGiveTheExactTransform) {
  const std::string m = GetParam();
  const auto s = synthetic(1, 0.0);
  const PointCalibration r = calibrate_points(s.pairs, request(m));
  EXPECT_LT(rotation_error_deg(r), 1e-6) << m;
  EXPECT_LT((r.t - camera_truth().translation()).norm(), 1e-8) << m;
  EXPECT_LT(r.rms_m, 1e-8) << m;
  EXPECT_TRUE(test::is_rotation(r.rotation, 1e-9)) << m;
  EXPECT_TRUE(r.converged) << m << ": " << r.termination;
  EXPECT_EQ(r.method, m);
}

TEST_P(EveryPointMethod, DeclaresEachOptionWithDocAndADefaultThatRoundTrips) {
  const std::string m = GetParam();
  const auto& info = point_method_registry().info(m);
  EXPECT_FALSE(info.summary.empty());
  EXPECT_GE(info.extra, 3u) << m << ": min_pairs";
  Settings defaults;
  for (const auto& o : info.options) {
    EXPECT_FALSE(o.doc.empty()) << m << "." << o.name;
    defaults.push_back(set(o.name, o.default_value));
  }
  const PointMethod built = make_point_method(m, defaults);  // the listed defaults are accepted as settings
  EXPECT_EQ(built.name(), m);
  EXPECT_EQ(built.min_pairs(), info.extra);
  EXPECT_EQ(built.option_values().size(), info.options.size());
  for (const auto& o : info.options) EXPECT_EQ(built.option_values().at(o.name), o.default_value) << m << "." << o.name;
  EXPECT_THROW(make_point_method(m, {set("no_such_option", "1")}), InputError);
}

TEST_P(EveryPointMethod, CollinearPointsAreRefusedNamingTheLine) {
  const std::string m = GetParam();
  auto s = synthetic(6, 0.0, 0, 10);
  for (Eigen::Index i = 0; i < s.pairs.camera.cols(); ++i)
    s.pairs.camera.col(i) = Eigen::Vector3d(0.1, 0.0, 0.8) + 0.05 * static_cast<double>(i) * Eigen::Vector3d(1, 0, 0.1);
  s.pairs.base = camera_truth() * s.pairs.camera;
  try {
    calibrate_points(s.pairs, request(m));
    FAIL() << m;
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("collinear")) << m;
    EXPECT_THAT(e.what(), HasSubstr("camera x")) << m;
  }
}

INSTANTIATE_TEST_SUITE_P(Registry, EveryPointMethod, ::testing::ValuesIn(kMethods),
                         [](const auto& tp) { return param_name(tp.param); });

TEST(PointMethods, RegistryListsEveryMethodWithOptions) {
  const auto list = point_methods();
  std::vector<std::string> names;
  for (const auto& m : list) {
    names.push_back(m.name);
    EXPECT_FALSE(m.summary.empty());
    for (const auto& o : m.options) EXPECT_FALSE(o.doc.empty()) << m.name << "." << o.name;
  }
  EXPECT_EQ(names, (std::vector<std::string>{"affine-ls", "rigid-svd", "ceres", "ipopt", "nlopt"}));
  const auto ceres = std::find_if(list.begin(), list.end(), [](const auto& m) { return m.name == "ceres"; });
  ASSERT_NE(ceres, list.end());
  EXPECT_EQ(ceres->options.front().name, "loss");
  EXPECT_EQ(ceres->options.front().allowed, "none|huber|cauchy|soft-l1");
  EXPECT_EQ(list.front().min_pairs, 4u);  // affine-ls: 12 unknowns, 3 equations per pair
}

// Monte Carlo: 40 fixed seeds per noise level. Tolerances: for 20 pairs spread over 0.6 x 0.4 x 0.6 m the median
// rotation error is about 0.1 deg per mm of noise (measured 0.098) and the centroid error about 0.35 sigma
// (sigma * sqrt(3 / n) times the chi(3) median); the bounds leave ~50 % margin.
TEST(PointMethods, MonteCarloAccuracyScalesWithNoise) {
  for (double noise_mm : {0.5, 2.0, 5.0}) {
    for (const auto& m : kMethods) {
      std::vector<double> rot, cen;
      for (std::uint64_t seed = 0; seed < 40; ++seed) {
        const auto s = synthetic(100 + seed, noise_mm * 1e-3);
        const PointCalibration r = calibrate_points(s.pairs, request(m));
        rot.push_back(rotation_error_deg(r));
        cen.push_back(centroid_error_m(r, s.pairs));
        ASSERT_TRUE(r.converged) << m << " seed " << seed << ": " << r.termination;
      }
      EXPECT_LT(test::median(rot), 0.15 * noise_mm) << m << " at " << noise_mm << " mm";
      EXPECT_LT(test::median(cen), 0.55e-3 * noise_mm) << m << " at " << noise_mm << " mm";
      EXPECT_GT(test::median(rot), 0.03 * noise_mm) << m << ": implausibly good, is the noise applied?";
    }
  }
}

TEST(PointMethods, ConstrainedNlpsAgreeWithTheClosedFormOnNoisyData) {
  const std::vector<std::pair<std::string, Settings>> nlps{
      {"ipopt", {}},
      {"ipopt", {set("start", "identity")}},
      {"nlopt", {}},
      {"nlopt", {set("algorithm", "auglag-lbfgs")}},
      {"nlopt", {set("start", "identity")}},
      {"ceres", {}},
  };
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    const auto s = synthetic(200 + seed, 0.002);
    const PointCalibration ref = calibrate_points(s.pairs, request("rigid-svd"));
    for (const auto& [m, settings] : nlps) {
      const PointCalibration r = calibrate_points(s.pairs, request(m, settings));
      const std::string what = m + (settings.empty() ? "" : " " + settings[0].key + "=" + settings[0].value);
      EXPECT_LT((r.R - ref.R).cwiseAbs().maxCoeff(), 1e-6) << what << " seed " << seed << ": " << r.termination;
      EXPECT_LT((r.t - ref.t).cwiseAbs().maxCoeff(), 1e-6) << what << " seed " << seed;
      EXPECT_GT(r.R.determinant(), 0) << what;
      EXPECT_TRUE(r.converged) << what << ": " << r.termination;
    }
  }
}

TEST(PointMethods, IpoptExactHessianConvergesInFewIterationsFromFarAway) {
  // From the identity (a rotation ~130 deg away) Newton steps with the exact Hessian of the Lagrangian need few
  // iterations; a wrong Hessian would show here as many more (or a failure).
  const auto s = synthetic(5, 0.002);
  const PointCalibration r = calibrate_points(s.pairs, request("ipopt", {set("start", "identity")}));
  EXPECT_EQ(r.termination, "Solve_Succeeded");
  EXPECT_LE(r.iterations, 40);
  EXPECT_LT(r.diagnostics.at("stationarity"), 1e-8);
  EXPECT_LT(r.diagnostics.at("constraint_violation"), 1e-9);
}

TEST(PointMethods, AffineLsReportsHowFarItsBlockIsFromARotation) {
  const auto clean = synthetic(3, 0.0);
  const PointCalibration exact = calibrate_points(clean.pairs, request("affine-ls"));
  EXPECT_LT(exact.diagnostics.at("affine_orthogonality"), 1e-9);
  const auto noisy = synthetic(3, 0.005);
  const PointCalibration r = calibrate_points(noisy.pairs, request("affine-ls"));
  const double ortho = (r.R.transpose() * r.R - Eigen::Matrix3d::Identity()).norm();
  EXPECT_NEAR(r.diagnostics.at("affine_orthogonality"), ortho, 1e-12);
  EXPECT_GT(ortho, 1e-3);  // 5 mm noise leaks into scale and shear of the 12-parameter fit
  EXPECT_FALSE(test::is_rotation(r.R, 1e-4));  // R is the raw block
  EXPECT_TRUE(test::is_rotation(r.rotation, 1e-12));  // and its nearest rotation is reported as well
  EXPECT_NEAR(r.diagnostics.at("affine_det"), r.R.determinant(), 1e-12);
  // OLS over 12 parameters fits at least as well as any rigid transform.
  const PointCalibration rigid = calibrate_points(noisy.pairs, request("rigid-svd"));
  EXPECT_LE(r.rms_m, rigid.rms_m + 1e-15);
}

TEST(PointMethods, AffineLsNeedsFourNonCoplanarPairs) {
  auto s = synthetic(4, 0.0, 0, 3);
  EXPECT_THROW(calibrate_points(s.pairs, request("affine-ls")), InputError);
  EXPECT_NO_THROW(calibrate_points(s.pairs, request("rigid-svd")));
  // Coplanar camera points (z = 1 m plane): the affine block is undetermined along the normal.
  auto p = synthetic(4, 0.0, 0, 12);
  p.pairs.camera.row(2).setConstant(1.0);
  p.pairs.base = camera_truth() * p.pairs.camera;
  try {
    calibrate_points(p.pairs, request("affine-ls"));
    FAIL();
  } catch (const InfeasibleError& e) {
    EXPECT_THAT(e.what(), HasSubstr("camera z"));
  }
  const PointCalibration r = calibrate_points(p.pairs, request("rigid-svd"));
  EXPECT_LT(rotation_error_deg(r), 1e-6);
  ASSERT_FALSE(r.warnings.empty());
  EXPECT_THAT(r.warnings.front(), HasSubstr("nearly coplanar"));
  EXPECT_THAT(r.warnings.front(), HasSubstr("camera z"));
}

TEST(PointMethods, NearlyCollinearPointsAreAcceptedWithAWarning) {
  auto s = synthetic(6, 0.0, 0, 10);
  for (Eigen::Index i = 0; i < s.pairs.camera.cols(); ++i)
    s.pairs.camera.col(i) = Eigen::Vector3d(0.1, 0.02 * (i % 2), 0.8) + 0.05 * static_cast<double>(i) * Eigen::Vector3d(1, 0, 0);
  s.pairs.base = camera_truth() * s.pairs.camera;
  const PointCalibration r = calibrate_points(s.pairs, request("rigid-svd"));
  ASSERT_FALSE(r.warnings.empty());
  EXPECT_THAT(r.warnings.front(), HasSubstr("nearly collinear"));
  EXPECT_THAT(r.warnings.front(), HasSubstr("camera x"));
  EXPECT_LT(rotation_error_deg(r), 1e-6);
}

Eigen::Vector3d rotation_error_vector(const Eigen::Matrix3d& estimate) {
  // Left perturbation in the base frame, as PoseCovariance defines it: R_true = Exp(w) R_est.
  const Eigen::AngleAxisd aa(camera_truth().linear() * estimate.transpose());
  return aa.angle() * aa.axis();
}

// The 1-sigma of ceres::Covariance against the spread of the estimates over 200 noisy data sets.
void expect_covariance_matches_spread(const Eigen::Vector3d& noise_axes, const Settings& settings, const char* what) {
  constexpr int kTrials = 200;
  std::vector<Eigen::Vector3d> rot, tr;
  Eigen::Vector3d predicted_rot_deg = Eigen::Vector3d::Zero(), predicted_t_mm = Eigen::Vector3d::Zero();
  for (int k = 0; k < kTrials; ++k) {
    const auto s = synthetic(1000 + static_cast<std::uint64_t>(k), 0.002, 0, 20, 0.05, noise_axes);
    const PointCalibration r = calibrate_points(s.pairs, request("ceres", settings));
    ASSERT_TRUE(r.covariance.has_value()) << what;
    predicted_rot_deg += r.covariance->rotation_deg / kTrials;
    predicted_t_mm += r.covariance->translation_mm / kTrials;
    rot.push_back(rotation_error_vector(r.R));
    tr.push_back(r.t - camera_truth().translation());
    // The 6x6 is symmetric positive definite and its diagonal gives the reported sigmas.
    const auto& c = r.covariance->matrix;
    ASSERT_LT((c - c.transpose()).cwiseAbs().maxCoeff(), 1e-12 * c.cwiseAbs().maxCoeff());
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eig(c);
    ASSERT_GT(eig.eigenvalues().minCoeff(), 0);
    ASSERT_NEAR(std::sqrt(c(4, 4)) * 1e3, r.covariance->translation_mm.y(), 1e-9);
  }
  for (int a = 0; a < 3; ++a) {
    double sr = 0, st = 0;
    for (int k = 0; k < kTrials; ++k) {
      sr += rot[static_cast<std::size_t>(k)][a] * rot[static_cast<std::size_t>(k)][a];
      st += tr[static_cast<std::size_t>(k)][a] * tr[static_cast<std::size_t>(k)][a];
    }
    const double empirical_rot_deg = std::sqrt(sr / kTrials) * 180 / M_PI;
    const double empirical_t_mm = std::sqrt(st / kTrials) * 1e3;
    EXPECT_NEAR(predicted_rot_deg[a] / empirical_rot_deg, 1.0, 0.3)
        << what << " axis " << a << ": predicted " << predicted_rot_deg[a] << " deg, empirical " << empirical_rot_deg;
    EXPECT_NEAR(predicted_t_mm[a] / empirical_t_mm, 1.0, 0.3)
        << what << " axis " << a << ": predicted " << predicted_t_mm[a] << " mm, empirical " << empirical_t_mm;
  }
}

TEST(CeresCovariance, MatchesTheEmpiricalSpreadWithIsotropicNoise) {
  expect_covariance_matches_spread(Eigen::Vector3d::Ones(), {}, "isotropic, level estimated");
}

TEST(CeresCovariance, MatchesTheEmpiricalSpreadWithGivenDepthNoise) {
  // Depth (camera z) three times noisier than x, y; sigmas given, so the covariance is not rescaled.
  expect_covariance_matches_spread(Eigen::Vector3d(1, 1, 3),
                                   {set("sigma_x_m", "0.002"), set("sigma_y_m", "0.002"), set("sigma_z_m", "0.006")},
                                   "per-axis sigmas given");
}

TEST(CeresCovariance, WeightingTheNoisyDepthAxisImprovesTheEstimate) {
  std::vector<double> plain, weighted;
  for (std::uint64_t seed = 0; seed < 60; ++seed) {
    const auto s = synthetic(3000 + seed, 0.001, 0, 20, 0.05, Eigen::Vector3d(1, 1, 8));
    plain.push_back(rotation_error_deg(calibrate_points(s.pairs, request("ceres"))));
    weighted.push_back(rotation_error_deg(calibrate_points(
        s.pairs, request("ceres", {set("sigma_x_m", "0.001"), set("sigma_y_m", "0.001"), set("sigma_z_m", "0.008")}))));
  }
  EXPECT_LT(test::median(weighted), 0.8 * test::median(plain));
}

TEST(CeresCovariance, CanBeSwitchedOffAndNeedsAllThreeSigmas) {
  const auto s = synthetic(9, 0.002);
  EXPECT_FALSE(calibrate_points(s.pairs, request("ceres", {set("covariance", "false")})).covariance.has_value());
  EXPECT_FALSE(calibrate_points(s.pairs, request("rigid-svd")).covariance.has_value());
  EXPECT_THROW(calibrate_points(s.pairs, request("ceres", {set("sigma_z_m", "0.004")})), InputError);
}

TEST(PointMethodRegistry, UnknownNamesAndOptionsAreInputErrors) {
  const auto s = synthetic(10, 0.001);
  try {
    calibrate_points(s.pairs, request("svd"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("unknown point-pair calibration method"));
    EXPECT_THAT(e.what(), HasSubstr("affine-ls, rigid-svd, ceres, ipopt, nlopt"));
  }
  try {
    make_point_method("ceres", {set("los", "huber")});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("unknown option"));
    EXPECT_THAT(e.what(), HasSubstr("loss_scale_m"));
  }
  EXPECT_THROW(make_point_method("ceres", {set("loss", "tukey")}), InputError);
  EXPECT_THROW(make_point_method("ceres", {set("loss_scale_m", "-0.01")}), InputError);
  EXPECT_THROW(make_point_method("nlopt", {set("algorithm", "cobyla")}), InputError);
  EXPECT_THROW(make_point_method("ipopt", {set("max_iter", "0")}), InputError);
  EXPECT_THROW(make_point_method("rigid-svd", {set("anything", "1")}), InputError);
  const PointMethod m = make_point_method("ceres", {set("loss", "huber"), set("loss_scale_m", "0.004")});
  EXPECT_EQ(m.option_values().at("loss"), "huber");
  EXPECT_EQ(m.option_values().at("loss_scale_m"), "0.004");
  // The location of an unknown name is the caller's (no flag name in the library), with a did-you-mean.
  try {
    make_point_method("rigid-sdv", {}, {"command line", 0, "--method"});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().key, "--method");
    EXPECT_THAT(e.what(), HasSubstr("did you mean 'rigid-svd'?"));
  }
  try {
    make_point_method("svd");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().key, "method");
    EXPECT_EQ(e.where().file, "");
  }
}

// "A method built directly from its options struct is validated too."
TEST(PointMethodRegistry, AMethodBuiltDirectlyFromBadOptionsThrows) {
  EXPECT_THROW(static_cast<void>(CeresSe3(CeresSe3::Options{.loss = "tukey"})), InputError);
  EXPECT_THROW(static_cast<void>(CeresSe3(CeresSe3::Options{.loss_scale_m = -0.01})), InputError);
  EXPECT_THROW(static_cast<void>(CeresSe3(CeresSe3::Options{.sigma_z_m = 0.004})), InputError);  // validate(): all three
  EXPECT_THROW(static_cast<void>(IpoptOrthogonal(IpoptOrthogonal::Options{.max_iter = 0})), InputError);
  EXPECT_THROW(static_cast<void>(NloptOrthogonal(NloptOrthogonal::Options{.algorithm = "cobyla"})), InputError);
  EXPECT_NO_THROW(static_cast<void>(CeresSe3(CeresSe3::Options{.sigma_x_m = 0.001, .sigma_y_m = 0.001, .sigma_z_m = 0.004})));
  const PointMethod direct(RigidSvd(RigidSvd::Options{}));
  EXPECT_LT((direct.fit(synthetic(2, 0.0).pairs).t - camera_truth().translation()).norm(), 1e-9);
}

}  // namespace
}  // namespace pickopt::calibration
