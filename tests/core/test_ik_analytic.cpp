// Closed-form IK (Zhang et al. 2024, eqs. 3-23): FK(IK(T)) == T for every returned branch on thousands of
// random poses of all three shipped arms, the generating q among the branches, the Zhang table (q2 shifted by
// pi), singular wrist / elbow / shoulder, unreachable poses, joint limits with +-2 pi copies, tool and base
// offsets, other sign patterns of the same D-H family, and the errors.
#include <gmock/gmock.h>

#include <cmath>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <set>

#include "pickopt/core/errors.hpp"
#include "pickopt/core/ik.hpp"
#include "pickopt/core/rng.hpp"
#include "pickopt/core/robot_io.hpp"
#include "pickopt_test.hpp"

namespace pickopt {
namespace {

using test::poses_near;
using ::testing::HasSubstr;

constexpr double kTol = 1e-9;

JointVector q6(double a, double b, double c, double d, double e, double f) {
  JointVector q(6);
  q << a, b, c, d, e, f;
  return q;
}

JointVector random_q(Rng& rng) {
  JointVector q(6);
  for (Eigen::Index i = 0; i < 6; ++i) q[i] = rng.uniform(-M_PI, M_PI);
  return q;
}

double wrapped_distance(const JointVector& a, const JointVector& b) {
  double d = 0;
  for (Eigen::Index i = 0; i < a.size(); ++i) d = std::max(d, std::abs(std::remainder(a[i] - b[i], 2 * M_PI)));
  return d;
}

double min_distance_to(const std::vector<JointVector>& sols, const JointVector& q) {
  double best = INFINITY;
  for (const auto& s : sols) best = std::min(best, wrapped_distance(s, q));
  return best;
}

::testing::AssertionResult all_reproduce(const RobotModel& robot, const IkResult& res, const Eigen::Isometry3d& pose) {
  for (std::size_t i = 0; i < res.solutions.size(); ++i) {
    const JointVector& q = res.solutions[i];
    if (q.size() != 6 || !q.allFinite())
      return ::testing::AssertionFailure() << "solution " << i << " is not 6 finite values";
    const auto near = poses_near(fk(robot, q), pose, kTol);
    if (!near) return ::testing::AssertionFailure() << "solution " << i << ": " << near.message();
  }
  return ::testing::AssertionSuccess();
}

::testing::AssertionResult no_duplicates(const std::vector<JointVector>& sols) {
  for (std::size_t i = 0; i < sols.size(); ++i)
    for (std::size_t j = i + 1; j < sols.size(); ++j)
      if ((sols[i] - sols[j]).cwiseAbs().maxCoeff() < 1e-9)
        return ::testing::AssertionFailure() << "solutions " << i << " and " << j << " coincide";
  return ::testing::AssertionSuccess();
}

bool wrapped_into_half_open_pi(const JointVector& q) { return (q.array() > -M_PI).all() && (q.array() <= M_PI).all(); }

/// 5000 random configurations: every branch reproduces the pose, the generating q is among them, at most 8
/// branches, all distinct and wrapped to (-pi, pi]; returns the histogram of branch counts.
std::map<std::size_t, int> check_round_trip(const RobotModel& robot, std::uint64_t seed, int poses) {
  Rng rng(seed);
  std::map<std::size_t, int> counts;
  for (int k = 0; k < poses; ++k) {
    const JointVector q = random_q(rng);
    const Eigen::Isometry3d pose = fk(robot, q);
    const IkResult res = ik_analytic(robot, pose);
    ++counts[res.solutions.size()];
    EXPECT_TRUE(all_reproduce(robot, res, pose)) << robot.name << " pose " << k;
    EXPECT_LE(min_distance_to(res.solutions, q), 1e-6) << robot.name << " pose " << k << " lost its generating q";
    EXPECT_LE(res.solutions.size(), 8u);
    EXPECT_TRUE(no_duplicates(res.solutions));
    for (const auto& s : res.solutions) EXPECT_TRUE(wrapped_into_half_open_pi(s));
    EXPECT_FALSE(res.singular) << robot.name << " pose " << k << ": " << res.reason;
    EXPECT_EQ(res.reason, "ok");
    if (::testing::Test::HasFailure()) break;
  }
  return counts;
}

TEST(IkAnalytic, RoundTripOnThousandsOfRandomPosesOfEveryShippedArm) {
  for (const std::string name : {"aubo_i5", "aubo_i5_zhang2024", "rocr6"}) {
    const RobotModel robot = load_robot(name);
    ASSERT_TRUE(robot.analytic_ik) << name;
    const auto counts = check_round_trip(robot, 2024, 5000);
    // Generic poses have 8 branches; near the workspace boundary the far shoulder (or one wrist) branch
    // cannot close its elbow, which removes branches in pairs.
    for (const auto& [n, c] : counts) EXPECT_EQ(n % 2, 0u) << name << ": " << c << " poses with " << n << " branches";
    EXPECT_GE(counts.count(8) ? counts.at(8) : 0, 3500) << name;  // 3768 (AUBO), 3773 (RoCR6) of 5000 with this seed
  }
}

TEST(IkAnalytic, EightBranchesForAPoseWellInsideTheWorkspace) {
  const RobotModel robot = load_robot("aubo_i5");
  const JointVector q = q6(0.4, 0.3, -1.2, 0.5, 0.8, -0.6);
  const Eigen::Isometry3d pose = fk(robot, q);
  const IkResult res = ik_analytic(robot, pose);
  ASSERT_EQ(res.solutions.size(), 8u);
  EXPECT_EQ(res.reason, "ok");
  EXPECT_FALSE(res.singular);
  EXPECT_TRUE(all_reproduce(robot, res, pose));
  EXPECT_LE(min_distance_to(res.solutions, q), 1e-9);
  // Two q1 values, each with q5 and -q5 (Zhang eqs. 9-10).
  std::set<long> q1s, q5s;
  for (const auto& s : res.solutions) {
    q1s.insert(std::lround(s[0] * 1e6));
    q5s.insert(std::lround(std::abs(s[4]) * 1e6));
  }
  EXPECT_EQ(q1s.size(), 2u);
  EXPECT_EQ(q5s.size(), 2u);
}

TEST(IkAnalytic, Zhang2024TableGivesTheSameArmWithQ2ShiftedByPi) {
  const RobotModel aubo = load_robot("aubo_i5");
  const RobotModel zhang = load_robot("aubo_i5_zhang2024");
  Rng rng(11);
  for (int k = 0; k < 500; ++k) {
    const JointVector q = random_q(rng);
    const Eigen::Isometry3d pose = fk(zhang, q);
    const IkResult rz = ik_analytic(zhang, pose), ra = ik_analytic(aubo, pose);
    ASSERT_EQ(rz.solutions.size(), ra.solutions.size());
    for (const auto& s : rz.solutions) {
      JointVector shifted = s;
      shifted[1] += M_PI;
      EXPECT_LE(min_distance_to(ra.solutions, shifted), 1e-9);
    }
  }
}

TEST(IkAnalytic, SingularWristReturnsSamplesOfTheFamily) {
  const RobotModel robot = load_robot("aubo_i5");
  for (const JointVector& q :
       {q6(0.3, -0.5, 1.0, 0.4, 0.0, 0.7), q6(-1, 0.2, 0.9, -2, M_PI, 1), q6(2, -1, -1.5, 0.1, 0, 0)}) {
    const Eigen::Isometry3d pose = fk(robot, q);
    for (int samples : {8, 3}) {
      IkOptions opt;
      opt.singular_samples = samples;
      const IkResult res = ik_analytic(robot, pose, opt);
      EXPECT_TRUE(res.singular);
      EXPECT_THAT(res.reason, HasSubstr("wrist singular"));
      EXPECT_TRUE(all_reproduce(robot, res, pose));
      EXPECT_TRUE(no_duplicates(res.solutions));
      if (q[5] == 0 && samples == 8) {
        EXPECT_LE(min_distance_to(res.solutions, q), 1e-6);  // q6 = 2 pi k / N: q6 = 0 is one of the samples
      }
      // The q1 branch whose joint-2 axis is parallel to the flange axis is singular: per elbow, `samples`
      // values of q6 with q5 at 0 or pi. The other q1 branch is regular (up to 4 branches).
      std::map<std::pair<long, bool>, std::set<long>> q6_by_branch;
      int regular = 0;
      for (const auto& s : res.solutions) {
        if (std::abs(std::sin(s[4])) < 1e-9)
          q6_by_branch[{std::lround(s[0] * 1e6), std::sin(s[2]) > 0}].insert(std::lround(s[5] * 1e6));
        else
          ++regular;
      }
      EXPECT_GE(q6_by_branch.size(), 1u);
      EXPECT_LE(regular, 4);
      for (const auto& [branch, q6s] : q6_by_branch) EXPECT_EQ(q6s.size(), static_cast<std::size_t>(samples));
    }
  }
}

TEST(IkAnalytic, HomePoseIsWristAndElbowSingular) {
  // q = 0: the arm stands straight up (stretched elbow) with q5 = 0. Turning q6 would move the joint-4 axis
  // out of reach, so the wrist family shrinks to the one configuration, q = 0 itself.
  const RobotModel robot = load_robot("aubo_i5");
  const JointVector q = JointVector::Zero(6);
  const Eigen::Isometry3d pose = fk(robot, q);
  const IkResult res = ik_analytic(robot, pose);
  EXPECT_TRUE(res.singular);
  EXPECT_THAT(res.reason, HasSubstr("wrist singular"));
  EXPECT_THAT(res.reason, HasSubstr("elbow singular"));
  EXPECT_TRUE(all_reproduce(robot, res, pose));
  EXPECT_TRUE(no_duplicates(res.solutions));
  EXPECT_LE(min_distance_to(res.solutions, q), 1e-6);
}

TEST(IkAnalytic, WristFamilySampledOnlyWhereTheElbowCloses) {
  // Near the edge of the workspace only part of the q6 circle closes the elbow: the samples stay inside it.
  const RobotModel robot = load_robot("aubo_i5");
  const JointVector q = q6(0.2, 0.5, 0.15, 0.3, 0.0, -0.4);  // nearly stretched, wrist singular
  const Eigen::Isometry3d pose = fk(robot, q);
  const IkResult res = ik_analytic(robot, pose);
  EXPECT_TRUE(res.singular);
  EXPECT_THAT(res.reason, HasSubstr("wrist singular"));
  EXPECT_GE(res.solutions.size(), 8u);
  EXPECT_TRUE(all_reproduce(robot, res, pose));
  EXPECT_TRUE(no_duplicates(res.solutions));
  // Not the full-circle grid q6 = 2 pi k / 8: the samples lie on an arc of less than half a turn.
  double lo = INFINITY, hi = -INFINITY;
  for (const auto& s : res.solutions) {
    lo = std::min(lo, s[5]);
    hi = std::max(hi, s[5]);
  }
  EXPECT_LT(hi - lo, M_PI);
}

TEST(IkAnalytic, StretchedAndFoldedElbowYieldTheMergedBranchOnce) {
  const RobotModel robot = load_robot("aubo_i5");
  for (double q3 : {0.0, M_PI}) {  // theta3 = q3: 0 stretched, pi folded
    const JointVector q = q6(0.2, 0.3, q3, 0.4, 0.9, -0.5);
    const Eigen::Isometry3d pose = fk(robot, q);
    const IkResult res = ik_analytic(robot, pose);
    EXPECT_TRUE(res.singular) << q3;
    EXPECT_THAT(res.reason, HasSubstr("elbow singular"));
    EXPECT_TRUE(all_reproduce(robot, res, pose));
    EXPECT_TRUE(no_duplicates(res.solutions));
    EXPECT_LE(min_distance_to(res.solutions, q), 1e-6);
    EXPECT_LT(res.solutions.size(), 8u);
    int same_wrist = 0;  // branches sharing q1, q5, q6 with the generating q: the merged elbow, once
    for (const auto& s : res.solutions)
      if (std::abs(std::remainder(s[0] - q[0], 2 * M_PI)) < 1e-6 && std::abs(s[4] - q[4]) < 1e-6 &&
          std::abs(std::remainder(s[5] - q[5], 2 * M_PI)) < 1e-6)
        ++same_wrist;
    EXPECT_EQ(same_wrist, 1);
  }
}

/// Flange pose whose wrist centre (origin of axes 5 and 6) is `w`, with the flange rotation of fk(robot, q).
Eigen::Isometry3d pose_with_wrist_centre(const RobotModel& robot, const JointVector& q, const Eigen::Vector3d& w) {
  Eigen::Isometry3d pose = fk(robot, q);
  pose.translation() = w + pose.linear() * Eigen::Vector3d(0, 0, robot.dh[5].d_m);
  return pose;
}

TEST(IkAnalytic, ShoulderSingularOnTheOffsetCylinderGivesOneQ1) {
  const RobotModel robot = load_robot("aubo_i5");
  const double d2 = robot.dh[1].d_m;
  const Eigen::Isometry3d pose = pose_with_wrist_centre(robot, q6(0.1, 0.2, -1.0, 0.3, 1.1, 0.2), {d2, 0, 0.55});
  const IkResult res = ik_analytic(robot, pose);
  ASSERT_FALSE(res.solutions.empty()) << res.reason;
  EXPECT_TRUE(res.singular);
  EXPECT_THAT(res.reason, HasSubstr("shoulder singular"));
  EXPECT_TRUE(all_reproduce(robot, res, pose));
  EXPECT_TRUE(no_duplicates(res.solutions));
  EXPECT_LE(res.solutions.size(), 4u);
  for (const auto& s : res.solutions) EXPECT_NEAR(s[0], res.solutions[0][0], 1e-9);
}

RobotModel with_dh(RobotModel robot, const std::function<void(std::vector<DhRow>&)>& edit) {
  edit(robot.dh);
  build_chain_from_dh(robot);
  return robot;
}

TEST(IkAnalytic, ShoulderSingularOnTheAxisSamplesQ1) {
  // Without a shoulder offset (d2 = 0) a wrist centre on the joint-1 axis leaves q1 free.
  const RobotModel robot = with_dh(load_robot("aubo_i5"), [](auto& dh) { dh[1].d_m = 0; });
  const Eigen::Isometry3d pose = pose_with_wrist_centre(robot, q6(0.1, 0.2, -1.0, 0.3, 1.1, 0.2), {0, 0, 0.55});
  IkOptions opt;
  opt.singular_samples = 6;
  const IkResult res = ik_analytic(robot, pose, opt);
  EXPECT_TRUE(res.singular);
  EXPECT_THAT(res.reason, HasSubstr("q1 is free"));
  EXPECT_TRUE(all_reproduce(robot, res, pose));
  EXPECT_TRUE(no_duplicates(res.solutions));
  std::set<long> q1s;
  for (const auto& s : res.solutions) q1s.insert(std::lround(s[0] * 1e6));
  EXPECT_EQ(q1s.size(), 6u);
}

TEST(IkAnalytic, FoldedElbowWithEqualLinksSamplesQ2) {
  // a2 = a3 and q3 = pi put the wrist on the joint-2 axis: q2 is free.
  const RobotModel robot = with_dh(load_robot("aubo_i5"), [](auto& dh) { dh[3].a_m = dh[2].a_m; });
  const JointVector q = q6(0.3, 0.4, M_PI, 0.5, 0.8, 0.1);
  const Eigen::Isometry3d pose = fk(robot, q);
  const IkResult res = ik_analytic(robot, pose);
  EXPECT_TRUE(res.singular);
  EXPECT_THAT(res.reason, HasSubstr("q2 is free"));
  EXPECT_TRUE(all_reproduce(robot, res, pose));
  EXPECT_GE(res.solutions.size(), 8u);
}

TEST(IkAnalytic, UnreachablePosesAreEmptyWithAReason) {
  const RobotModel robot = load_robot("aubo_i5");
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() << 2.0, 0, 0.5;
  IkResult res = ik_analytic(robot, far);
  EXPECT_TRUE(res.solutions.empty());
  EXPECT_THAT(res.reason, HasSubstr("unreachable"));
  EXPECT_THAT(res.reason, HasSubstr("wrist centre"));

  // Wrist centre on the joint-1 axis of an arm with a shoulder offset: no q1.
  const Eigen::Isometry3d inside = pose_with_wrist_centre(robot, q6(0.1, 0.2, -1.0, 0.3, 1.1, 0.2), {0, 0, 0.5});
  res = ik_analytic(robot, inside);
  EXPECT_TRUE(res.solutions.empty());
  EXPECT_THAT(res.reason, HasSubstr("no q1"));

  // Within the reach bound, but the elbow cannot close on any branch: the wrist centre 0.87 m out in the arm
  // plane at shoulder height with a horizontal flange axis puts the joint-4 axis sqrt(0.87^2 + d5^2) = 0.876 m
  // from the joint-2 axis, beyond a2 + a3 = 0.784 m, for every branch.
  const double d2 = robot.dh[1].d_m, d6 = robot.dh[5].d_m;
  Eigen::Isometry3d edge = Eigen::Isometry3d::Identity();
  edge.linear() << 1, 0, 0, 0, 0, 1, 0, -1, 0;  // flange z along +y
  edge.translation() << 0, std::hypot(0.87, d2) + d6, robot.dh[0].d_m;
  res = ik_analytic(robot, edge);
  EXPECT_TRUE(res.solutions.empty());
  EXPECT_THAT(res.reason, HasSubstr("unreachable: the elbow cannot close"));
  EXPECT_THAT(res.reason, HasSubstr("0.876"));
}

TEST(IkAnalytic, APoseNoConfigurationReproducesIsRejectedByTheFkCheck) {
  // A rotation 1e-7 away from orthonormal: the closed form's branches miss it by ~1e-7 > 1e-9 and are dropped
  // (Gauss-Newton cannot help, no configuration fits); with a looser tolerance they are accepted.
  const RobotModel robot = load_robot("aubo_i5");
  Eigen::Isometry3d pose = fk(robot, q6(0.4, 0.3, -1.2, 0.5, 0.8, -0.6));
  pose.linear() *= 1 + 1e-7;
  const IkResult strict = ik_analytic(robot, pose);
  EXPECT_TRUE(strict.solutions.empty());
  EXPECT_THAT(strict.reason, HasSubstr("no branch reproduced the pose"));
  IkOptions loose;
  loose.tolerance = 1e-6;
  const IkResult res = ik_analytic(robot, pose, loose);
  EXPECT_EQ(res.solutions.size(), 8u);
  for (const auto& s : res.solutions) EXPECT_TRUE(poses_near(fk(robot, s), pose, 1e-6));
}

TEST(IkAnalytic, WithinLimitsKeepsOnlySolutionsInsideTheLimits) {
  const RobotModel robot = load_robot("aubo_i5");  // +-175 deg: no +-2 pi copy fits
  Rng rng(5);
  IkOptions opt;
  opt.within_limits = true;
  int dropped = 0;
  for (int k = 0; k < 500; ++k) {
    const JointVector q = random_q(rng);
    const Eigen::Isometry3d pose = fk(robot, q);
    const IkResult all = ik_analytic(robot, pose), res = ik_analytic(robot, pose, opt);
    EXPECT_TRUE(all_reproduce(robot, res, pose));
    std::size_t inside = 0;
    for (const auto& s : all.solutions) inside += within_limits(robot, s) ? 1 : 0;
    EXPECT_EQ(res.solutions.size(), inside);
    for (const auto& s : res.solutions) EXPECT_TRUE(within_limits(robot, s));
    if (within_limits(robot, q)) {
      EXPECT_LE(min_distance_to(res.solutions, q), 1e-6);
    }
    dropped += static_cast<int>(all.solutions.size() - res.solutions.size());
  }
  EXPECT_GT(dropped, 0);
}

TEST(IkAnalytic, WithinLimitsAddsTheTwoPiCopiesThatFit) {
  RobotModel robot = load_robot("aubo_i5");
  for (auto& j : robot.joints) {
    j.lower_rad = -2 * M_PI;
    j.upper_rad = 2 * M_PI;
  }
  const JointVector q = q6(170 * M_PI / 180, 0.3, -1.2, 0.5, 0.8, -0.6);
  const Eigen::Isometry3d pose = fk(robot, q);
  IkOptions opt;
  opt.within_limits = true;
  const IkResult base = ik_analytic(robot, pose), res = ik_analytic(robot, pose, opt);
  ASSERT_EQ(base.solutions.size(), 8u);
  // Within +-360 deg every nonzero value v in (-pi, pi] has exactly one copy v -+ 2 pi: 2^6 per branch.
  EXPECT_EQ(res.solutions.size(), 64u * base.solutions.size());
  EXPECT_TRUE(all_reproduce(robot, res, pose));
  EXPECT_TRUE(no_duplicates(res.solutions));
  for (const auto& s : res.solutions) EXPECT_TRUE(within_limits(robot, s));
  JointVector copy = q;
  copy[0] -= 2 * M_PI;  // -190 deg
  double best = INFINITY;
  for (const auto& s : res.solutions) best = std::min(best, (s - copy).cwiseAbs().maxCoeff());
  EXPECT_LE(best, 1e-6);

  // With +-175 deg limits the 170 deg value has no copy: the plain branch only.
  const RobotModel standard = load_robot("aubo_i5");
  const IkResult limited = ik_analytic(standard, pose, opt);
  for (const auto& s : limited.solutions) EXPECT_GT(s[0], -M_PI);
  EXPECT_LE(min_distance_to(limited.solutions, q), 1e-6);
}

TEST(IkAnalytic, NoSolutionInsideNarrowLimitsSaysSo) {
  RobotModel robot = load_robot("aubo_i5");
  robot.joints[0].lower_rad = 2.0;
  robot.joints[0].upper_rad = 2.1;
  IkOptions opt;
  opt.within_limits = true;
  const IkResult res = ik_analytic(robot, fk(robot, q6(0.4, 0.3, -1.2, 0.5, 0.8, -0.6)), opt);
  EXPECT_TRUE(res.solutions.empty());
  EXPECT_THAT(res.reason, HasSubstr("joint limits"));
}

TEST(IkAnalytic, ToolAndBaseOffsetsStillRoundTrip) {
  RobotModel robot = load_robot("aubo_i5");
  robot.tool = pose_from_xyz_rpy({0.02, -0.01, 0.15}, {0.3, -0.2, 0.5});
  robot.base = pose_from_xyz_rpy({0.5, -0.3, 0.8}, {0.1, 0.2, -1.0});
  const auto counts = check_round_trip(robot, 99, 1000);
  EXPECT_GE(counts.count(8) ? counts.at(8) : 0, 500);
}

TEST(IkAnalytic, OtherSignPatternsOfTheSameFamily) {
  // alpha1 = +90, alpha2 = 0 (joint 3 turns with joint 2), alpha4 = +90, alpha5 = -90, a tilted first joint,
  // a shoulder a1 and offsets d3, d4 along the parallel axes: the general closed form still round-trips.
  const RobotModel robot = with_dh(load_robot("aubo_i5"), [](auto& dh) {
    dh[0] = {0.5, 0.1, 0.3, 0.15};
    dh[1] = {M_PI / 2, 0.05, -0.4, 0.11};
    dh[2] = {0.0, 0.42, 0.2, 0.02};
    dh[3] = {M_PI, 0.36, -1.0, -0.01};
    dh[4] = {M_PI / 2, 0.0, 0.7, 0.09};
    dh[5] = {-M_PI / 2, 0.0, -0.3, 0.08};
  });
  check_round_trip(robot, 3, 1000);
}

TEST(IkAnalytic, PreparedSolverEqualsTheOneShotFunctionAndOwnsItsRobot) {
  auto robot = std::make_unique<RobotModel>(load_robot("rocr6"));
  const AnalyticIk solver(*robot);
  Rng rng(5);
  std::vector<Eigen::Isometry3d> poses;
  std::vector<IkResult> expected;
  IkOptions opt;
  opt.within_limits = true;
  for (int k = 0; k < 200; ++k) {
    JointVector q(6);
    for (Eigen::Index i = 0; i < 6; ++i) q[i] = rng.uniform(-M_PI, M_PI);
    poses.push_back(fk(*robot, q));
    expected.push_back(ik_analytic(*robot, poses.back(), opt));
  }
  robot.reset();  // the prepared solver keeps its own copy
  EXPECT_EQ(solver.robot().name, "rocr6");
  for (std::size_t k = 0; k < poses.size(); ++k) {
    const IkResult res = solver.solve(poses[k], opt);
    EXPECT_EQ(res.reason, expected[k].reason);
    ASSERT_EQ(res.solutions.size(), expected[k].solutions.size()) << k;
    for (std::size_t b = 0; b < res.solutions.size(); ++b) EXPECT_EQ(res.solutions[b], expected[k].solutions[b]);
  }
  RobotModel no_closed_form = load_robot("aubo_i5");
  no_closed_form.analytic_ik = false;
  EXPECT_THROW(AnalyticIk{no_closed_form}, InfeasibleError);
  IkOptions bad;
  bad.tolerance = -1;
  EXPECT_THROW(solver.solve(poses[0], bad), InputError);
}

TEST(IkAnalytic, ErrorsForArmsOutsideTheFamilyAndBadOptions) {
  RobotModel robot = load_robot("aubo_i5");
  const Eigen::Isometry3d pose = fk(robot, JointVector::Constant(6, 0.3));
  RobotModel no_closed_form = robot;
  no_closed_form.analytic_ik = false;
  EXPECT_THROW(ik_analytic(no_closed_form, pose), InfeasibleError);
  const RobotModel tilted = with_dh(robot, [](auto& dh) { dh[2].alpha_rad = M_PI / 2; });
  EXPECT_THROW(ik_analytic(tilted, pose), InfeasibleError);
  RobotModel standard = robot;
  standard.convention = DhConvention::Standard;
  build_chain_from_dh(standard);
  EXPECT_THROW(ik_analytic(standard, pose), InfeasibleError);

  auto error_key = [&](const IkOptions& opt) -> std::optional<std::string> {
    try {
      ik_analytic(robot, pose, opt);
    } catch (const InputError& e) {
      return e.where().key;
    }
    return std::nullopt;
  };
  IkOptions opt;
  opt.tolerance = 0;
  EXPECT_EQ(error_key(opt), "tolerance");
  opt = {};
  opt.singular_samples = 0;
  EXPECT_EQ(error_key(opt), "singular_samples");
}

TEST(IkAnalytic, DispatcherUsesTheClosedForm) {
  const RobotModel robot = load_robot("rocr6");
  const JointVector q = q6(-0.7, 0.5, 1.3, -0.2, 2.0, 0.4);
  const Eigen::Isometry3d pose = fk(robot, q);
  const IkResult a = ik(robot, pose), b = ik_analytic(robot, pose);
  ASSERT_EQ(a.solutions.size(), b.solutions.size());
  for (std::size_t i = 0; i < a.solutions.size(); ++i) EXPECT_EQ(a.solutions[i], b.solutions[i]);
}

}  // namespace
}  // namespace pickopt

namespace pickopt {
namespace {

// Zhang et al. 2024: pick the branch "according to the size of the angle spinor" — the closest under a
// weighted joint metric.
TEST(IkChoice, ClosestSolutionUnderTheWeightedJointMetric) {
  JointVector a(3), b(3), ref(3), w(3);
  a << 0.0, 0.0, 1.0;
  b << 0.5, 0.0, 0.0;
  ref << 0.0, 0.0, 0.0;
  w << 1.0, 1.0, 1.0;
  EXPECT_DOUBLE_EQ(weighted_joint_distance(a, ref, w), 1.0);
  EXPECT_EQ(closest_solution({a, b}, ref, w), 1);  // |0.5| < |1.0|
  w << 3.0, 1.0, 0.1;                               // a heavy joint 1 makes moving it expensive
  EXPECT_DOUBLE_EQ(weighted_joint_distance(b, ref, w), 1.5);
  EXPECT_EQ(closest_solution({a, b}, ref, w), 0);
  EXPECT_EQ(closest_solution({}, ref, w), -1);
  EXPECT_THROW(weighted_joint_distance(a, ref, JointVector::Ones(2)), InputError);
}

TEST(IkChoice, TheGeneratingConfigurationIsTheClosestBranchToItself) {
  const RobotModel r = load_robot("aubo_i5");
  JointVector q(6);
  q << 0.3, -0.7, 1.1, 0.4, -0.9, 0.2;
  const IkResult res = ik(r, fk(r, q));
  ASSERT_FALSE(res.solutions.empty());
  const int k = closest_solution(res.solutions, q, JointVector::Ones(6));
  ASSERT_GE(k, 0);
  EXPECT_LT((res.solutions[static_cast<std::size_t>(k)] - q).norm(), 1e-6);
}

}  // namespace
}  // namespace pickopt
