// Issue 10, picking scenes and cycles: waypoint poses, every branch through FK, unreachable fruits reported with
// their reason, grades and drop-offs, scene file errors.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "pickopt/core/picking.hpp"
#include "pickopt/core/robot_io.hpp"
#include "pickopt_test.hpp"

namespace pickopt {
namespace {

using ::testing::HasSubstr;

PickScene aubo_scene(std::vector<Fruit> fruits) {
  PickScene s;
  s.source = "test scene";
  s.robot = load_robot("aubo_i5");
  s.fruits = std::move(fruits);
  s.drop_offs = {{"box", Eigen::Vector3d(0.3, -0.3, 0.3)}};
  s.initial = JointVector::Zero(6);
  return s;
}

std::vector<Fruit> front_fruits() {
  return {{"1", Eigen::Vector3d(0.5, 0.1, 0.4), 130}, {"2", Eigen::Vector3d(0.45, -0.2, 0.5), 110},
          {"3", Eigen::Vector3d(0.3, 0.4, 0.3), 98}};
}

TEST(Picking, EveryBranchReachesItsWaypointAndThePrePickBacksOffAlongTheApproach) {
  for (Approach a : {Approach::Horizontal, Approach::VerticalUp}) {
    SCOPED_TRACE(to_string(a));
    PickScene s = aubo_scene(front_fruits());
    s.approach = a;
    s.pre_pick_offset_m = 0.03;
    const PickCycles c = build_pick_cycles(s);
    ASSERT_EQ(c.cycles.size(), 3u) << (c.unreachable.empty() ? "" : c.unreachable[0].reason);
    ASSERT_EQ(c.drop_offs.size(), 1u);
    EXPECT_FALSE(c.drop_offs[0].branches.empty());
    for (const auto& cy : c.cycles) {
      const Fruit& f = s.fruits[cy.fruit];
      EXPECT_TRUE(cy.pick.pose.translation().isApprox(f.position_m, 1e-12));
      const Eigen::Vector3d z = cy.pick.pose.linear().col(2);
      EXPECT_NEAR((cy.pick.pose.translation() - cy.pre_pick.pose.translation()).norm(), 0.03, 1e-12);
      EXPECT_TRUE((cy.pick.pose.translation() - cy.pre_pick.pose.translation()).normalized().isApprox(z, 1e-12));
      if (a == Approach::VerticalUp) EXPECT_TRUE(z.isApprox(Eigen::Vector3d::UnitZ(), 1e-12));
      else EXPECT_NEAR(z.z(), 0.0, 1e-12);  // horizontal approach
      EXPECT_TRUE(test::is_rotation(cy.pick.pose.linear()));
      for (const Waypoint* w : {&cy.pre_pick, &cy.pick}) {
        EXPECT_FALSE(w->branches.empty());
        EXPECT_LE(w->branches.size(), 8u);
        for (const auto& q : w->branches) {
          EXPECT_TRUE(test::poses_near(fk(s.robot, q), w->pose, 1e-9));
          EXPECT_TRUE(within_limits(s.robot, q));
        }
      }
    }
    for (const auto& q : c.drop_offs[0].branches) EXPECT_TRUE(test::poses_near(fk(s.robot, q), drop_off_pose(s.drop_offs[0]), 1e-9));
  }
}

TEST(Picking, UnreachableFruitsAreReportedWithTheirReasonAndExcluded) {
  auto fruits = front_fruits();
  fruits.push_back({"far", Eigen::Vector3d(3.0, 0, 0.4), 0});
  PickScene s = aubo_scene(fruits);
  const PickCycles c = build_pick_cycles(s);
  EXPECT_EQ(c.cycles.size(), 3u);
  ASSERT_EQ(c.unreachable.size(), 1u);
  EXPECT_EQ(c.unreachable[0].id, "far");
  EXPECT_EQ(c.unreachable[0].fruit, 3u);
  EXPECT_THAT(c.unreachable[0].reason, HasSubstr("pick point (3, 0, 0.4) m"));
}

TEST(Picking, ADropOffOutOfReachOrABadInitialConfigurationIsInfeasible) {
  PickScene s = aubo_scene(front_fruits());
  s.drop_offs[0].position_m = Eigen::Vector3d(2, 2, 2);
  try {
    build_pick_cycles(s);
    ADD_FAILURE() << "accepted an unreachable drop-off";
  } catch (const InfeasibleError& e) {
    EXPECT_THAT(e.what(), HasSubstr("drop-off box at (2, 2, 2) m"));
  }
  s = aubo_scene(front_fruits());
  s.initial[1] = 4.0;  // beyond +-175 deg
  EXPECT_THROW(build_pick_cycles(s), InfeasibleError);
}

TEST(Picking, GradesSendFruitToTheirDropOffByMass) {
  PickScene s = aubo_scene(front_fruits());
  s.drop_offs = {{"premium", Eigen::Vector3d(0.3, -0.3, 0.3)}, {"one", Eigen::Vector3d(0.25, -0.35, 0.3)}, {"two", Eigen::Vector3d(0.2, -0.4, 0.3)}};
  s.grades = ma2023_grades(0, 1, 2);
  EXPECT_EQ(drop_off_of(s, s.fruits[0], {}), 0u);  // 130 g: premium (from 121.735 g, Ma Table 1)
  EXPECT_EQ(drop_off_of(s, s.fruits[1], {}), 1u);  // 110 g: level 1
  EXPECT_EQ(drop_off_of(s, s.fruits[2], {}), 2u);  // 98 g: level 2
  const PickCycles c = build_pick_cycles(s);
  ASSERT_EQ(c.cycles.size(), 3u);
  EXPECT_EQ(c.cycles[1].drop_off, 1u);
  Fruit massless{"m", Eigen::Vector3d(0.5, 0, 0.4), 0};
  EXPECT_THROW(drop_off_of(s, massless, {"f.csv", 0, "mass_g"}), InputError);
}

class PickingScene : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("pickopt_scene_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
    std::ofstream(dir_ / "fruits.csv") << "id,x,y,z,mass_g\n1,0.5,0.1,0.4,130\n2,0.45,-0.2,0.5,110\n";
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string write(const std::string& text) {
    const auto p = dir_ / "scene.yaml";
    std::ofstream(p) << text;
    return p.string();
  }
  std::filesystem::path dir_;
};

TEST_F(PickingScene, AFileGivesTheSceneWithFruitRelativeToIt) {
  const PickScene s = read_pick_scene(write("robot: aubo_i5\nfruits: fruits.csv\napproach: vertical-up\npre_pick_offset_m: 0.2\n"
                                            "drop_off_m: [0.3, -0.3, 0.3]\ninitial_deg: [0, 10, 0, 0, 0, 0]\ndwell_s: 10\n"));
  EXPECT_EQ(s.robot.name, "aubo_i5");
  EXPECT_EQ(s.fruits.size(), 2u);
  EXPECT_EQ(s.approach, Approach::VerticalUp);
  EXPECT_DOUBLE_EQ(s.pre_pick_offset_m, 0.2);
  EXPECT_NEAR(s.initial[1], 10 * M_PI / 180, 1e-15);
  EXPECT_DOUBLE_EQ(s.dwell_s, 10);
  const PickScene g = read_pick_scene(write("robot: aubo_i5\nfruits: fruits.csv\ndrop_offs:\n  - {name: a, xyz_m: [0.3, -0.3, 0.3]}\n"
                                            "  - {name: b, xyz_m: [0.2, -0.4, 0.3]}\ngrades:\n  - {name: big, min_mass_g: 120, drop_off: a}\n"
                                            "  - {name: small, min_mass_g: 0, drop_off: b}\n"));
  ASSERT_EQ(g.grades.size(), 2u);
  const PickScene c = read_pick_scene(write("robot: aubo_i5\nfruits: fruits.csv\ndrop_off_m: none\n"));  // continuous picking
  EXPECT_TRUE(c.drop_offs.empty());
  EXPECT_TRUE(build_pick_cycles(c).drop_offs.empty());
  EXPECT_EQ(drop_off_of(g, g.fruits[1], {}), 1u);
}

TEST_F(PickingScene, BadScenesAreClearErrors) {
  const std::vector<std::pair<std::string, std::vector<std::string>>> cases{
      {"robot: aubo_i5\nfruits: fruits.csv\n", {"drop_off_m", "missing key"}},
      {"robot: aubo_i5\nfruits: fruits.csv\ndrop_off_m: [0.3, -0.3]\n", {":3", "drop_off_m", "[x, y, z]"}},
      {"robot: aubo_i5\nfruits: fruits.csv\ndrop_off_m: [0.3, -0.3, 0.3]\napproach: sideways\n", {":4", "unknown approach", "horizontal, vertical-up"}},
      {"robot: aubo_i5\nfruits: fruits.csv\ndrop_off_m: [0.3, -0.3, 0.3]\npre_pick_offset_m: -1\n", {":4", "pre_pick_offset_m"}},
      {"robot: aubo_i5\nfruits: fruits.csv\ndrop_off_m: [0.3, -0.3, 0.3]\ninitial_deg: [0, 0]\n", {":4", "expected 6 joint angles"}},
      {"robot: aubo_i5\nfruits: fruits.csv\ndrop_off_m: [0.3, -0.3, 0.3]\ndwel_s: 3\n", {":4", "unknown key", "dwell_s"}},
      {"robot: aubo_i5\nfruits: nope.csv\ndrop_off_m: [0.3, -0.3, 0.3]\n", {"nope.csv"}},
      {"fruits: fruits.csv\ndrop_off_m: [0.3, -0.3, 0.3]\n", {"robot", "missing key"}},
      {"robot: aubo_i5\nfruits: fruits.csv\ndrop_offs: [{name: a, xyz_m: [0.3, -0.3, 0.3]}]\ngrades: [{name: g, min_mass_g: 0, drop_off: c}]\n",
       {":4", "no drop-off of this name"}},
  };
  for (const auto& [text, pieces] : cases) {
    SCOPED_TRACE(text);
    try {
      read_pick_scene(write(text));
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      for (const auto& p : pieces) EXPECT_THAT(e.what(), HasSubstr(p));
    }
  }
}

}  // namespace
}  // namespace pickopt
