// Numeric IK: FK(IK(T)) == T for every returned branch on the AUBO D-H model and its URDF chain,
// joint limits, seeds, determinism, unreachable poses, several branches of one pose, bad options.
#include <gmock/gmock.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>

#include "pickopt/core/errors.hpp"
#include "pickopt/core/ik.hpp"
#include "pickopt/core/rng.hpp"
#include "pickopt/core/robot_io.hpp"
#include "pickopt_test.hpp"

namespace pickopt {
namespace {

using test::poses_near;
using ::testing::HasSubstr;

JointVector random_q_in_limits(const RobotModel& r, Rng& rng) {
  JointVector q(static_cast<Eigen::Index>(r.dof()));
  for (std::size_t i = 0; i < r.dof(); ++i) q[static_cast<Eigen::Index>(i)] = rng.uniform(r.joints[i].lower_rad, r.joints[i].upper_rad);
  return q;
}

double wrapped_distance(const JointVector& a, const JointVector& b) {
  double d = 0;
  for (Eigen::Index i = 0; i < a.size(); ++i) d = std::max(d, std::abs(std::remainder(a[i] - b[i], 2 * M_PI)));
  return d;
}

/// 200 reachable poses: each gives >= 1 solution, all reproduce the pose to 1e-9, all inside the limits,
/// and seeding with the generating q returns it as the first solution.
void check_reachable_poses(const RobotModel& robot, std::uint64_t seed) {
  Rng rng(seed);
  IkOptions opt;
  opt.within_limits = true;
  int total = 0;
  for (int k = 0; k < 200; ++k) {
    const JointVector q = random_q_in_limits(robot, rng);
    const Eigen::Isometry3d pose = fk(robot, q);
    const IkResult res = ik_numeric(robot, pose, opt);
    ASSERT_FALSE(res.solutions.empty()) << "k = " << k << ": " << res.reason;
    EXPECT_EQ(res.reason, "ok");
    for (const auto& s : res.solutions) {
      ASSERT_TRUE(poses_near(fk(robot, s), pose, 1e-9)) << "k = " << k;
      ASSERT_TRUE(within_limits(robot, s)) << "k = " << k;
    }
    // Distinct configurations (two of one branch modulo 2 pi are its turn copies inside wide limits).
    for (std::size_t a = 0; a < res.solutions.size(); ++a)
      for (std::size_t b = a + 1; b < res.solutions.size(); ++b)
        ASSERT_GT((res.solutions[a] - res.solutions[b]).cwiseAbs().maxCoeff(), 1e-6) << "duplicate, k = " << k;
    total += static_cast<int>(res.solutions.size());

    const IkResult seeded = ik_numeric(robot, pose, opt, &q);
    ASSERT_FALSE(seeded.solutions.empty());
    EXPECT_LT((seeded.solutions.front() - q).cwiseAbs().maxCoeff(), 1e-9) << "k = " << k;
  }
  EXPECT_GT(total, 200);  // more than one branch on average from 16 starts
}

TEST(IkNumeric, ReachablePosesOnTheAuboDhModel) { check_reachable_poses(load_robot("aubo_i5"), 21); }

TEST(IkNumeric, ReachablePosesOnTheAuboUrdfChain) {
  PICKOPT_REQUIRE_DATA(urdf, "robots/aubo_i5.urdf");
  check_reachable_poses(load_urdf_chain(urdf, "aubo_base", "wrist3_Link"), 22);
}

TEST(IkNumeric, WithoutLimitsEverySolutionStillReproducesThePose) {
  const RobotModel robot = load_robot("aubo_i5");
  Rng rng(23);
  for (int k = 0; k < 50; ++k) {
    const JointVector q = random_q_in_limits(robot, rng);
    const Eigen::Isometry3d pose = fk(robot, q);
    const IkResult res = ik_numeric(robot, pose);
    ASSERT_FALSE(res.solutions.empty()) << res.reason;
    for (const auto& s : res.solutions) ASSERT_TRUE(poses_near(fk(robot, s), pose, 1e-9));
  }
}

TEST(IkNumeric, ToolAndBaseAreIncluded) {
  RobotModel robot = load_robot("aubo_i5");
  robot.base = pose_from_xyz_rpy({0.3, -0.2, 0.8}, {0.1, -0.2, 2.0});
  robot.tool = pose_from_xyz_rpy({0.01, 0.02, 0.15}, {0.3, 0, 0});
  Rng rng(24);
  for (int k = 0; k < 20; ++k) {
    const JointVector q = random_q_in_limits(robot, rng);
    const Eigen::Isometry3d pose = fk(robot, q);
    const IkResult res = ik_numeric(robot, pose);
    ASSERT_FALSE(res.solutions.empty()) << res.reason;
    for (const auto& s : res.solutions) ASSERT_TRUE(poses_near(fk(robot, s), pose, 1e-9));
  }
}

TEST(IkNumeric, SameSeedGivesIdenticalSolutions) {
  const RobotModel robot = load_robot("aubo_i5");
  JointVector q(6);
  q << 0.3, -0.7, 1.1, 0.4, -1.2, 2.0;
  const Eigen::Isometry3d pose = fk(robot, q);
  IkOptions opt;
  opt.seed = 99;
  const IkResult a = ik_numeric(robot, pose, opt), b = ik_numeric(robot, pose, opt);
  ASSERT_FALSE(a.solutions.empty());
  ASSERT_EQ(a.solutions.size(), b.solutions.size());
  for (std::size_t i = 0; i < a.solutions.size(); ++i) EXPECT_EQ(a.solutions[i], b.solutions[i]);  // bit-identical
  opt.seed = 100;
  const IkResult c = ik_numeric(robot, pose, opt);
  ASSERT_FALSE(c.solutions.empty());
  for (const auto& s : c.solutions) EXPECT_TRUE(poses_near(fk(robot, s), pose, 1e-9));
}

TEST(IkNumeric, UnreachablePoseReturnsNoSolutionWithAReason) {
  const RobotModel robot = load_robot("aubo_i5");
  const Eigen::Isometry3d pose = pose_from_xyz_rpy({3.0, 0.0, 0.5}, {0, 0, 0});
  IkOptions opt;
  opt.restarts = 10;
  const IkResult res = ik_numeric(robot, pose, opt);
  EXPECT_TRUE(res.solutions.empty());
  EXPECT_THAT(res.reason, HasSubstr("no solution found from 10 starts (best residual "));
  // The residual is at least the distance beyond reach (3 m - 0.122 m shoulder ... well over 1.5 m).
  const double best = std::stod(res.reason.substr(res.reason.find("residual ") + 9));
  EXPECT_GT(best, 1.5);
  JointVector seed = JointVector::Zero(6);
  const IkResult seeded = ik_numeric(robot, pose, opt, &seed);
  EXPECT_THAT(seeded.reason, HasSubstr("from 11 starts"));
}

TEST(IkNumeric, FindsSeveralBranchesOfAGenericAuboPose) {
  const RobotModel robot = load_robot("aubo_i5");
  JointVector q(6);
  q << 0.4, -0.5, 1.3, 0.6, 0.9, -0.7;  // away from the shoulder, elbow and wrist singularities
  const Eigen::Isometry3d pose = fk(robot, q);
  IkOptions opt;
  opt.restarts = 32;
  const IkResult res = ik_numeric(robot, pose, opt);
  EXPECT_GE(res.solutions.size(), 4u);
  EXPECT_LE(res.solutions.size(), 8u);  // a 6R arm of this family has at most 8 branches modulo 2 pi
  EXPECT_FALSE(res.singular);
  for (const auto& s : res.solutions) EXPECT_TRUE(poses_near(fk(robot, s), pose, 1e-9));
  bool has_generating = false;
  for (const auto& s : res.solutions) has_generating = has_generating || wrapped_distance(s, q) < 1e-6;
  EXPECT_TRUE(has_generating);
}

TEST(IkNumeric, NarrowLimitsKeepOnlyTheBranchInside) {
  RobotModel robot = load_robot("aubo_i5");
  JointVector q(6);
  q << 0.4, -0.5, 1.3, 0.6, 0.9, -0.7;
  for (std::size_t i = 0; i < 6; ++i) {  // a +-0.2 rad box around q: only its own branch fits
    robot.joints[i].lower_rad = q[static_cast<Eigen::Index>(i)] - 0.2;
    robot.joints[i].upper_rad = q[static_cast<Eigen::Index>(i)] + 0.2;
  }
  IkOptions opt;
  opt.within_limits = true;
  opt.restarts = 32;
  const IkResult res = ik_numeric(robot, fk(robot, q), opt);
  ASSERT_EQ(res.solutions.size(), 1u) << res.reason;
  EXPECT_LT((res.solutions[0] - q).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(IkNumeric, WithinLimitsAddsEveryTurnCopyInsideTheLimits) {
  RobotModel robot = load_robot("aubo_i5");
  robot.joints[5].lower_rad = -2 * M_PI;  // joint 6 may turn twice: every branch has two copies in the limits
  robot.joints[5].upper_rad = 2 * M_PI;
  JointVector q(6);
  q << 0.4, -0.5, 1.3, 0.6, 0.9, -0.7;
  IkOptions opt;
  opt.within_limits = true;
  const IkResult res = ik_numeric(robot, fk(robot, q), opt);
  ASSERT_FALSE(res.solutions.empty()) << res.reason;
  ASSERT_EQ(res.solutions.size() % 2, 0u);
  for (const JointVector& s : res.solutions) {
    ASSERT_TRUE(within_limits(robot, s));
    JointVector twin = s;
    twin[5] += s[5] > 0 ? -2 * M_PI : 2 * M_PI;
    const bool found = std::any_of(res.solutions.begin(), res.solutions.end(),
                                   [&](const JointVector& o) { return (o - twin).cwiseAbs().maxCoeff() < 1e-12; });
    EXPECT_TRUE(found) << "no turn copy of a solution with q6 = " << s[5];
  }
  // Exactly the in-limit copies of the branches found without the option (same starts, same order).
  opt.within_limits = false;
  const auto expected = turn_copies_within_limits(robot, ik_numeric(robot, fk(robot, q), opt).solutions);
  ASSERT_EQ(expected.size(), res.solutions.size());
  for (std::size_t k = 0; k < expected.size(); ++k) EXPECT_EQ(expected[k], res.solutions[k]) << k;
}

TEST(TurnCopies, EveryCombinationInsideTheLimitsInOrder) {
  RobotModel robot = load_robot("aubo_i5");
  robot.joints[0].lower_rad = -3 * M_PI;  // q1 = 0.5: copies 0.5 - 2 pi, 0.5, 0.5 + 2 pi
  robot.joints[0].upper_rad = 3 * M_PI;
  robot.joints[3].lower_rad = -M_PI;  // q4 = 3: copies 3 - 2 pi, 3
  robot.joints[3].upper_rad = 3.1;
  JointVector q(6);
  q << 0.5, 0.1, 0.2, 3.0, 0.3, 0.4;
  JointVector outside = q;
  outside[1] = 3.1;  // beyond joint 2's +-175 deg with no copy inside: dropped
  const auto copies = turn_copies_within_limits(robot, {q, outside});
  ASSERT_EQ(copies.size(), 3u);  // q4 = 3 - 2 pi < -pi is outside, so q4 keeps one copy
  EXPECT_EQ(copies[0], q);  // the solution itself first
  EXPECT_DOUBLE_EQ(copies[1][0], 0.5 - 2 * M_PI);
  EXPECT_DOUBLE_EQ(copies[2][0], 0.5 + 2 * M_PI);
  robot.joints[3].lower_rad = 3 - 2 * M_PI - 0.01;  // now both copies of q4 fit: 3 x 2 combinations
  const auto six = turn_copies_within_limits(robot, {q});
  ASSERT_EQ(six.size(), 6u);
  EXPECT_EQ(six[0], q);
  EXPECT_DOUBLE_EQ(six[1][0], 0.5 - 2 * M_PI);  // then the first joint varies fastest
  EXPECT_DOUBLE_EQ(six[1][3], 3 - 2 * M_PI);
  EXPECT_DOUBLE_EQ(six[2][0], 0.5);
  EXPECT_DOUBLE_EQ(six[2][3], 3 - 2 * M_PI);
  EXPECT_DOUBLE_EQ(six[5][0], 0.5 + 2 * M_PI);
  EXPECT_DOUBLE_EQ(six[5][3], 3.0);
  for (const auto& c : six) EXPECT_TRUE(within_limits(robot, c));
  robot.joints[0].lower_rad = -1e9;  // more copies than anyone wants
  EXPECT_THROW(turn_copies_within_limits(robot, {q}), InfeasibleError);
  EXPECT_THROW(turn_copies_within_limits(robot, {JointVector::Zero(5)}), InputError);
}

TEST(IkNumeric, BadOptionsAreInputErrors) {
  const RobotModel robot = load_robot("aubo_i5");
  const Eigen::Isometry3d pose = fk(robot, JointVector::Constant(6, 0.3));
  auto error_key = [](const std::function<void()>& f) -> std::optional<std::string> {
    try {
      f();
    } catch (const InputError& e) {
      return e.where().key;
    }
    return std::nullopt;
  };
  const JointVector short_seed = JointVector::Zero(5);
  EXPECT_EQ(error_key([&] { ik_numeric(robot, pose, {}, &short_seed); }), "seed_q");
  IkOptions opt;
  opt.tolerance = 0;
  EXPECT_EQ(error_key([&] { ik_numeric(robot, pose, opt); }), "tolerance");
  opt = {};
  opt.restarts = -1;
  EXPECT_EQ(error_key([&] { ik_numeric(robot, pose, opt); }), "restarts");
}

}  // namespace
}  // namespace pickopt
