// Pose-pair hand–eye calibration on synthetic data with known X and Z (both setups, every method).
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>

#include "pickopt/calibration/handeye.hpp"
#include "pickopt/calibration/handeye_methods.hpp"
#include "pickopt/calibration/handeye_synthetic.hpp"
#include "pickopt_test.hpp"

namespace pc = pickopt::calibration;
using pc::HandEyeSetup;

namespace {

// Every registered method: the property tests iterate the registry, so a new method cannot skip them.
const std::vector<std::string> kMethods = pc::handeye_method_registry().name_list();

std::string param_name(std::string s) {
  for (char& ch : s)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return s;
}
constexpr double kDeg = M_PI / 180.0;

pc::SyntheticHandEyeSpec spec_for(HandEyeSetup setup, double x_angle_rad = 2.0) {
  pc::SyntheticHandEyeSpec s;
  s.setup = setup;
  s.X.linear() = Eigen::AngleAxisd(x_angle_rad, Eigen::Vector3d(0.3, -0.5, 0.8).normalized()).toRotationMatrix();
  s.Z.linear() = Eigen::AngleAxisd(1.0, Eigen::Vector3d(-0.2, 0.9, 0.1).normalized()).toRotationMatrix();
  if (setup == HandEyeSetup::EyeToHand) {  // camera 1.2 m from the base, marker 8 cm off the flange
    s.X.translation() = Eigen::Vector3d(1.2, -0.3, 0.8);
    s.Z.translation() = Eigen::Vector3d(0.01, 0.08, -0.01);
  } else {  // camera 10 cm off the flange, marker on the table
    s.X.translation() = Eigen::Vector3d(0.05, -0.02, 0.1);
    s.Z.translation() = Eigen::Vector3d(0.6, 0.1, -0.05);
  }
  s.pairs = 20;
  return s;
}

std::string name(HandEyeSetup s) { return pc::to_string(s); }

}  // namespace

class HandEyeExact : public ::testing::TestWithParam<std::tuple<std::string, HandEyeSetup>> {};

TEST_P(HandEyeExact, RecoversXAndZToRoundOff) {
  const auto& [method, setup] = GetParam();
  pickopt::Rng rng(7, 1);
  const auto spec = spec_for(setup);
  const auto pairs = pc::make_synthetic_pose_pairs(spec, rng);
  const auto r = pc::calibrate_handeye(pairs, setup, method);
  EXPECT_TRUE(pickopt::test::poses_near(r.X, spec.X, 1e-9)) << method << " " << name(setup) << " X";
  EXPECT_TRUE(pickopt::test::poses_near(r.Z, spec.Z, 1e-9)) << method << " " << name(setup) << " Z";
  EXPECT_TRUE(pickopt::test::is_rotation(r.X.linear()));
  EXPECT_TRUE(pickopt::test::is_rotation(r.Z.linear()));
  EXPECT_LT(r.rotation_spread_deg, 1e-7);
  EXPECT_LT(r.translation_spread_m, 1e-9);
  EXPECT_EQ(std::count(r.inliers.begin(), r.inliers.end(), true), 20);
  EXPECT_EQ(r.refits, 0);
  EXPECT_EQ(r.method, method);
}

TEST_P(HandEyeExact, HalfTurnCameraRotation) {
  // X turned by exactly 180 degrees: Tsai's Gibbs vector tan(theta/2) n is infinite there (needs re-centring).
  const auto& [method, setup] = GetParam();
  pickopt::Rng rng(11, 2);
  const auto spec = spec_for(setup, M_PI);
  const auto r = pc::calibrate_handeye(pc::make_synthetic_pose_pairs(spec, rng), setup, method);
  EXPECT_TRUE(pickopt::test::poses_near(r.X, spec.X, 1e-9)) << method << " " << name(setup);
  EXPECT_TRUE(pickopt::test::poses_near(r.Z, spec.Z, 1e-9)) << method << " " << name(setup);
}

TEST_P(HandEyeExact, NearHalfTurnCameraRotationWithNoise) {
  // X turned by 179.4 deg with 0.1 deg / 1 mm noise: Tsai without re-centring loses accuracy here (measured 0.62 deg
  // worst vs 0.22 deg with it; the other methods 0.15-0.23 deg). Stated tolerance 0.3 deg over 10 seeds.
  const auto& [method, setup] = GetParam();
  auto spec = spec_for(setup, M_PI - 0.01);
  spec.pairs = 25;
  spec.marker_rotation_noise_deg = 0.1;
  spec.marker_translation_noise_m = 0.001;
  double worst = 0;
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    pickopt::Rng rng(31, seed);
    const auto r = pc::calibrate_handeye(pc::make_synthetic_pose_pairs(spec, rng), setup, method);
    worst = std::max(worst, pc::rotation_error_rad(r.X, spec.X));
  }
  EXPECT_LT(worst, 0.3 * kDeg) << method << " " << name(setup);
}

TEST_P(HandEyeExact, LargeInterPoseRotations) {
  // Flange orientations spread over the whole rotation group: motions up to 180 degrees occur.
  const auto& [method, setup] = GetParam();
  pickopt::Rng rng(5, 3);
  auto spec = spec_for(setup);
  spec.max_tilt_deg = 180.0;
  spec.pairs = 15;
  const auto r = pc::calibrate_handeye(pc::make_synthetic_pose_pairs(spec, rng), setup, method);
  EXPECT_TRUE(pickopt::test::poses_near(r.X, spec.X, 1e-9)) << method << " " << name(setup);
  EXPECT_TRUE(pickopt::test::poses_near(r.Z, spec.Z, 1e-9)) << method << " " << name(setup);
}

TEST_P(HandEyeExact, NoisyDataWithinStatedTolerance) {
  // 25 pairs, marker noise 0.1 deg and 1 mm per axis, tilts up to 45 deg, 10 fixed seeds.
  // Stated tolerance (about 2x the worst error seen over 20 seeds): X and Z within 0.5 deg and 8 mm.
  const auto& [method, setup] = GetParam();
  auto spec = spec_for(setup);
  spec.pairs = 25;
  spec.marker_rotation_noise_deg = 0.1;
  spec.marker_translation_noise_m = 0.001;
  double worst_r = 0, worst_t = 0;
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    pickopt::Rng rng(42, seed);
    const auto r = pc::calibrate_handeye(pc::make_synthetic_pose_pairs(spec, rng), setup, method);
    worst_r = std::max({worst_r, pc::rotation_error_rad(r.X, spec.X), pc::rotation_error_rad(r.Z, spec.Z)});
    worst_t = std::max({worst_t, pc::translation_error_m(r.X, spec.X), pc::translation_error_m(r.Z, spec.Z)});
    EXPECT_GT(r.rotation_spread_deg, 0.05);  // 0.1 deg per axis on each pair shows in the spread
    EXPECT_LT(r.rotation_spread_deg, 0.5);
    EXPECT_GT(r.translation_spread_m, 5e-4);
    EXPECT_LT(r.translation_spread_m, 0.01);
  }
  EXPECT_LT(worst_r, 0.5 * kDeg) << method << " " << name(setup);
  EXPECT_LT(worst_t, 0.008) << method << " " << name(setup);
}

TEST_P(HandEyeExact, GrossOutliersAreMaskedAndRefitKeepsAccuracy) {
  // 3 of 25 pairs with the marker turned by 20 deg: every one is flagged, and the refit stays within tolerance.
  const auto& [method, setup] = GetParam();
  auto spec = spec_for(setup);
  spec.pairs = 25;
  spec.marker_rotation_noise_deg = 0.1;
  spec.marker_translation_noise_m = 0.001;
  spec.outliers = {3, 11, 19};
  for (std::uint64_t seed = 0; seed < 5; ++seed) {
    pickopt::Rng rng(99, seed);
    const auto pairs = pc::make_synthetic_pose_pairs(spec, rng);
    const auto r = pc::calibrate_handeye(pairs, setup, method);
    for (auto k : spec.outliers) EXPECT_FALSE(r.inliers[k]) << method << " seed " << seed << " pair " << k;
    EXPECT_GE(std::count(r.inliers.begin(), r.inliers.end(), true), 19);
    EXPECT_GE(r.refits, 1);
    EXPECT_LT(pc::rotation_error_rad(r.X, spec.X), 0.5 * kDeg) << method << " seed " << seed;
    EXPECT_LT(pc::translation_error_m(r.X, spec.X), 0.008) << method << " seed " << seed;
    EXPECT_LT(pc::rotation_error_rad(r.Z, spec.Z), 0.5 * kDeg) << method << " seed " << seed;
    EXPECT_LT(pc::translation_error_m(r.Z, spec.Z), 0.008) << method << " seed " << seed;
    EXPECT_LT(r.rotation_spread_deg, 0.5);  // spreads are over the inliers only
  }
}

INSTANTIATE_TEST_SUITE_P(AllMethodsBothSetups, HandEyeExact,
                         ::testing::Combine(::testing::ValuesIn(kMethods),
                                            ::testing::Values(HandEyeSetup::EyeInHand, HandEyeSetup::EyeToHand)),
                         [](const auto& test_info) {
                           return param_name(std::get<0>(test_info.param)) + "_" +
                                  (std::get<1>(test_info.param) == HandEyeSetup::EyeInHand ? "eye_in_hand" : "eye_to_hand");
                         });

TEST(HandEye, OutliersWithoutRefitAreStillFlagged) {
  auto spec = spec_for(HandEyeSetup::EyeToHand);
  spec.pairs = 25;
  spec.marker_rotation_noise_deg = 0.1;
  spec.marker_translation_noise_m = 0.001;
  spec.outliers = {4};
  pickopt::Rng rng(3, 0);
  const auto pairs = pc::make_synthetic_pose_pairs(spec, rng);
  const auto plain = pc::calibrate_handeye(pairs, HandEyeSetup::EyeToHand, "park", {{"refit", "false", {}}});
  EXPECT_FALSE(plain.inliers[4]);
  EXPECT_EQ(plain.refits, 0);
  EXPECT_GT(plain.rotation_deviation_deg[4], 10.0);
  const auto refit = pc::calibrate_handeye(pairs, HandEyeSetup::EyeToHand, "park");
  EXPECT_GE(refit.refits, 1);
  // Dropping the outlier improves the estimate.
  EXPECT_LT(pc::rotation_error_rad(refit.X, spec.X), pc::rotation_error_rad(plain.X, spec.X));
}

TEST(HandEye, SpreadIsTheRmsDeviationOverInliers) {
  auto spec = spec_for(HandEyeSetup::EyeInHand);
  spec.marker_rotation_noise_deg = 0.2;
  spec.marker_translation_noise_m = 0.002;
  spec.outliers = {0};
  pickopt::Rng rng(8, 8);
  const auto pairs = pc::make_synthetic_pose_pairs(spec, rng);
  const auto r = pc::calibrate_handeye(pairs, HandEyeSetup::EyeInHand, "shah");
  double sr = 0, st = 0;
  int n = 0;
  for (std::size_t i = 0; i < r.inliers.size(); ++i) {
    if (!r.inliers[i]) continue;
    sr += r.rotation_deviation_deg[i] * r.rotation_deviation_deg[i];
    st += r.translation_deviation_m[i] * r.translation_deviation_m[i];
    ++n;
  }
  EXPECT_NEAR(r.rotation_spread_deg, std::sqrt(sr / n), 1e-12);
  EXPECT_NEAR(r.translation_spread_m, std::sqrt(st / n), 1e-12);
  // Each deviation is that of Z_i = A_i X B_i^-1 from Z.
  const auto problem = pc::canonical_problem(pairs, HandEyeSetup::EyeInHand);
  const Eigen::Isometry3d z3 = problem.A[3] * r.X * problem.B[3].inverse();
  EXPECT_NEAR(r.translation_deviation_m[3], (z3.translation() - r.Z.translation()).norm(), 1e-12);
  EXPECT_NEAR(r.rotation_deviation_deg[3], pc::rotation_angle(r.Z.linear().transpose() * z3.linear()) / kDeg, 1e-9);
}

TEST(HandEye, CanonicalFormHoldsForBothSetups) {
  for (auto setup : {HandEyeSetup::EyeInHand, HandEyeSetup::EyeToHand}) {
    const auto spec = spec_for(setup);
    pickopt::Rng rng(1, 1);
    const auto problem = pc::canonical_problem(pc::make_synthetic_pose_pairs(spec, rng), setup);
    for (std::size_t i = 0; i < problem.size(); ++i)
      EXPECT_TRUE(pickopt::test::poses_near(problem.A[i] * spec.X, spec.Z * problem.B[i], 1e-12)) << name(setup) << " " << i;
  }
}

TEST(HandEye, MotionSelections) {
  const auto spec = spec_for(HandEyeSetup::EyeToHand);
  pickopt::Rng rng(2, 2);
  const auto problem = pc::canonical_problem(pc::make_synthetic_pose_pairs(spec, rng), HandEyeSetup::EyeToHand);
  const std::vector<bool> use(problem.size(), true);
  pc::MotionOptions all;
  all.min_rotation_deg = 0;
  all.max_rotation_deg = 180;
  EXPECT_EQ(pc::relative_motions(problem, use, all).size(), 20u * 19u / 2u);
  pc::MotionOptions consecutive = all;
  consecutive.motions = "consecutive";
  EXPECT_EQ(pc::relative_motions(problem, use, consecutive).size(), 19u);
  pc::MotionOptions first = all;
  first.motions = "first";
  const auto f = pc::relative_motions(problem, use, first);
  EXPECT_EQ(f.size(), 19u);
  for (const auto& m : f) {
    EXPECT_EQ(m.i, 0u);
    EXPECT_TRUE(pickopt::test::poses_near(m.A * spec.X, spec.X * m.B, 1e-12));  // A X = X B
  }
  // A threshold drops the small motions only.
  pc::MotionOptions big = all;
  big.min_rotation_deg = 30;
  for (const auto& m : pc::relative_motions(problem, use, big)) EXPECT_GE(pc::rotation_angle(m.A.linear()), 30 * kDeg);
  // Every method agrees on exact data whatever the motion selection.
  for (const char* method : {"tsai", "park", "daniilidis"})
    for (const char* sel : {"all", "consecutive", "first"}) {
      pickopt::Rng again(2, 2);
      const auto r = pc::calibrate_handeye(pc::make_synthetic_pose_pairs(spec, again), HandEyeSetup::EyeToHand, method,
                                           {{"motions", sel, {}}});
      EXPECT_TRUE(pickopt::test::poses_near(r.X, spec.X, 1e-9)) << method << " " << sel;
    }
}

TEST(HandEye, CeresOptionsAndLosses) {
  auto spec = spec_for(HandEyeSetup::EyeToHand);
  spec.marker_rotation_noise_deg = 0.1;
  spec.marker_translation_noise_m = 0.001;
  pickopt::Rng rng(4, 4);
  const auto pairs = pc::make_synthetic_pose_pairs(spec, rng);
  for (const char* loss : {"none", "huber", "cauchy", "soft-l1"})
    for (const char* init : {"park", "shah"}) {
      const auto r = pc::calibrate_handeye(pairs, HandEyeSetup::EyeToHand, "ceres", {{"loss", loss, {}}, {"init", init, {}}});
      EXPECT_LT(pc::rotation_error_rad(r.X, spec.X), 0.5 * kDeg) << loss << " " << init;
      EXPECT_LT(pc::translation_error_m(r.X, spec.X), 0.008) << loss << " " << init;
      EXPECT_NE(r.note.find("ceres"), std::string::npos);
      EXPECT_EQ(r.options.at("loss"), loss);
    }
}

TEST(HandEye, CeresLowersItsCostFromTheClosedForm) {
  // The refinement minimises the normalised pair residual: at its optimum that cost is below park's.
  auto spec = spec_for(HandEyeSetup::EyeInHand);
  spec.marker_rotation_noise_deg = 0.3;
  spec.marker_translation_noise_m = 0.003;
  pickopt::Rng rng(6, 6);
  const auto pairs = pc::make_synthetic_pose_pairs(spec, rng);
  const pickopt::Settings s{{"loss", "none", {}}, {"refit", "false", {}}};
  const auto r = pc::calibrate_handeye(pairs, HandEyeSetup::EyeInHand, "ceres", s);
  const auto p = pc::calibrate_handeye(pairs, HandEyeSetup::EyeInHand, "park", {{"refit", "false", {}}});
  const auto problem = pc::canonical_problem(pairs, HandEyeSetup::EyeInHand);
  auto cost = [&](const Eigen::Isometry3d& X, const Eigen::Isometry3d& Z) {
    double c = 0;
    for (std::size_t i = 0; i < problem.size(); ++i) {
      const Eigen::Isometry3d e = (Z * problem.B[i]).inverse() * (problem.A[i] * X);
      const Eigen::AngleAxisd aa(e.linear());
      const Eigen::Vector3d tr = (problem.A[i] * X).translation() - (Z * problem.B[i]).translation();
      c += std::pow(aa.angle() / (0.2 * kDeg), 2) + (tr / 0.002).squaredNorm();
    }
    return c;
  };
  EXPECT_LT(cost(r.X, r.Z), cost(p.X, p.Z));
}

TEST(HandEye, RegistryListsMethodsWithOptions) {
  const auto methods = pc::handeye_methods();
  std::vector<std::string> names;
  for (const auto& m : methods) names.push_back(m.name);
  EXPECT_EQ(names, (std::vector<std::string>{"tsai", "park", "daniilidis", "shah", "ceres"}));
  for (const auto& m : methods) {
    EXPECT_FALSE(m.summary.empty());
    if (m.name == "tsai" || m.name == "park" || m.name == "daniilidis") {
      ASSERT_EQ(m.options.size(), 3u) << m.name;
      EXPECT_EQ(m.options[0].name, "motions");
      EXPECT_EQ(m.options[1].default_value, "5");
    }
    if (m.name == "shah") {
      EXPECT_TRUE(m.options.empty());
    }
    if (m.name == "ceres") {
      std::vector<std::string> keys;
      for (const auto& o : m.options) keys.push_back(o.name);
      EXPECT_NE(std::find(keys.begin(), keys.end(), "loss"), keys.end());
      EXPECT_NE(std::find(keys.begin(), keys.end(), "init"), keys.end());
    }
  }
  const auto method = pc::make_handeye_method("park", {{"min_rotation_deg", "10", {}}});
  EXPECT_EQ(method->option_values().at("min_rotation_deg"), "10");
}

class EveryHandEyeMethod : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryHandEyeMethod, DeclaresEachOptionWithDocAndADefaultThatRoundTrips) {
  const std::string m = GetParam();
  const auto& info = pc::handeye_method_registry().info(m);
  EXPECT_FALSE(info.summary.empty());
  pickopt::Settings defaults;
  for (const auto& o : info.options) {
    EXPECT_FALSE(o.doc.empty()) << m << "." << o.name;
    defaults.push_back({o.name, o.default_value, {"test", 0, o.name}});
  }
  const auto built = pc::make_handeye_method(m, defaults);  // the listed defaults are accepted as settings
  const auto values = built->option_values();
  EXPECT_EQ(values.size(), info.options.size());
  for (const auto& o : info.options) EXPECT_EQ(values.at(o.name), o.default_value) << m << "." << o.name;
  EXPECT_THROW(pc::make_handeye_method(m, {{"no_such_option", "1", {}}}), pickopt::InputError);
}

INSTANTIATE_TEST_SUITE_P(Registry, EveryHandEyeMethod, ::testing::ValuesIn(kMethods),
                         [](const auto& tp) { return param_name(tp.param); });

// "A method built directly from its options struct is validated too."
TEST(HandEyeErrors, AMethodBuiltDirectlyFromBadOptionsThrows) {
  pc::ParkMartin::Options crossed;
  crossed.min_rotation_deg = 50;
  crossed.max_rotation_deg = 40;
  EXPECT_THROW(static_cast<void>(pc::ParkMartin(crossed)), pickopt::InputError);  // validate(): min < max
  pc::TsaiLenz::Options motions;
  motions.motions = "random";
  EXPECT_THROW(static_cast<void>(pc::TsaiLenz(motions)), pickopt::InputError);  // the table's choices
  pc::Daniilidis::Options wide;
  wide.max_rotation_deg = 200;
  EXPECT_THROW(static_cast<void>(pc::Daniilidis(wide)), pickopt::InputError);
  EXPECT_THROW(static_cast<void>(pc::CeresRefinement(pc::CeresRefinement::Options{.init = "tsai"})), pickopt::InputError);
  EXPECT_THROW(static_cast<void>(pc::CeresRefinement(pc::CeresRefinement::Options{.sigma_translation_m = 0})), pickopt::InputError);
  EXPECT_EQ(pc::ParkMartin(pc::ParkMartin::Options{}).option_values().at("motions"), "all");
}

TEST(HandEyeErrors, AnUnknownMethodIsNamedAtTheCallersLocation) {
  const auto spec = spec_for(HandEyeSetup::EyeToHand);
  pickopt::Rng rng(1, 0);
  const auto pairs = pc::make_synthetic_pose_pairs(spec, rng);
  try {
    pc::calibrate_handeye(pairs, HandEyeSetup::EyeToHand, "parc", {}, {"command line", 0, "--method"});
    FAIL();
  } catch (const pickopt::InputError& e) {
    EXPECT_EQ(e.where().key, "--method");
    EXPECT_EQ(e.allowed(), "tsai|park|daniilidis|shah|ceres");
    EXPECT_NE(std::string(e.what()).find("did you mean 'park'?"), std::string::npos) << e.what();
  }
  try {
    pc::make_handeye_method("horaud");
    FAIL();
  } catch (const pickopt::InputError& e) {
    EXPECT_EQ(e.where().key, "method");  // no flag name in the library
  }
}

TEST(HandEyeErrors, BadRequests) {
  const auto spec = spec_for(HandEyeSetup::EyeToHand);
  pickopt::Rng rng(1, 0);
  auto pairs = pc::make_synthetic_pose_pairs(spec, rng);
  EXPECT_THROW(pc::calibrate_handeye(pairs, HandEyeSetup::EyeToHand, "kabsch"), pickopt::InputError);
  EXPECT_THROW(pc::parse_handeye_setup("eye-on-hand", {"command line", 0, "--setup"}), pickopt::InputError);
  EXPECT_EQ(pc::parse_handeye_setup("eye-in-hand", {}), HandEyeSetup::EyeInHand);
  // Unknown key, bad value, out of range, a key of another method.
  EXPECT_THROW(pc::calibrate_handeye(pairs, HandEyeSetup::EyeToHand, "park", {{"min_rotation", "3", {}}}), pickopt::InputError);
  EXPECT_THROW(pc::calibrate_handeye(pairs, HandEyeSetup::EyeToHand, "ceres", {{"loss", "l3", {}}}), pickopt::InputError);
  EXPECT_THROW(pc::calibrate_handeye(pairs, HandEyeSetup::EyeToHand, "park", {{"max_rotation_deg", "200", {}}}), pickopt::InputError);
  EXPECT_THROW(pc::calibrate_handeye(pairs, HandEyeSetup::EyeToHand, "shah", {{"motions", "all", {}}}), pickopt::InputError);
  EXPECT_THROW(pc::calibrate_handeye(pairs, HandEyeSetup::EyeToHand, "park",
                                     {{"min_rotation_deg", "50", {}}, {"max_rotation_deg", "40", {}}}),
               pickopt::InputError);
  try {
    pc::calibrate_handeye(pairs, HandEyeSetup::EyeToHand, "tsai", {{"outlier", "3", {"command line", 0, "--set"}}});
    FAIL() << "no error";
  } catch (const pickopt::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("outlier_k"), std::string::npos) << e.what();  // lists the pipeline keys
    EXPECT_NE(std::string(e.what()).find("min_rotation_deg"), std::string::npos) << e.what();  // and the method's
  }
  // Fewer than 3 pairs.
  pairs.resize(2);
  for (const auto& m : kMethods) {
    try {
      pc::calibrate_handeye(pairs, HandEyeSetup::EyeToHand, m);
      FAIL() << m;
    } catch (const pickopt::InputError& e) {
      EXPECT_NE(std::string(e.what()).find("at least 3"), std::string::npos) << e.what();
    }
  }
}

TEST(HandEyeErrors, RotationsAboutOneAxisAreDegenerate) {
  // The flange only turns about the base z axis: X is not determined (rotation about that axis and a translation).
  auto spec = spec_for(HandEyeSetup::EyeInHand);
  std::vector<pc::PosePair> pairs;
  for (int k = 0; k < 8; ++k) {
    Eigen::Isometry3d f = Eigen::Isometry3d::Identity();
    f.linear() = Eigen::AngleAxisd(0.4 * k, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    f.translation() = Eigen::Vector3d(0.4 + 0.01 * k, 0.1 * std::sin(k), 0.3);
    pairs.push_back({f, (f * spec.X).inverse() * spec.Z});
  }
  for (const auto& m : kMethods) EXPECT_THROW(pc::calibrate_handeye(pairs, HandEyeSetup::EyeInHand, m), pickopt::InfeasibleError) << m;
}

TEST(HandEyeErrors, TooFewUsableMotions) {
  // Three poses that barely turn: every relative motion is below min_rotation_deg.
  auto spec = spec_for(HandEyeSetup::EyeToHand);
  spec.max_tilt_deg = 1.0;
  spec.pairs = 3;
  pickopt::Rng rng(1, 1);
  const auto pairs = pc::make_synthetic_pose_pairs(spec, rng);
  try {
    pc::calibrate_handeye(pairs, HandEyeSetup::EyeToHand, "tsai");
    FAIL();
  } catch (const pickopt::InfeasibleError& e) {
    EXPECT_NE(std::string(e.what()).find("min_rotation_deg"), std::string::npos) << e.what();
  }
}

TEST(HandEyeSynthetic, SameSeedSamePairs) {
  const auto spec = spec_for(HandEyeSetup::EyeToHand);
  pickopt::Rng a(5, 9), b(5, 9), c(5, 10);
  const auto pa = pc::make_synthetic_pose_pairs(spec, a), pb = pc::make_synthetic_pose_pairs(spec, b),
             pcs = pc::make_synthetic_pose_pairs(spec, c);
  EXPECT_TRUE(pa[7].flange_in_base.matrix() == pb[7].flange_in_base.matrix());
  EXPECT_FALSE(pa[7].flange_in_base.matrix() == pcs[7].flange_in_base.matrix());
}
