// Issue 12, multi-arm allocation (allocation/allocation.hpp): regions of a row of arms against their analytic
// construction, Zhang's greedy against hand-worked allocations written from the paper's rule (4.1), the balanced
// allocation's least largest volume against brute force, every fruit allocated once or reported unreachable, and
// bad layouts. The makespan method's tests are in test_makespan.cpp.
#include <gmock/gmock.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "pickopt/allocation/allocation.hpp"
#include "pickopt/core/rng.hpp"
#include "allocation_support.hpp"
#include "pickopt_test.hpp"

namespace pickopt::allocation {
namespace {

using ::testing::HasSubstr;

using test_support::fruits_at;
using test_support::random_fruits;
using test_support::row;

/// Every reachable fruit exactly once, to an arm that reaches it.
void expect_partition(const AllocationProblem& p, const std::vector<std::vector<std::size_t>>& sets) {
  std::vector<int> seen(p.fruits.size(), 0);
  for (std::size_t a = 0; a < sets.size(); ++a)
    for (const auto f : sets[a]) {
      ++seen[f];
      EXPECT_TRUE(p.reach[f] >> a & 1u) << "fruit " << f << " to arm " << a << " which does not reach it";
    }
  for (std::size_t f = 0; f < p.fruits.size(); ++f) EXPECT_EQ(seen[f], p.reach[f] ? 1 : 0) << "fruit " << f;
}

TEST(Regions, TwoAndThreeArmsInARowMatchTheDiscConstruction) {
  // two discs of 0.8 m, 1 m apart: left only, right only, both (Zhang Fig. 13: P1, P2, P3)
  const auto two = row(2, fruits_at({{-0.5, 0}, {0.5, 0.2}, {1.7, 0}, {0.45, -0.3}, {3, 0}}));
  const auto r2 = regions(two);
  ASSERT_EQ(r2.size(), 3u);
  EXPECT_EQ(r2[0].arms, 1u);
  EXPECT_EQ(r2[0].fruits, (std::vector<std::size_t>{0}));
  EXPECT_EQ(r2[1].arms, 2u);
  EXPECT_EQ(r2[2].arms, 3u);
  EXPECT_EQ(r2[2].fruits, (std::vector<std::size_t>{1, 3}));
  EXPECT_EQ(unreachable(two), (std::vector<std::size_t>{4}));
  // three in a row: the outer discs (2 m apart) do not meet, so at most 5 regions; every fruit's arm set is
  // exactly the discs that contain it
  const auto three = row(3, random_fruits(200, 3, 4));
  for (std::size_t f = 0; f < three.fruits.size(); ++f) {
    EXPECT_FALSE((three.reach[f] & 5u) == 5u) << "fruit " << f << " reached by arms 1 and 3";
    for (std::size_t a = 0; a < 3; ++a)
      EXPECT_EQ(static_cast<bool>(three.reach[f] >> a & 1u), (three.fruits[f] - Eigen::Vector2d(static_cast<double>(a), 0)).norm() <= 0.8);
  }
  EXPECT_EQ(regions(three).size(), 5u);
}

TEST(ZhangGreedy, HandWorkedAllocationsFromThePapersRule) {
  // Zhang Table 7, group 20: P1 5, P2 12, P3 3 -> R1 8, R2 12 (the shared region goes whole to the smaller arm)
  std::vector<Eigen::Vector2d> xy;
  for (int i = 0; i < 5; ++i) xy.push_back({-0.6 + 0.05 * i, 0.1});   // left only
  for (int i = 0; i < 12; ++i) xy.push_back({1.3 + 0.02 * i, 0.1});  // right only
  for (int i = 0; i < 3; ++i) xy.push_back({0.5, -0.2 + 0.1 * i});   // both
  const auto p = row(2, fruits_at(xy));
  const auto sets = zhang_greedy_sets(p);
  EXPECT_EQ(sets[0].size(), 8u);
  EXPECT_EQ(sets[1].size(), 12u);
  expect_partition(p, sets);
  // ties in volume go to the lower arm. Singles: fruit 1 -> arm 1, fruit 6 (x = 1, y = 0.2) -> arm 2, fruit 2 -> arm 3
  // (volumes 1, 1, 1); region {1, 2} (fruit 3): tie -> arm 1; region {2, 3} (fruits 4, 5): tie -> arm 2
  const auto tie = row(3, fruits_at({{-0.5, 0}, {2.5, 0}, {0.5, 0}, {1.5, 0}, {1.5, 0.1}, {1, 0.2}}));
  const auto t = zhang_greedy_sets(tie);
  EXPECT_EQ(t[0], (std::vector<std::size_t>{0, 2}));
  EXPECT_EQ(t[1], (std::vector<std::size_t>{3, 4, 5}));
  EXPECT_EQ(t[2], (std::vector<std::size_t>{1}));
}

TEST(BalancedFruit, ItsLargestVolumeIsTheLeastOverEveryAllocation) {
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    const auto p = row(seed % 2 ? 2 : 3, random_fruits(9, seed % 2 ? 2 : 3, seed));
    const auto sets = balanced_fruit_sets(p);
    expect_partition(p, sets);
    std::size_t largest = 0;
    for (const auto& s : sets) largest = std::max(largest, s.size());
    // brute force over every allocation of the reachable fruits
    std::size_t best = p.fruits.size();
    const std::size_t m = p.arms.size();
    std::vector<std::size_t> choice(p.fruits.size(), 0);
    while (true) {
      std::vector<std::size_t> vol(m, 0);
      bool ok = true;
      for (std::size_t f = 0; f < p.fruits.size() && ok; ++f) ok = p.reach[f] >> choice[f] & 1u, ++vol[choice[f]];
      if (ok) best = std::min(best, *std::max_element(vol.begin(), vol.end()));
      std::size_t k = 0;
      while (k < choice.size() && ++choice[k] == m) choice[k++] = 0;
      if (k == choice.size()) break;
    }
    EXPECT_EQ(largest, best) << "seed " << seed;
    std::size_t greedy = 0;
    for (const auto& s : zhang_greedy_sets(p)) greedy = std::max(greedy, s.size());
    EXPECT_LE(largest, greedy);
  }
}

TEST(Layouts, BadRowsAndFruitsOffThePlaneAreInputErrors) {
  const auto f = fruits_at({{0.1, 0.1}});
  RowLayout l;
  l.arms = 0;
  auto e = test::input_error([&] { row_problem(l, f, "f.csv"); });
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->where().key, "arms");
  l.arms = 2;
  l.spacing_m = 0;
  e = test::input_error([&] { row_problem(l, f, "f.csv"); });
  ASSERT_TRUE(e.has_value());
  EXPECT_THAT(e->what(), HasSubstr("overlap"));
  l.spacing_m = 1;
  l.reach_radius_m = -1;
  EXPECT_TRUE(test::input_error([&] { row_problem(l, f, "f.csv"); }).has_value());
  auto off = fruits_at({{0.1, 0.1}, {0.2, 0.1}});
  off[1].position_m.z() = 0.9;
  e = test::input_error([&] { row(2, off); });
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->where().file, "fruits.csv");
  EXPECT_THAT(e->where().key, HasSubstr("row 2"));
  const auto unknown = test::input_error([] { allocation_methods().create("greedy", {}, {"option", 0, "--method"}); });
  ASSERT_TRUE(unknown.has_value());
  EXPECT_THAT(unknown->allowed(), HasSubstr("zhang-greedy"));
}

}  // namespace
}  // namespace pickopt::allocation

namespace pickopt::allocation {
namespace {

AllocationProblem two_homes(std::vector<Eigen::Vector2d> fruits) {
  AllocationProblem p;
  p.arms = {{"a", {0, 0}, {0, 0}}, {"b", {2, 0}, {2, 0}}};
  p.fruits = std::move(fruits);
  for (std::size_t f = 0; f < p.fruits.size(); ++f) p.fruit_ids.push_back(std::to_string(f + 1)), p.reach.push_back(3u);
  return p;
}

TEST(Separation, TheClosestApproachOfTwoSimultaneousToursIsExact) {
  // a: (0,0) -> (1,0) -> home at unit speed; b: (2,0) -> (1.2,0) -> home. Worked by hand: 2 - 2t until t = 0.8, then
  // 0.4 while both move right, then 2t - 1.6: the closest approach is 0.4 m, first at t = 0.8.
  const auto p = two_homes({{1, 0}, {1.2, 0}});
  ArmPlan a, b;
  a.order = {0};
  b.order = {1};
  const Separation s = closest_approach(p, {a, b});
  EXPECT_NEAR(s.min_m, 0.4, 1e-12);
  EXPECT_EQ(s.arm_a, 0u);
  EXPECT_EQ(s.arm_b, 1u);
  EXPECT_GE(s.at, 0.8 - 1e-12);
  EXPECT_LE(s.at, 1.0 + 1e-12);
  // a to (1, 0.5), b to (1, -0.5) at the same pace: d(u) = (2u - 2, u) for u = t / |(1, 0.5)|, |d|^2 = 5u^2 - 8u + 4,
  // least at u = 0.8 (before they arrive 1 m apart): sqrt(0.8)
  const auto q = two_homes({{1, 0.5}, {1, -0.5}});
  a.order = {0};
  b.order = {1};
  EXPECT_NEAR(closest_approach(q, {a, b}).min_m, std::sqrt(0.8), 1e-12);
  // one arm idle at its home: the other's nearest point to that home
  ArmPlan idle;
  const auto r = two_homes({{1.5, 0.3}});
  a.order = {0};
  EXPECT_NEAR(closest_approach(r, {a, idle}).min_m, std::hypot(0.5, 0.3), 1e-12);
}

}  // namespace
}  // namespace pickopt::allocation
