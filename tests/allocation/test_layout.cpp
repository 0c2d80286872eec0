// Issue 12, multi-arm layout files (allocation/layout.hpp): rows and explicit arms, homes projected by FK, reach by IK
// per fruit (matching a direct IK query), the circle fit against IK along its own rays, reach invariant under turning
// the whole layout, and bad layouts (overlapping bases, zero arms, both row and arms, homes outside the limits, fruits
// off the plane).
#include <gmock/gmock.h>

#include <cmath>

#include "pickopt/allocation/layout.hpp"
#include "pickopt/core/ik.hpp"
#include "pickopt/core/rng.hpp"
#include "pickopt_test.hpp"

namespace pickopt::allocation {
namespace {

using ::testing::HasSubstr;

constexpr const char* kRow = R"(plane_height_m: 0.6
robot: aubo_i5
approach: vertical-up
pre_pick_offset_m: 0.1
row: {arms: 2, spacing_m: 1.0}
)";

std::vector<Fruit> plane_fruits(std::size_t n, double x0, double x1, double half_width, double z, std::uint64_t seed) {
  Rng rng(seed, 0);
  std::vector<Fruit> f;
  for (std::size_t i = 0; i < n; ++i) f.push_back({std::to_string(i + 1), Eigen::Vector3d(rng.uniform(x0, x1), rng.uniform(-half_width, half_width), z), 0});
  return f;
}

bool ik_reaches(const LayoutProblem& lp, std::size_t arm, std::size_t fruit) {
  IkOptions opt;
  opt.within_limits = true;
  const PickScene& s = lp.scenes[arm];
  return !ik(s.robot, pick_pose(s, s.fruits[fruit]), opt).solutions.empty() && !ik(s.robot, pre_pick_pose(s, s.fruits[fruit]), opt).solutions.empty();
}

TEST(LayoutFile, ARowPutsBasesSpacingApartAndHomesAtTheToolPositionOfTheHomeConfiguration) {
  const Layout l = parse_layout(kRow, "row.yaml");
  ASSERT_EQ(l.arms.size(), 2u);
  EXPECT_EQ(l.arms[1].name, "arm2");
  EXPECT_TRUE(l.arms[1].base_m.isApprox(Eigen::Vector3d(1, 0, 0)));
  const LayoutProblem lp = layout_problem(l, {{"1", Eigen::Vector3d(0.5, 0.3, 0.6), 0}}, "f.csv");
  // AUBO-i5 at q = 0 points straight up, the flange at (0, -0.2155, 1.0085) m in its base frame
  EXPECT_NEAR(lp.problem.arms[0].home.x(), 0, 1e-9);
  EXPECT_NEAR(lp.problem.arms[0].home.y(), -0.2155, 1e-9);
  EXPECT_NEAR(lp.problem.arms[1].home.x(), 1, 1e-9);
  EXPECT_TRUE(lp.fits.empty());  // reach: ik fits no circle
}

TEST(LayoutFile, IkReachIsEveryFruitsOwnIkQueryAndTheCycleOfEachReachedFruit) {
  const Layout l = parse_layout(kRow, "row.yaml");
  const auto fruits = plane_fruits(60, -1.2, 2.2, 1.0, 0.6, 3);
  const LayoutProblem lp = layout_problem(l, fruits, "f.csv");
  std::size_t reached = 0, shared = 0;
  for (std::size_t f = 0; f < fruits.size(); ++f)
    for (std::size_t a = 0; a < 2; ++a) {
      const bool r = lp.problem.reach[f] >> a & 1u;
      EXPECT_EQ(r, ik_reaches(lp, a, f)) << "fruit " << f << " arm " << a;
      EXPECT_EQ(r, lp.cycle_of[a][f] >= 0);
      if (r) {
        EXPECT_EQ(lp.cycles[a].cycles[static_cast<std::size_t>(lp.cycle_of[a][f])].fruit, f);
      }
      reached += r;
      shared += r && a == 1 && (lp.problem.reach[f] & 1u);
    }
  EXPECT_GT(reached, 10u);  // the sample is not degenerate: some reached, some shared, some not
  EXPECT_GT(shared, 0u);
  EXPECT_LT(reached, 120u);
}

TEST(LayoutFile, TheCircleFitMatchesIkAlongItsRaysAndReportsItsDisagreementsOnTheFruits) {
  const Layout l = parse_layout(std::string(kRow) + "reach: circle\n", "row.yaml");
  const CircleFit fit = fit_reach_circle(l, 0, 12);
  // AUBO-i5, plane 0.6 m up, tool from below with a 0.1 m pre-pick: 0.7954 m (Zhang Fig. 11c, Monte Carlo of the
  // flange: 0.80 m); the arm is symmetric about its first axis, so every ray agrees
  EXPECT_NEAR(fit.outer_radius_m, 0.7954, 1e-3);
  EXPECT_LT(fit.outer_spread_m, 1e-3);
  EXPECT_GT(fit.inner_radius_m, 0.05);  // not under its own shoulder
  EXPECT_LE(fit.inner_radius_m, fit.outer_radius_m);
  const auto fruits = plane_fruits(80, -1.2, 2.2, 1.0, 0.6, 5);
  const LayoutProblem lp = layout_problem(l, fruits, "f.csv");
  ASSERT_EQ(lp.fits.size(), 2u);
  EXPECT_EQ(lp.fits[0].fruits, 80u);
  for (std::size_t a = 0; a < 2; ++a) {
    std::size_t differ = 0;
    for (std::size_t f = 0; f < fruits.size(); ++f) {
      const double r = (fruits[f].position_m.head<2>() - l.arms[a].base_m.head<2>()).norm();
      const bool circle = r >= lp.fits[a].inner_radius_m && r <= lp.fits[a].outer_radius_m;
      EXPECT_EQ(static_cast<bool>(lp.problem.reach[f] >> a & 1u), circle) << "reach: circle uses the annulus";
      differ += circle != ik_reaches(lp, a, f);
      // a disagreement lies within the fit's own spread of the annulus' edges
      if (circle != ik_reaches(lp, a, f)) {
        EXPECT_LE(std::min(std::abs(r - lp.fits[a].inner_radius_m), std::abs(r - lp.fits[a].outer_radius_m)),
                  std::max(lp.fits[a].inner_spread_m, lp.fits[a].outer_spread_m) + 1e-3);
      }
    }
    EXPECT_EQ(lp.fits[a].disagreements, differ);
  }
}

TEST(LayoutFile, TurningTheWholeLayoutAndItsFruitsKeepsEveryReach) {
  const std::string arms = R"(plane_height_m: 0.6
robot: aubo_i5
arms:
  - {name: a, base_m: [0, 0, 0], yaw_deg: 0}
  - {name: b, base_m: [1, 0, 0], yaw_deg: 0}
)";
  const std::string turned = R"(plane_height_m: 0.6
robot: aubo_i5
arms:
  - {name: a, base_m: [0, 0, 0], yaw_deg: 30}
  - {name: b, base_m: [0.8660254037844387, 0.5, 0], yaw_deg: 30}
)";
  const auto fruits = plane_fruits(40, -1, 2, 1, 0.6, 7);
  auto rotated = fruits;
  const Eigen::AngleAxisd turn(M_PI / 6, Eigen::Vector3d::UnitZ());
  for (auto& f : rotated) f.position_m = turn * f.position_m;
  const auto p = layout_problem(parse_layout(arms, "a.yaml"), fruits, "f.csv").problem;
  const auto q = layout_problem(parse_layout(turned, "t.yaml"), rotated, "f.csv").problem;
  EXPECT_EQ(p.reach, q.reach);
}

TEST(LayoutFile, BadLayoutsAreInputErrorsAtTheirKey) {
  auto err = [](const std::string& yaml) { return test::input_error([&] { parse_layout(yaml, "bad.yaml"); }); };
  auto e = err("plane_height_m: 0.6\nrobot: aubo_i5\nrow: {arms: 0, spacing_m: 1}\n");
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->where().key, "row.arms");
  e = err("plane_height_m: 0.6\nrobot: aubo_i5\narms:\n  - {base_m: [0, 0, 0]}\n  - {base_m: [0.1, 0, 0]}\n");
  ASSERT_TRUE(e.has_value());
  EXPECT_THAT(e->what(), HasSubstr("overlap"));
  EXPECT_EQ(e->where().line, 5);
  e = err("plane_height_m: 0.6\nrobot: aubo_i5\nrow: {arms: 2, spacing_m: 1}\narms: []\n");
  ASSERT_TRUE(e.has_value());
  EXPECT_THAT(e->what(), HasSubstr("not both"));
  e = err("plane_height_m: 0.6\nrobot: aubo_i5\nhome_deg: [0, 0, 0, 0, 0, 190]\nrow: {arms: 2, spacing_m: 1}\n");
  ASSERT_TRUE(e.has_value());
  EXPECT_THAT(e->what(), HasSubstr("joint limits"));
  e = err("plane_height_m: 0.6\nrobot: aubo_i5\nhome_deg: [0, 0]\nrow: {arms: 2, spacing_m: 1}\n");
  ASSERT_TRUE(e.has_value());
  EXPECT_THAT(e->what(), HasSubstr("expected 6 joint angles"));
  e = err("plane_height_m: 0.6\nrobot: aubo_i5\nrow: {arms: 2, spacing: 1}\n");
  ASSERT_TRUE(e.has_value());
  EXPECT_THAT(e->what(), HasSubstr("spacing_m"));
  e = err("plane_height_m: 0.6\nrobot: no_such_robot\nrow: {arms: 2, spacing_m: 1}\n");
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->where().key, "robot");
  e = err("robot: aubo_i5\nrow: {arms: 2, spacing_m: 1}\n");
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->where().key, "plane_height_m");
  const Layout l = parse_layout(kRow, "row.yaml");
  e = test::input_error([&] { layout_problem(l, {{"1", Eigen::Vector3d(0.2, 0.1, 0.6)}, {"x", Eigen::Vector3d(0.2, 0.1, 0.7)}}, "f.csv"); });
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->where().file, "f.csv");
  EXPECT_THAT(e->where().key, HasSubstr("row 2 (fruit x)"));
}

}  // namespace
}  // namespace pickopt::allocation

namespace pickopt::allocation {
namespace {

TEST(LayoutFile, ReachIsHonouredPerFruitWhereANaiveMultiDepotEncodingIsNot) {
  // Two AUBO-i5 0.6 m apart; a fruit 5 cm from arm 1's axis lies inside its inner hole (the IK annulus starts at
  // ~0.12 m) but in arm 2's reach. A naive multi-depot encoding (one tour problem over every fruit with each arm's
  // home as a depot, i.e. each fruit to its nearest depot) sends it to arm 1, which cannot pick it.
  const Layout l = parse_layout("plane_height_m: 0.6\nrobot: aubo_i5\nrow: {arms: 2, spacing_m: 0.6}\n", "close.yaml");
  const std::vector<Fruit> fruits{{"hole", {0.05, 0.0, 0.6}, 0}, {"a", {-0.4, 0.2, 0.6}, 0}, {"b", {0.9, -0.2, 0.6}, 0}};
  const LayoutProblem lp = layout_problem(l, fruits, "f.csv");
  ASSERT_EQ(lp.problem.reach[0], 2u) << "the test's premise: only arm 2 reaches the fruit in arm 1's hole";
  const auto nearest_depot = [&](std::size_t f) {
    return (lp.problem.fruits[f] - lp.problem.arms[0].base).norm() <= (lp.problem.fruits[f] - lp.problem.arms[1].base).norm() ? 0u : 1u;
  };
  EXPECT_EQ(nearest_depot(0), 0u);  // the naive encoding's choice: an arm that cannot reach it
  for (const char* m : {"zhang-greedy", "balanced-fruit", "makespan"}) {
    const AllocationResult r = allocation_methods().create(m)->allocate(lp.problem, Sequencer{});
    for (std::size_t a = 0; a < r.arms.size(); ++a)
      for (const auto f : r.arms[a].order) EXPECT_TRUE(lp.problem.reach[f] >> a & 1u) << m << ": fruit " << f << " to arm " << a;
    EXPECT_EQ(std::count(r.arms[1].order.begin(), r.arms[1].order.end(), 0u), 1) << m;
  }
}

}  // namespace
}  // namespace pickopt::allocation
