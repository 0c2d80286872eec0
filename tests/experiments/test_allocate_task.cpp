// Issue 12, the runner's `allocate` task: one row per run with the regions by arm set (all seven for three arms on a
// triangle, five on a row), volumes that sum to the reachable fruits, the greedy reference, the time objective with
// IK reach, reproducible rows on any thread count, and the scenario's refusals (a layout beside row keys, bases
// beside arms, the time objective with disc reach, an unknown sequencer).
#include <gmock/gmock.h>
#include <nlohmann/json.hpp>

#include "pickopt/experiments/descriptor.hpp"
#include "pickopt/experiments/run_model.hpp"
#include "pickopt/experiments/runner.hpp"
#include "pickopt_test.hpp"
#include "runner_support.hpp"

namespace pickopt::experiments {
namespace {

using ::testing::HasSubstr;
using nlohmann::json;

using test_support::run_text;
using test_support::without_runtime;

TEST(AllocateTask, ThreeArmsOnATriangleHaveSevenRegionsAndARowFive) {
  const std::string head = "name: t\ntask: allocate\nproblem: {generate: {fruits: 60, seed: 3}, bases_m: ";
  const auto tri = run_text(head + "'0,0;1,0;0.5,0.8660254'}\nentries:\n  - {method: zhang-greedy}\n");
  const auto row = run_text(head + "'0,0;1,0;2,0'}\nentries:\n  - {method: zhang-greedy}\n");
  ASSERT_EQ(tri.size(), 1u);
  ASSERT_EQ(tri[0]["status"], "ok") << tri[0].dump();
  std::size_t regions = 0, fruits = 0;
  for (const char* k : {"R1", "R2", "R3", "R1+R2", "R1+R3", "R2+R3", "R1+R2+R3"}) {
    regions += tri[0]["region." + std::string(k)].get<std::size_t>() > 0;
    fruits += tri[0]["region." + std::string(k)].get<std::size_t>();
  }
  EXPECT_EQ(regions, 7u);  // Zhang Table 8: P1..P7
  EXPECT_EQ(fruits, 60u);  // generated inside the discs: every fruit reached
  EXPECT_EQ(row[0]["region.R1+R3"], 0);  // 2 m apart, 0.8 m reach
  EXPECT_EQ(row[0]["region.R1+R2+R3"], 0);
  EXPECT_EQ(tri[0]["volume.R1"].get<int>() + tri[0]["volume.R2"].get<int>() + tri[0]["volume.R3"].get<int>(), 60);
  EXPECT_EQ(tri[0]["reduction_vs_greedy_pct"], 0.0);
}

TEST(AllocateTask, MakespanRowsCarryTheGreedyReferenceAndAreThreadIndependent) {
  const std::string d = "name: t\ntask: allocate\nproblem: {generate: {fruits: 9}, arms: 2}\nsweep: {grid: {problem.generate.seed: [1, 2, 3]}}\n"
                        "entries:\n  - {method: makespan}\n  - {method: zhang-greedy}\n";
  const auto rows = run_text(d);
  ASSERT_EQ(rows.size(), 6u);
  for (const auto& r : rows) {
    ASSERT_EQ(r["status"], "ok") << r.dump();
    EXPECT_LE(r["makespan"].get<double>(), r["greedy_makespan"].get<double>() + 1e-12);
    EXPECT_GE(r["reduction_vs_greedy_pct"].get<double>(), 0.0);
    if (r["method"] == "makespan") {
      EXPECT_EQ(r["proven"], 1);
    }
  }
  EXPECT_EQ(without_runtime(rows), without_runtime(run_text(d, 2)));
}

TEST(AllocateTask, TheTimeObjectiveWithIkReachTimesEachArm) {
  const auto rows = run_text("name: t\ntask: allocate\nproblem: {generate: {fruits: 8}, arms: 2, reach: ik, objective: time, dwell_s: 1}\n"
                             "entries:\n  - {method: makespan}\n");
  ASSERT_EQ(rows[0]["status"], "ok") << rows[0].dump();
  EXPECT_EQ(rows[0]["makespan_unit"], "s");
  const double slowest = std::max(rows[0]["time_s.R1"].get<double>(), rows[0]["time_s.R2"].get<double>());
  EXPECT_NEAR(rows[0]["makespan"].get<double>(), slowest, 1e-9);
}

TEST(AllocateTask, ConflictingScenarioKeysAreRefusedAtTheirLines) {
  auto refused = [](const std::string& problem, const std::string& needle, int line) {
    try {
      run_text("name: t\ntask: allocate\nproblem:\n" + problem + "entries:\n  - {method: zhang-greedy}\n");
      ADD_FAILURE() << "accepted: " << problem;
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), HasSubstr(needle)) << problem;
      EXPECT_EQ(e.where().line, line) << e.what();
    }
  };
  refused("  generate: {fruits: 5}\n  arms: 3\n  bases_m: '0,0;1,0'\n", "not both", 6);
  refused("  generate: {fruits: 5}\n  objective: time\n", "no robots", 5);
  refused("  generate: {fruits: 5}\n  sequencer: annealing\n", "annealing", 5);
  refused("  generate: {fruits: 5}\n  reach_radius_m: 0.8\n  reach: ik\n", "reach_radius_m", 5);
}

}  // namespace
}  // namespace pickopt::experiments
