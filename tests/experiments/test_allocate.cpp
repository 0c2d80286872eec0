// Issue 12, one allocation run (experiments/allocate.hpp): the time objective's per-arm matrices obey the triangle
// inequality (the makespan bound needs it) for both motion profiles, a tour's cost is its segments' synchronised
// times plus the dwell recomputed from the IK branches, the distance objective on a layout reports each arm's time,
// and the time objective is refused without robots or with the circle reach.
#include <gmock/gmock.h>

#include <cmath>

#include "pickopt/core/ik.hpp"
#include "pickopt/core/rng.hpp"
#include "pickopt/experiments/allocate.hpp"
#include "pickopt_test.hpp"

namespace pickopt::experiments {
namespace {

using ::testing::HasSubstr;

allocation::Layout two_arms(const std::string& extra = "") {
  return allocation::parse_layout("plane_height_m: 0.6\nrobot: aubo_i5\napproach: vertical-up\npre_pick_offset_m: 0.1\ndwell_s: 2\n"
                                  "row: {arms: 2, spacing_m: 1.0}\n" + extra, "two.yaml");
}

std::vector<Fruit> union_fruits(std::size_t n, std::uint64_t seed) {  // uniform in the two 0.8 m discs
  Rng rng(seed, 0);
  std::vector<Fruit> f;
  while (f.size() < n) {
    const Eigen::Vector3d q(rng.uniform(-0.8, 1.8), rng.uniform(-0.8, 0.8), 0.6);
    if (q.head<2>().norm() <= 0.8 || (q.head<2>() - Eigen::Vector2d(1, 0)).norm() <= 0.8) f.push_back({std::to_string(f.size() + 1), q, 0});
  }
  return f;
}

TEST(AllocationTime, TheTimeMatricesObeyTheTriangleInequalityForBothProfiles) {
  const auto lp = allocation::layout_problem(two_arms(), union_fruits(25, 1), "f.csv");
  for (const auto profile : {energy::MotionProfile::Trapezoid, energy::MotionProfile::SCurve}) {
    energy::MotionOptions m;
    m.profile = profile;
    const auto costs = allocation_time_costs(lp, 2, m);
    ASSERT_EQ(costs.size(), 2u);
    for (std::size_t a = 0; a < 2; ++a) {
      std::vector<std::size_t> nodes{0};
      for (std::size_t f = 0; f < lp.problem.fruits.size(); ++f)
        if (lp.problem.reach[f] >> a & 1u) nodes.push_back(f + 1);
      ASSERT_GT(nodes.size(), 5u);
      for (const auto i : nodes)
        for (const auto j : nodes) {
          EXPECT_NEAR(costs[a]->cost(i, j), costs[a]->cost(j, i), 1e-12);
          for (const auto k : nodes) EXPECT_LE(costs[a]->cost(i, k), costs[a]->cost(i, j) + costs[a]->cost(j, k) + 1e-9) << i << " " << j << " " << k;
        }
    }
  }
}

TEST(AllocationTime, ATourCostsItsSegmentsTimesPlusTheDwell) {
  AllocateRequest q;
  q.layout = two_arms();
  q.fruits = union_fruits(12, 2);
  q.fruits_source = "f.csv";
  q.objective = AllocationObjective::Time;
  q.method = "zhang-greedy";
  const AllocateOutcome o = run_allocate(q);
  ASSERT_EQ(o.problem.cost_unit, "s");
  const auto lp = allocation::layout_problem(*q.layout, q.fruits, "f.csv");
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(6);
  for (std::size_t a = 0; a < 2; ++a) {
    const PickScene& s = lp.scenes[a];
    // recomputed: home -> (pre -> pick -> pre) per fruit -> home, branches nearest the home / the pre-pick
    JointVector at = s.initial;
    double t = 0;
    for (const auto f : o.result.arms[a].order) {
      const auto& c = lp.cycles[a].cycles[static_cast<std::size_t>(lp.cycle_of[a][f])];
      const JointVector pre = c.pre_pick.branches[static_cast<std::size_t>(closest_solution(c.pre_pick.branches, s.initial, ones))];
      const JointVector pick = c.pick.branches[static_cast<std::size_t>(closest_solution(c.pick.branches, pre, ones))];
      t += energy::segment_time(s.robot, at, pre, q.motion).time_s + 2 * energy::segment_time(s.robot, pre, pick, q.motion).time_s + 2.0;
      at = pre;
    }
    t += energy::segment_time(s.robot, at, s.initial, q.motion).time_s;
    EXPECT_NEAR(o.result.arms[a].cost, t, 1e-9);
    EXPECT_NEAR(o.arm_time_s[a], t, 1e-9);
  }
  EXPECT_NEAR(o.result.makespan, std::max(o.result.arms[0].cost, o.result.arms[1].cost), 1e-12);
}

TEST(AllocationTime, TheDistanceObjectiveOnALayoutStillReportsEachArmsTime) {
  AllocateRequest q;
  q.layout = two_arms();
  q.fruits = union_fruits(10, 3);
  q.fruits_source = "f.csv";
  const AllocateOutcome o = run_allocate(q);
  EXPECT_EQ(o.problem.cost_unit, "m");
  for (std::size_t a = 0; a < 2; ++a) {
    EXPECT_TRUE(std::isfinite(o.arm_time_s[a]));
    EXPECT_NEAR(o.result.arms[a].cost, o.result.arms[a].length_m, 1e-12);
  }
  const auto j = allocate_json(o);
  EXPECT_EQ(j["objective"], "distance");
  EXPECT_TRUE(j["arms"][0]["time_s"].is_number());
}

TEST(AllocationTime, TheTimeObjectiveNeedsRobotsAndIkReach) {
  AllocateRequest q;
  q.fruits = union_fruits(5, 4);
  q.fruits_source = "f.csv";
  q.objective = AllocationObjective::Time;
  q.objective_where = {"command line", 0, "--objective"};
  auto e = test::input_error([&] { run_allocate(q); });
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->where().key, "--objective");
  EXPECT_THAT(e->what(), HasSubstr("no robots"));
  q.layout = two_arms("reach: circle\n");
  e = test::input_error([&] { run_allocate(q); });
  ASSERT_TRUE(e.has_value());
  EXPECT_THAT(e->what(), HasSubstr("reach: circle"));
}

}  // namespace
}  // namespace pickopt::experiments
