// Issue 9, tasks: the task registry (sequence, calibrate, handeye, workspace), scenario schemas with generators
// and synthetic calibration data, every problem of a descriptor reported at once, overrides, row outputs.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <cstdlib>
#include <filesystem>
#include <set>

#include "pickopt/core/fruits.hpp"
#include "pickopt/experiments/descriptor.hpp"
#include "pickopt/experiments/report.hpp"
#include "pickopt/experiments/run_model.hpp"
#include "pickopt/experiments/runner.hpp"
#include "pickopt/experiments/task.hpp"
#include "pickopt_test.hpp"
#include "runner_support.hpp"

namespace pickopt::experiments {
namespace {

using ::testing::HasSubstr;
using nlohmann::json;

using test_support::run_text;
using test_support::without_runtime;


TEST(Tasks, RegistryListsTheShippedTasksAndRefusesUnknownNames) {
  std::vector<std::string> names;
  for (const auto& t : tasks().list()) names.push_back(t.name);
  EXPECT_EQ(names, (std::vector<std::string>{"sequence", "calibrate", "handeye", "workspace", "plan", "moves", "allocate"}));
  try {
    parse_descriptor("name: t\ntask: calibrat\nentries: [{method: rigid-svd}]\n", "t.yaml");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().line, 2);
    EXPECT_THAT(e.what(), HasSubstr("did you mean 'calibrate'"));
  }
}

// Every task: every registered method runs on the task's default-like scenario (the property the registry owes).
TEST(Tasks, EveryScenarioParametersAllowedRangeReadsAsNumbersInOrder) {
  // seeds reach 1.8e19, beyond long long: the range must not wrap to a negative upper bound
  for (const auto& info : tasks().list())
    for (const ScenarioParam& p : tasks().create(info.name)->scenario().params()) {
      const std::string a = p.allowed();
      EXPECT_FALSE(a.empty()) << info.name << " " << p.key;
      EXPECT_EQ(a.find(", -"), std::string::npos) << info.name << " " << p.key << ": " << a;
    }
  const auto plan = tasks().create("plan");
  const ScenarioParam* seed = plan->scenario().find("generate.seed");
  ASSERT_NE(seed, nullptr);
  EXPECT_EQ(seed->allowed(), "[0, 18000000000000000000]");
}

TEST(Tasks, EveryMethodOfEveryTaskRunsAndGivesItsHeadlineMetrics) {
  const std::map<std::string, std::string> scenario{
      {"sequence", "problem: {generate: {fruits: 7}}\n"},
      {"calibrate", "problem: {synthetic: {pairs: 12}}\n"},
      {"handeye", "problem: {synthetic: {pairs: 10}}\n"},
      {"workspace", "problem: {robot: aubo_i5}\n"},
      {"plan", "problem: {generate: {fruits: 5}}\n"},
      {"moves", "problem: {moves: 10}\n"},
      {"allocate", "problem: {generate: {fruits: 8}}\n"}};
  for (const auto& info : tasks().list()) {
    const auto task = tasks().create(info.name);
    for (const auto& m : task->methods()) {
      SCOPED_TRACE(info.name + " / " + m.name);
      std::string set;
      if (m.name == "monte-carlo") set = ", set: {samples: 2000}";
      const auto rows = run_text("name: t\ntask: " + info.name + "\n" + scenario.at(info.name) + "entries:\n  - {" + task->method_key() + ": " +
                                 m.name + set + "}\n");
      ASSERT_EQ(rows.size(), 1u);
      ASSERT_EQ(rows[0]["status"], "ok") << rows[0].dump();
      for (const auto& metric : task->headline_metrics()) {
        if (metric == "outliers_missed" || (metric == "cost" && info.name != "sequence")) continue;
        if (metric == "partial_r_given_time" && m.name == "time") continue;  // undefined: the time given the time
        EXPECT_TRUE(rows[0].contains(metric) && rows[0][metric].is_number()) << metric << " in " << rows[0].dump();
      }
    }
  }
}

TEST(Tasks, CalibrateRecoversTheTruthFromNoiseFreePairsWithEveryMethod) {
  for (const auto& m : tasks().create("calibrate")->methods()) {
    SCOPED_TRACE(m.name);
    const auto rows = run_text("name: t\ntask: calibrate\nproblem: {synthetic: {pairs: 15, noise_m: 0}}\nentries:\n  - {method: " + m.name + "}\n");
    ASSERT_EQ(rows[0]["status"], "ok") << rows[0].dump();
    EXPECT_LT(rows[0]["rotation_error_deg"].get<double>(), 1e-5);
    EXPECT_LT(rows[0]["translation_error_mm"].get<double>(), 1e-4);
  }
}

TEST(Tasks, CalibrateDataArePairedAcrossMethodsAndDifferAcrossRepetitions) {
  // rigid-svd and ceres (no robust loss) solve the same least-squares problem: on the same data their RMS agree.
  const auto rows = run_text("name: t\ntask: calibrate\nproblem: {synthetic: {pairs: 15, noise_m: 0.003}}\n"
                             "entries:\n  - {method: rigid-svd, runs: 3}\n  - {method: ceres, runs: 3}\n");
  ASSERT_EQ(rows.size(), 6u);
  std::set<double> rms;
  for (int r = 0; r < 3; ++r) {
    EXPECT_NEAR(rows[r]["rms_mm"].get<double>(), rows[3 + r]["rms_mm"].get<double>(), 1e-6);
    rms.insert(rows[r]["rms_mm"].get<double>());
  }
  EXPECT_EQ(rms.size(), 3u);  // each repetition draws its own pairs
}

TEST(Tasks, CalibrateWithRansacFindsTheOutliers) {
  const auto rows = run_text("name: t\ntask: calibrate\nproblem: {synthetic: {pairs: 30, noise_m: 0.001, outlier_fraction: 0.2, outlier_m: 0.1}}\n"
                             "entries:\n  - {label: plain, method: rigid-svd}\n  - {label: ransac, method: rigid-svd, set: {ransac_threshold_m: 0.01}}\n");
  EXPECT_EQ(rows[0]["outliers_missed"], 6);
  EXPECT_EQ(rows[1]["outliers_missed"], 0);
  EXPECT_LT(rows[1]["translation_error_mm"].get<double>(), rows[0]["translation_error_mm"].get<double>());
  EXPECT_EQ(rows[1]["inliers"], 24);
}

TEST(Tasks, HandEyeRecoversXFromNoiseFreePairsWithEveryMethod) {
  for (const char* setup : {"eye-to-hand", "eye-in-hand"})
    for (const auto& m : tasks().create("handeye")->methods()) {
      SCOPED_TRACE(m.name + std::string(" ") + setup);
      const auto rows = run_text(std::string("name: t\ntask: handeye\nproblem: {setup: ") + setup +
                                 ", synthetic: {pairs: 12, rotation_noise_deg: 0, translation_noise_m: 0}}\nentries:\n  - {method: " + m.name + "}\n");
      ASSERT_EQ(rows[0]["status"], "ok") << rows[0].dump();
      EXPECT_LT(rows[0]["x_rotation_error_deg"].get<double>(), 1e-4);
      EXPECT_LT(rows[0]["x_translation_error_mm"].get<double>(), 1e-3);
    }
}

TEST(Tasks, RowsDoNotDependOnThreads) {
  for (const char* text : {"name: t\ntask: calibrate\nproblem: {synthetic: {pairs: 20, outlier_fraction: 0.1}}\n"
                           "entries:\n  - {method: rigid-svd, runs: 4, set: {ransac_threshold_m: 0.02}}\n  - {method: ipopt, runs: 2}\n",
                           "name: t\ntask: workspace\nentries:\n  - {method: monte-carlo, runs: 3, set: {samples: 3000}}\n"}) {
    SCOPED_TRACE(text);
    EXPECT_EQ(without_runtime(run_text(text, 1)), without_runtime(run_text(text, 3)));
  }
}

TEST(Tasks, GeneratorsPlaceFruitWhereTheirParametersSay) {
  const auto rect = generate_fruits_rectangle(200, 1.0, 0.4, 0.7, 3);
  for (const auto& f : rect) {
    EXPECT_LE(std::abs(f.position_m.x()), 0.2);
    EXPECT_LE(std::abs(f.position_m.y()), 0.5);
    EXPECT_EQ(f.position_m.z(), 0.7);
  }
  const auto clusters = generate_fruits_clusters(200, 4, 0.8, 0.05, 0.6, 3);
  for (std::size_t k = 4; k < clusters.size(); ++k)  // fruit k and k mod 4 share a bunch: within two bunch radii
    EXPECT_LE((clusters[k].position_m - clusters[k % 4].position_m).norm(), 0.1 + 1e-12);
  for (const auto& f : clusters) EXPECT_LE(f.position_m.head<2>().norm(), 0.85 + 1e-12);
  const auto trellis = generate_fruits_trellis(90, 3, 1.2, 0.6, 0.5, 0.25, 0.02, 3);
  for (std::size_t k = 0; k < trellis.size(); ++k) {
    const auto& p = trellis[k].position_m;
    EXPECT_NEAR(p.x(), 0.6, 0.02 + 1e-12);
    EXPECT_NEAR(p.z(), 0.5 + 0.25 * static_cast<double>(k % 3), 0.02 + 1e-12);
    EXPECT_LE(std::abs(p.y()), 0.6);
  }
  // through a descriptor: the shape's own parameters, and a parameter of another shape refused at its line
  const auto rows = run_text("name: t\nproblem: {generate: {fruits: 9, shape: trellis, rows: 3}, objective: distance-3d}\noutputs: {route: true}\n"
                             "entries:\n  - {solver: nearest}\n");
  ASSERT_EQ(rows[0]["route_xyz"].size(), 9u);
  EXPECT_EQ(rows[0]["instance"], "trellis9-seed2024");
  try {
    parse_descriptor("name: t\nproblem:\n  generate: {fruits: 9, shape: rectangle,\n    radius_m: 0.5}\nentries:\n  - {solver: nearest}\n", "t.yaml");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().line, 4);
    EXPECT_EQ(e.where().key, "problem.generate.radius_m");
    EXPECT_THAT(e.what(), HasSubstr("applies only when problem.generate.shape is disc or clusters"));
  }
}

TEST(Tasks, EveryProblemOfADescriptorIsReportedAtOnce) {
  try {
    parse_descriptor("name: t\nproblem:\n  generate: {fruits: 0, shap: disc}\nentries:\n  - {solver: sa, set: {alpha: 2}}\n"
                     "  - {solver: nearst}\nreference: x\n",
                     "t.yaml");
    ADD_FAILURE() << "accepted";
  } catch (const InputErrors& e) {
    ASSERT_EQ(e.errors().size(), 5u) << e.what();
    EXPECT_EQ(e.where().line, 3);
    const std::string all = e.what();
    for (const char* part : {"5 problems", "t.yaml:3: key 'problem.generate.fruits'", "did you mean 'problem.generate.shape'",
                             "t.yaml:5: key 'entries[0].set.alpha'", "t.yaml:6: key 'entries[1].solver'", "t.yaml:7: key 'reference'"})
      EXPECT_THAT(all, HasSubstr(part));
  }
}

TEST(Tasks, OverridesChangeTheDocumentBeforeItIsRead) {
  const std::string text = "name: t\nproblem: {generate: {fruits: 6}}\nentries:\n  - {label: A, solver: sa, set: {M: 5}}\n  - {solver: random}\n";
  const auto d = parse_descriptor(text, "t.yaml", ".", {"entries.A.set.M=9", "problem.generate.fruits=8", "seed=4"});
  ASSERT_EQ(d.entries.size(), 2u);
  EXPECT_EQ(d.entries[0].run.settings.front().value, "9");
  try {  // methods.LABEL.OPTION sets entries.LABEL.set.OPTION, checked like any option
    parse_descriptor(text, "t.yaml", ".", {"methods.random.x=1"});
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().key, "entries[1].set.x");
  }
  EXPECT_EQ(d.scenario.count("generate.fruits"), 8u);
  EXPECT_EQ(d.entries[0].run.seed, 4u);
  EXPECT_THROW(parse_descriptor(text, "t.yaml", ".", {"entries.7.set.M=1"}), InputError);
  EXPECT_THROW(parse_descriptor(text, "t.yaml", ".", {"name.x=1"}), InputError);
  EXPECT_THROW(parse_descriptor(text, "t.yaml", ".", {"noequals"}), InputError);
}

TEST(Tasks, TraceAndRouteOutputsAreInTheRowsWhenAsked) {
  const auto rows = run_text("name: t\nproblem: {generate: {fruits: 8}}\noutputs: {trace: true, route: true}\nentries:\n  - {solver: sa, set: {M: 20}}\n");
  const auto& r = rows[0];
  ASSERT_TRUE(r["trace"].is_array());
  ASSERT_FALSE(r["trace"].empty());
  double last = std::numeric_limits<double>::infinity();
  for (const auto& p : r["trace"]) {  // [evaluations, time_s, best cost], the best only improving
    EXPECT_LT(p[2].get<double>(), last);
    last = p[2].get<double>();
  }
  EXPECT_DOUBLE_EQ(last, r["cost"].get<double>());
  ASSERT_EQ(r["route"].size(), 8u);
  ASSERT_EQ(r["route_xyz"].size(), 8u);
  double length = 0;
  for (std::size_t i = 0; i < 8; ++i) {
    const auto& a = r["route_xyz"][i];
    const auto& b = r["route_xyz"][(i + 1) % 8];
    length += std::hypot(a[0].get<double>() - b[0].get<double>(), a[1].get<double>() - b[1].get<double>());
  }
  EXPECT_NEAR(length, r["cost"].get<double>(), 1e-9);  // the closed tour through those points is the cost (2-d metric)
  const auto plain = run_text("name: t\nproblem: {generate: {fruits: 8}}\nentries:\n  - {solver: sa, set: {M: 20}}\n");
  EXPECT_FALSE(plain[0].contains("trace"));
  EXPECT_EQ(plain[0]["run_id"], r["run_id"]);  // outputs do not change what is run
}

TEST(Tasks, GapHasOneDefinition) {
  EXPECT_DOUBLE_EQ(gap(110, 100), 0.1);
  EXPECT_DOUBLE_EQ(gap(-90, -100), 0.1);
  EXPECT_TRUE(std::isnan(gap(1, 0)));
  EXPECT_TRUE(std::isnan(gap(1, -std::numeric_limits<double>::infinity())));
}

// The benchmark's gaps: the proven optimum comes from the tables beside a TSPLIB instance (closed tours from
// optima.csv, open paths from open_path_optima.csv), or from problem.optimum; every gap is gap() over it.
TEST(Tasks, SequenceRowsCarryTheOptimumOfTheTablesBesideTheInstance) {
  PICKOPT_REQUIRE_DATA(berlin, "tsplib/berlin52.tsp");
  const std::string head = "name: t\nproblem:\n  instance: " + berlin + "\n";
  const auto rows = run_text(head + "entries:\n  - {solver: bnb, bound: true}\n  - {solver: nearest, bound: true}\n");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0]["optimum"], 7542.0);
  EXPECT_EQ(rows[0]["optimum_source"], "optima.csv");
  EXPECT_EQ(rows[0]["gap_to_optimum"], 0.0);
  EXPECT_EQ(rows[0]["gap_to_bound"], 0.0);
  EXPECT_EQ(rows[0]["metrics.gap_to_bound"], 0.0);  // the solver's own, same definition
  EXPECT_EQ(rows[1]["cost"], 8181.0);                // nearest neighbour from node 1
  EXPECT_DOUBLE_EQ(rows[1]["gap_to_optimum"].get<double>(), (8181.0 - 7542.0) / 7542.0);
  EXPECT_DOUBLE_EQ(rows[1]["gap_to_bound"].get<double>(), gap(8181.0, rows[1]["lower_bound"].get<double>()));
  // open path from node 1, free end: Concorde's proven 7302
  const auto open = run_text("name: t\nproblem:\n  instance: " + berlin + "\n  start: '1'\n  end: free\nentries:\n  - {solver: bnb}\n");
  ASSERT_EQ(open.size(), 1u);
  EXPECT_EQ(open[0]["cost"], 7302.0);
  EXPECT_EQ(open[0]["optimum"], 7302.0);
  EXPECT_THAT(open[0]["optimum_source"].get<std::string>(), HasSubstr("open_path_optima.csv (start 1, end free)"));
  // a stated optimum wins over the table; one a tour beats is wrong for the problem: a failed row that says so
  const auto stated = run_text(head + "  optimum: 8000\nentries:\n  - {solver: bnb}\n");
  ASSERT_EQ(stated.size(), 1u);
  EXPECT_EQ(stated[0]["status"], "failed");
  EXPECT_THAT(stated[0]["message"].get<std::string>(), HasSubstr("below the stated optimum 8000 (problem.optimum)"));
  // no table lists a generated fruit set: no optimum column
  EXPECT_FALSE(run_text("name: t\nproblem: {generate: {fruits: 6}}\nentries: [{solver: nearest}]\n")[0].contains("optimum"));
}

TEST(Tasks, FilePathsExpandEnvironmentVariables) {
  PICKOPT_REQUIRE_DATA(berlin, "tsplib/berlin52.tsp");
  const std::string dir = std::filesystem::path(berlin).parent_path().string();
  ::setenv("PICKOPT_TEST_TSPLIB", dir.c_str(), 1);
  const auto d = parse_descriptor("name: t\nproblem: {instance: '${PICKOPT_TEST_TSPLIB}/berlin52.tsp'}\nentries: [{solver: nearest}]\n",
                                  "/elsewhere/t.yaml", "/elsewhere");
  EXPECT_EQ(d.scenario.text("instance"), dir + "/berlin52.tsp");  // taken as the variable says, not below /elsewhere
  ::setenv("PICKOPT_DATA", "/data", 1);
  EXPECT_EQ(parse_descriptor("name: t\nproblem: {instance: '${PICKOPT_DATA}/tsplib/x.tsp'}\nentries: [{solver: nearest}]\n", "t.yaml")
                .scenario.text("instance"), "/data/tsplib/x.tsp");
  ::unsetenv("PICKOPT_DATA");  // unset: the workplace default ../shared/data
  EXPECT_EQ(parse_descriptor("name: t\nproblem: {instance: '${PICKOPT_DATA}/tsplib/x.tsp'}\nentries: [{solver: nearest}]\n", "t.yaml")
                .scenario.text("instance"), "../shared/data/tsplib/x.tsp");
  ::unsetenv("PICKOPT_TEST_UNSET");
  EXPECT_EQ(parse_descriptor("name: t\nproblem: {instance: 'a/${PICKOPT_TEST_UNSET:-b}/c.tsp'}\nentries: [{solver: nearest}]\n",
                             "t.yaml", "/base").scenario.text("instance"), "/base/a/b/c.tsp");
  try {
    parse_descriptor("name: t\nproblem:\n  instance: '${PICKOPT_TEST_UNSET}/c.tsp'\nentries: [{solver: nearest}]\n", "t.yaml");
    ADD_FAILURE() << "accepted an unset variable";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().line, 3);
    EXPECT_THAT(e.what(), HasSubstr("PICKOPT_TEST_UNSET is not set"));
  }
}

// Issue 10: Ma's greedy vs its order with exact branches vs the exact plan vs a solver, on the same generated scenes.
TEST(Tasks, PlanMethodsCompareOnTheSameScenes) {
  const std::string d = "name: t\ntask: plan\nproblem: {generate: {fruits: 6, radius_m: 0.45, height_m: 0.35}, objective: joint-weighted}\n"
                        "sweep: {grid: {problem.generate.seed: [1, 2]}}\nentries:\n  - {method: multi-weight}\n  - {method: multi-weight+dp}\n"
                        "  - {method: exact}\n  - {method: sa, runs: 2}\n";
  const auto rows = run_text(d);
  ASSERT_EQ(rows.size(), 10u);
  using Key = std::pair<std::string, std::uint64_t>;
  std::map<Key, std::vector<double>> by;  // (entry, scene seed) -> objective values
  for (const auto& r : rows) {
    ASSERT_EQ(r["status"], "ok") << r.dump();
    // fruits near the base axis have no horizontal approach: they are counted, not planned
    EXPECT_EQ(r["unreachable"].get<int>() + r["fruits_planned"].get<int>(), 6) << r.dump();
    EXPECT_GE(r["fruits_planned"].get<int>(), 3) << r.dump();
    by[Key(r["entry"].get<std::string>(), r["problem.generate.seed"].get<std::uint64_t>())].push_back(r["objective_value"].get<double>());
    if (r["entry"] == "exact") {
      EXPECT_TRUE(r["proven_optimal"].get<bool>());
    }
    // Ma Tables 4-6: the greedy's rounds are in the row, one per planned fruit, and add up to its weighted cost
    if (r["entry"] == "multi-weight") {
      ASSERT_TRUE(r.contains("rounds")) << r.dump();
      ASSERT_EQ(r["rounds"].size(), r["fruits_planned"].get<std::size_t>());
      double sum = 0;
      for (const auto& k : r["rounds"]) sum += k["weight"].get<double>();
      EXPECT_NEAR(sum, r["weighted_joint_cost"].get<double>(), 1e-9 * sum);
      EXPECT_THAT(r["rounds_unit"].get<std::string>(), HasSubstr("degrees"));
      // Ma Table 9 per joint in percent: inner / outer = gear ratio (121) x outer life / inner life (30 / 1000 rpm)
      EXPECT_GT(r["wear.J1.outer_loss_pct"].get<double>(), 0);
      EXPECT_NEAR(r["wear.J1.inner_loss_pct"].get<double>() / r["wear.J1.outer_loss_pct"].get<double>(), 121 * 30.0 / 1000, 1e-9);
    } else {
      EXPECT_FALSE(r.contains("rounds")) << r["entry"];
    }
  }
  const auto table = rounds_table(rows, {"entry", "problem.generate.seed"}).rows();
  ASSERT_FALSE(table.empty());
  EXPECT_EQ(table.front()[2], "1");  // round 1 of the first run with rounds
  EXPECT_EQ(table.front()[4], table.front()[5]);  // the running total starts at the first round's weight
  std::vector<json> exact_rows;
  for (const auto& r : rows)
    if (r["entry"] == "exact") exact_rows.push_back(r);
  EXPECT_THROW(rounds_table(exact_rows, {"entry"}), InputError);  // exact: no rounds
  for (std::uint64_t seed : {1, 2}) {
    const double exact = by[Key("exact", seed)].front();
    const double greedy = by[Key("multi-weight", seed)].front(), greedy_dp = by[Key("multi-weight+dp", seed)].front();
    EXPECT_LE(greedy_dp, greedy + 1e-12);
    for (const char* e : {"multi-weight", "multi-weight+dp", "sa"})
      for (double v : by[Key(e, seed)]) EXPECT_GE(v, exact - 1e-9) << e;
  }
  EXPECT_EQ(without_runtime(rows), without_runtime(run_text(d, 2)));  // rows do not depend on threads
  try {
    parse_descriptor("name: t\ntask: plan\nproblem: {generate: {fruits: 3}}\nentries:\n  - {method: multi-wieght}\n", "t.yaml");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().line, 5);
    EXPECT_THAT(e.what(), HasSubstr("did you mean 'multi-weight'"));
  }
}

TEST(Tasks, ASequenceEntryWithoutASolverRunsAutoAndOtherTasksNeedTheirMethod) {
  const auto rows = run_text("name: t\nproblem: {generate: {fruits: 9}}\nentries:\n  - {label: default}\n");
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0]["solver"], "auto");
  EXPECT_EQ(rows[0]["proven_optimal"], true);
  try {
    parse_descriptor("name: t\ntask: calibrate\nproblem: {synthetic: {pairs: 12}}\nentries:\n  - {label: x}\n", "t.yaml");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().key, "entries[0].method");
    EXPECT_THAT(e.what(), HasSubstr("missing key"));
  }
}

TEST(Tasks, EveryShippedDescriptorParsesAndPlans) {
  for (const auto& name : shipped_descriptors()) {
    SCOPED_TRACE(name);
    const auto d = load_descriptor("embedded:" + name);
    EXPECT_FALSE(make_plan(d).runs.empty());
  }
}

}  // namespace
}  // namespace pickopt::experiments
