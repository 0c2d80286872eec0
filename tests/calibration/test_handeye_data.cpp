// Hand–eye calibration on the two real pose-pair sets in ../shared/data/calibration (skipped when absent).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "pickopt/calibration/handeye.hpp"
#include "pickopt/calibration/handeye_io.hpp"
#include "pickopt_test.hpp"

namespace pc = pickopt::calibration;
using pc::HandEyeSetup;

namespace {

// Every registered method (the registry's list, so a new method is held to the real data too).
const std::vector<std::string> kMethods = pc::handeye_method_registry().name_list();
constexpr double kDegPerRad = 180.0 / M_PI;

double angle_deg(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return pc::rotation_angle(a.linear().transpose() * b.linear()) * kDegPerRad;
}

/// Worst pairwise disagreement between the methods' X and Z.
struct Agreement {
  double x_deg = 0, x_m = 0, z_deg = 0, z_m = 0;
};
Agreement agreement(const std::vector<pc::HandEyeResult>& rs) {
  Agreement a;
  for (const auto& p : rs)
    for (const auto& q : rs) {
      a.x_deg = std::max(a.x_deg, angle_deg(p.X, q.X));
      a.z_deg = std::max(a.z_deg, angle_deg(p.Z, q.Z));
      a.x_m = std::max(a.x_m, (p.X.translation() - q.X.translation()).norm());
      a.z_m = std::max(a.z_m, (p.Z.translation() - q.Z.translation()).norm());
    }
  return a;
}

/// RMS rotation (deg) and translation (m) deviation of the implied Z_i from Z over the pairs not in `skip`.
std::pair<double, double> rms_deviation(const pc::HandEyeProblem& p, const Eigen::Isometry3d& X, const Eigen::Isometry3d& Z,
                                        std::size_t skip) {
  std::vector<double> r, t;
  pc::handeye_deviations(p, X, Z, r, t);
  double sr = 0, st = 0;
  for (std::size_t i = 0; i < r.size(); ++i)
    if (i != skip) {
      sr += r[i] * r[i];
      st += t[i] * t[i];
    }
  const auto n = static_cast<double>(r.size() - 1);
  return {std::sqrt(sr / n), std::sqrt(st / n)};
}

}  // namespace

TEST(HandEyeRealData, MoveItSetReproducesItsAssertedCameraPoseWithEveryMethod) {
  PICKOPT_REQUIRE_DATA(path, "calibration/moveit_calibration/pose_samples.json");
  const auto pairs = pc::read_pose_pairs(path);
  ASSERT_EQ(pairs.size(), 50u);
  // moveit_calibration's own test: translation().isApprox(t, 0.01) and eulerAngles(0, 1, 2).isApprox(r, 0.01),
  // i.e. |a - b| <= 1 % of the norm, for the camera pose in the robot base frame (eye-to-hand X).
  const Eigen::Vector3d t_expected(0.659, -0.249, 0.830), euler_expected(0.230, -2.540, 1.950);
  std::vector<pc::HandEyeResult> rs;
  for (const auto& m : kMethods) {
    const auto r = pc::calibrate_handeye(pairs, HandEyeSetup::EyeToHand, m);
    EXPECT_TRUE(r.X.translation().isApprox(t_expected, 0.01)) << m << ": t = " << r.X.translation().transpose();
    const Eigen::Vector3d euler = r.X.linear().eulerAngles(0, 1, 2);
    EXPECT_TRUE(euler.isApprox(euler_expected, 0.01)) << m << ": euler = " << euler.transpose();
    // Measured: spreads 0.09 deg and 4.6 mm for every method, every pair an inlier.
    EXPECT_LT(r.rotation_spread_deg, 0.15) << m;
    EXPECT_LT(r.translation_spread_m, 0.006) << m;
    EXPECT_GE(std::count(r.inliers.begin(), r.inliers.end(), true), 49) << m;
    rs.push_back(r);
  }
  // The methods agree with each other far inside the 1 % band (measured 0.04 deg, 0.3 mm).
  const auto a = agreement(rs);
  EXPECT_LT(a.x_deg, 0.1);
  EXPECT_LT(a.x_m, 0.001);
  EXPECT_LT(a.z_deg, 0.1);
  EXPECT_LT(a.z_m, 0.001);
}

TEST(HandEyeRealData, CamodocalSetMasksPair36AndAllMethodsAgree) {
  PICKOPT_REQUIRE_DATA(path, "calibration/camodocal/TransformPairsInput.yml");
  const auto pairs = pc::read_pose_pairs(path);
  ASSERT_EQ(pairs.size(), 42u);
  std::vector<pc::HandEyeResult> rs;
  for (const auto& m : kMethods) {
    // T1 = base -> end effector, T2 = camera -> marker, camera fixed: eye-to-hand, Z = end effector -> marker.
    const auto r = pc::calibrate_handeye(pairs, HandEyeSetup::EyeToHand, m);
    EXPECT_FALSE(r.inliers[36]) << m;
    EXPECT_GT(r.rotation_deviation_deg[36], 15.0) << m;  // the ~22 deg marker-detection outlier
    EXPECT_GE(std::count(r.inliers.begin(), r.inliers.end(), true), 36) << m;
    // This set is noisy (|angle(A_ij) - angle(B_ij)| has a median of 1.2 deg): measured spreads ~1.9 deg, 4-6 mm.
    EXPECT_LT(r.rotation_spread_deg, 2.5) << m;
    EXPECT_LT(r.translation_spread_m, 0.008) << m;
    rs.push_back(r);
  }
  // Stated tolerance for agreement on the good pairs (measured worst: X 0.77 deg / 16 mm at 1.4 m from the base,
  // Z 0.35 deg / 11 mm).
  const auto a = agreement(rs);
  EXPECT_LT(a.x_deg, 1.0);
  EXPECT_LT(a.x_m, 0.025);
  EXPECT_LT(a.z_deg, 0.5);
  EXPECT_LT(a.z_m, 0.015);
}

TEST(HandEyeRealData, CamodocalAnswerIsOurZAndFitsTheDataWorse) {
  PICKOPT_REQUIRE_DATA(path, "calibration/camodocal/TransformPairsInput.yml");
  PICKOPT_REQUIRE_DATA(answer, "calibration/camodocal/CalibratedTransform.yml");
  const auto pairs = pc::read_pose_pairs(path);
  const Eigen::Isometry3d project = pc::read_opencv_transform(answer, "ArmTipToMarkerTagTransform");
  EXPECT_NEAR(project.translation().x(), 0.00785, 1e-5);
  EXPECT_NEAR(project.translation().y(), 0.08353, 1e-5);
  EXPECT_NEAR(project.translation().z(), -0.00872, 1e-5);
  const auto problem = pc::canonical_problem(pairs, HandEyeSetup::EyeToHand);
  // The camera pose that best matches the project's Z: the SE(3) mean of X_i = A_i^-1 Z B_i.
  Eigen::Matrix3d sum_r = Eigen::Matrix3d::Zero();
  Eigen::Vector3d sum_t = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const Eigen::Isometry3d xi = problem.A[i].inverse() * project * problem.B[i];
    sum_r += xi.linear();
    sum_t += xi.translation();
  }
  Eigen::Isometry3d project_x = Eigen::Isometry3d::Identity();
  project_x.linear() = pc::nearest_rotation(sum_r);
  project_x.translation() = sum_t / static_cast<double>(pairs.size());
  const auto [project_rot, project_trans] = rms_deviation(problem, project_x, project, 36);  // measured 4.5 deg, 21 mm

  for (const auto& m : kMethods) {
    const auto r = pc::calibrate_handeye(pairs, HandEyeSetup::EyeToHand, m);
    // Same unknown as camodocal's end-effector -> marker: within the stated tolerance of 10 deg and 40 mm
    // (measured 8.0 deg and 23-32 mm; camodocal fits motions against the first pose with pair 36 included).
    EXPECT_LT(angle_deg(r.Z, project), 10.0) << m;
    EXPECT_LT((r.Z.translation() - project.translation()).norm(), 0.040) << m;
    // ... and ours is the more consistent with the 41 good pairs (measured 2.1 deg and 5-7 mm).
    const auto [rot, trans] = rms_deviation(problem, r.X, r.Z, 36);
    EXPECT_LT(rot, 0.6 * project_rot) << m;
    EXPECT_LT(trans, 0.5 * project_trans) << m;
  }
}
