// Issue 9, run model: a descriptor expands into a frozen plan of resolved runs whose ids hash their canonical
// configuration and whose random streams never coincide; sweeps (grid, zip, list, repetitions) and their errors.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "pickopt/core/errors.hpp"
#include "pickopt/experiments/descriptor.hpp"
#include "pickopt/experiments/report.hpp"
#include "pickopt/experiments/run_model.hpp"
#include "pickopt/experiments/runner.hpp"
#include "pickopt_test.hpp"

namespace pickopt::experiments {
namespace {

using ::testing::HasSubstr;
using nlohmann::json;

const std::string kHead = "name: t\nproblem:\n  generate: {fruits: 8, seed: 3}\n";

RunPlan plan_of(const std::string& text) { return make_plan(parse_descriptor(text, "study.yaml")); }

std::vector<double> costs_of(const RunPlan& plan) {
  const auto out = run_sweep(plan, {});
  std::vector<double> costs;
  for (const auto& r : out.rows) costs.push_back(r.at("cost").get<double>());
  return costs;
}

TEST(RunModel, TwoMasterSeedsShareNoStream) {
  const std::string body = "entries:\n  - {solver: random, runs: 10}\n  - {solver: sa, runs: 10, set: {Ts: 10, M: 20}}\n";
  const RunPlan a = plan_of(kHead + "seed: 1\n" + body), b = plan_of(kHead + "seed: 2\n" + body);
  ASSERT_EQ(a.runs.size(), 20u);
  std::set<std::uint64_t> streams;
  std::set<std::string> ids;
  for (const auto* p : {&a, &b})
    for (const auto& r : p->runs) {
      streams.insert(r.stream);
      ids.insert(r.id);
      EXPECT_EQ(r.id, hex64(r.stream));
      EXPECT_EQ(r.stream, fnv1a64(r.config.dump()));
    }
  EXPECT_EQ(streams.size(), 40u);  // no stream shared within or across the two master seeds
  EXPECT_EQ(ids.size(), 40u);
  const auto ca = costs_of(a), cb = costs_of(b);
  ASSERT_EQ(ca.size(), 20u);
  // seed + r would make seed 2's run r equal seed 1's run r + 1; the random traversals all differ here.
  for (std::size_t i = 0; i < 10; ++i)
    for (std::size_t j = 0; j < 10; ++j) EXPECT_NE(ca[i], cb[j]) << i << " " << j;
}

TEST(RunModel, RunIdIsTheCanonicalResolvedConfiguration) {
  // The same resolved run however it is written: key order, 0.90 vs 0.9, defaults spelled out.
  const RunPlan a = plan_of(kHead + "entries:\n  - {solver: sa, set: {alpha: 0.90, M: 20}}\n");
  const RunPlan b = plan_of(kHead + "entries:\n  - {solver: sa, set: {M: 20, alpha: 0.9, Tf: 0.02}}\n");
  ASSERT_EQ(a.runs.size(), 1u);
  EXPECT_EQ(a.runs[0].id, b.runs[0].id);
  const json& c = a.runs[0].config;
  EXPECT_EQ(c["options"]["alpha"], 0.9);
  EXPECT_EQ(c["options"]["M"], 20);
  EXPECT_EQ(c["options"]["Ts"], 3000.0);  // the default, resolved
  EXPECT_EQ(c["options"]["stagnation"], 0);
  EXPECT_EQ(c["problem"]["generate"]["radius_m"], 0.8);  // every generator parameter
  EXPECT_EQ(c["problem"]["generate"]["seed"], 3);
  EXPECT_EQ(c["master_seed"], 1);
  EXPECT_EQ(c["repetition"], 0);
  // a changed option changes the id
  const RunPlan d = plan_of(kHead + "entries:\n  - {solver: sa, set: {alpha: 0.91, M: 20}}\n");
  EXPECT_NE(a.runs[0].id, d.runs[0].id);
}

TEST(RunModel, SweepsExpandGridZipListAndRepetitions) {
  const RunPlan p = plan_of(kHead +
                            "sweep: {grid: {problem.generate.seed: [1, 2]}}\n"
                            "entries:\n"
                            "  - solver: sa\n"
                            "    set: {M: 10}\n"
                            "    sweep:\n"
                            "      grid: {Ts: [10, 20, 30]}\n"
                            "      zip: {alpha: [0.5, 0.6], stagnation: [0, 4]}\n"
                            "      list: [{Tf: 0.1}, {Tf: 0.2}]\n"
                            "      repetitions: 2\n");
  EXPECT_EQ(p.runs.size(), 2u * 3u * 2u * 2u * 2u);
  std::set<std::string> points;
  for (const auto& r : p.runs) {
    const auto& o = r.config["options"];
    EXPECT_TRUE((o["alpha"] == 0.5 && o["stagnation"] == 0) || (o["alpha"] == 0.6 && o["stagnation"] == 4)) << o.dump();
    EXPECT_EQ(o["M"], 10);
    points.insert(o.dump() + r.config["problem"].dump());
  }
  EXPECT_EQ(points.size(), p.runs.size() / 2);
  EXPECT_EQ(p.resolved["entries"][0]["points"].size(), 24u);
  // the legacy form: entries with runs and no sweep
  EXPECT_EQ(plan_of(kHead + "entries:\n  - {solver: random, runs: 4}\n  - {solver: nearest}\n").runs.size(), 5u);
}

struct BadCase {
  std::string text;
  int line;
  std::string key;
  std::string problem;
};

TEST(RunModel, EveryBadSweepIsAClearErrorAtItsLine) {
  const std::string e = "entries:\n  - solver: sa\n    sweep:\n";  // lines 4-6; the sweep's content starts at line 7
  std::vector<BadCase> cases = {
      {kHead + e + "      grid: {Tss: [1, 2]}\n", 7, "entries[0].sweep.grid.Tss", "did you mean 'Ts'"},
      {kHead + e + "      grid: {Ts: [1, -2]}\n", 7, "entries[0].sweep.grid.Ts[1]", "out of range"},
      {kHead + e + "      grid: {Ts: 5}\n", 7, "entries[0].sweep.grid.Ts", "non-empty list"},
      {kHead + e + "      grid: {Ts: []}\n", 7, "entries[0].sweep.grid.Ts", "non-empty list"},
      {kHead + e + "      grid: {alpha: [0.5, 1.5]}\n", 7, "entries[0].sweep.grid.alpha[1]", "out of range"},
      {kHead + e + "      grid: {M: [1, 2.5]}\n", 7, "entries[0].sweep.grid.M[1]", "not an integer"},
      {kHead + e + "      grid: {Ts: [0.01]}\n", 7, "entries[0].sweep.grid.Ts[0]", "must exceed the end temperature"},
      {kHead + e + "      zip: {Ts: [1, 2], M: [3]}\n", 7, "entries[0].sweep.zip.M", "zip lists differ in length"},
      {kHead + e + "      grid: {Ts: [10]}\n      list: [{Ts: 20}]\n", 8, "entries[0].sweep.list[0].Ts", "swept twice"},
      {kHead + e + "      list: [{M: 10}, {M: 10}]\n", 7, "", "repeats a run"},
      {kHead + e + "      grid: {problem.generate.sed: [1]}\n", 7, "entries[0].sweep.grid.problem.generate.sed", "did you mean 'problem.generate.seed'"},
      {kHead + e + "      grid: {problem.generate.fruits: [0]}\n", 7, "entries[0].sweep.grid.problem.generate.fruits[0]", "out of range"},
      {kHead + e + "      grid: {problem.objective: [distance-2d, distance-4d]}\n", 7, "entries[0].sweep.grid.problem.objective[1]", "unknown objective"},
      {kHead + e + "      grid: {problem.end: [99]}\n", 7, "entries[0].sweep.grid.problem.end[0]", "no node with this id"},
      {kHead + e + "      grid: {problem.instance: [a.tsp]}\n", 7, "entries[0].sweep.grid.problem.instance[0]", "not a TSPLIB instance"},
      {kHead + e + "      repetitions: 0\n", 7, "entries[0].sweep.repetitions", "out of range"},
      {kHead + e + "      gird: {Ts: [1]}\n", 7, "entries[0].sweep.gird", "did you mean 'grid'"},
      {kHead + "entries:\n  - solver: sa\n    runs: 3\n    sweep: {repetitions: 2}\n", 7, "entries[0].sweep.repetitions", "repetitions given twice"},
      {kHead + "sweep: {grid: {Ts: [10]}}\nentries:\n  - {solver: sa}\n  - {solver: random}\n", 4, "sweep.grid.Ts[0]", "not an option of solver 'random'"},
      {kHead + "entries:\n  - {solver: sa}\n  - {solver: sa}\n", 6, "entries[1].label", "two entries have this label"},
      {kHead + "reference: SA\nentries:\n  - {solver: sa}\n", 4, "reference", "did you mean 'sa'"},
      {kHead + "entries:\n  - {solver: sa, set: {Ts: 0.01}}\n", 5, "entries[0].set.Ts", "must exceed the end temperature"},
  };
  std::string many;
  for (int i = 1; i <= 1001; ++i) many += (i > 1 ? ", " : "") + std::to_string(i);
  cases.push_back({kHead + e + "      grid: {Ts: [" + many + "], M: [" + many + "]}\n", 7, "entries[0].sweep", "sweep too large"});
  for (const auto& c : cases) {
    SCOPED_TRACE(c.text.substr(0, 300));
    try {
      const auto plan = plan_of(c.text);
      std::vector<std::size_t> all(plan.runs.size());
      for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
      const ProblemSet problems(plan, all);
      ADD_FAILURE() << "accepted";
    } catch (const InputError& err) {
      EXPECT_EQ(err.where().file, "study.yaml") << err.what();
      EXPECT_EQ(err.where().line, c.line) << err.what();
      if (!c.key.empty()) {
        EXPECT_EQ(err.where().key, c.key) << err.what();
      }
      EXPECT_THAT(err.what(), HasSubstr(c.problem));
    }
  }
}

TEST(RunModel, AFailingRunIsAFailedRowAndTheSweepGoesOn) {
  // held-karp refuses n = 8 > max_n = 3 inside the run: that run is a failed row, the others run.
  const RunPlan p = plan_of(kHead + "entries:\n  - solver: held-karp\n    sweep: {grid: {max_n: [3, 20, 4]}}\n  - {solver: nearest}\n");
  const auto out = run_sweep(p, {});
  ASSERT_EQ(out.rows.size(), 4u);
  EXPECT_EQ(out.failed, 2u);
  EXPECT_EQ(out.rows[0]["status"], "failed");
  EXPECT_THAT(out.rows[0]["message"].get<std::string>(), HasSubstr("held-karp needs"));
  EXPECT_EQ(out.rows[1]["status"], "ok");
  EXPECT_TRUE(out.rows[1]["proven_optimal"].get<bool>());
  EXPECT_EQ(out.rows[2]["status"], "failed");
  EXPECT_EQ(out.rows[3]["status"], "ok");
  const auto groups = summarize(out.rows, {"entry", "options.max_n"});
  ASSERT_EQ(groups.size(), 4u);
  EXPECT_EQ(groups[0].failed, 1u);
  EXPECT_EQ(groups[0].count, 0u);
}

TEST(RunModel, ResolvedYamlRoundTrips) {
  const RunPlan p = plan_of(kHead + "description: \"quotes \\\" and: colons\"\nentries:\n  - solver: sa\n    sweep: {grid: {Ts: [10, 1e9]}}\n");
  EXPECT_EQ(yaml_to_json(json_to_yaml(p.resolved, "a comment"), "resolved.yaml"), p.resolved);
  const auto diff = json_differences(p.resolved, plan_of(kHead + "entries:\n  - solver: sa\n    sweep: {grid: {Ts: [10, 20]}}\n").resolved);
  EXPECT_THAT(diff, ::testing::Contains(HasSubstr("entries[0].points[1].Ts: 1000000000.0 -> 20.0")));
}

TEST(Report, NumbersEqualAHandComputation) {
  std::vector<json> rows;
  auto row = [&](const std::string& entry, double ts, const std::string& status, double cost, double steps) {
    json r{{"run_id", std::to_string(rows.size())}, {"status", status}, {"entry", entry}, {"options.Ts", ts}, {"seed", 1}};
    if (status == "ok") {
      r["cost"] = cost;
      r["metrics.temperature_steps"] = steps;
      r["runtime_s"] = 0.001;
    }
    rows.push_back(r);
  };
  row("SA", 10, "ok", 4.0, 10);
  row("SA", 10, "ok", 6.0, 20);
  row("SA", 10, "ok", 5.0, 30);
  row("SA", 10, "failed", 0, 0);
  row("SA", 20, "ok", 1.0, 7);
  row("SA", 20, "ok", 3.0, 9);
  const auto cols = default_group_columns(rows);
  EXPECT_EQ(cols, (std::vector<std::string>{"entry", "options.Ts"}));
  const auto g = summarize(rows, cols);
  ASSERT_EQ(g.size(), 2u);
  EXPECT_EQ(g[0].count, 3u);
  EXPECT_EQ(g[0].failed, 1u);
  const auto& c = g[0].metrics.at("cost");
  EXPECT_DOUBLE_EQ(c.min, 4.0);
  EXPECT_DOUBLE_EQ(c.mean, 5.0);
  EXPECT_DOUBLE_EQ(c.std, 1.0);  // sqrt(((4-5)^2 + (6-5)^2 + 0) / 2)
  EXPECT_DOUBLE_EQ(c.median, 5.0);
  const auto& c2 = g[1].metrics.at("cost");
  EXPECT_DOUBLE_EQ(c2.mean, 2.0);
  EXPECT_DOUBLE_EQ(c2.median, 2.0);  // the mean of the two middle values
  EXPECT_DOUBLE_EQ(c2.std, std::sqrt(2.0));
  EXPECT_DOUBLE_EQ(g[1].metrics.at("metrics.temperature_steps").mean, 8.0);
  const json j = groups_json(g);
  EXPECT_EQ(j["groups"][0]["key"], (json{{"entry", "SA"}, {"options.Ts", 10}}));
  EXPECT_EQ(j["groups"][0]["count"], 3);
  EXPECT_EQ(j["groups"][0]["metrics"]["cost"], (json{{"min", 4.0}, {"mean", 5.0}, {"std", 1.0}, {"median", 5.0}}));
  EXPECT_EQ(resolve_group_columns(rows, {"Ts"}), (std::vector<std::string>{"options.Ts"}));
  EXPECT_THROW(resolve_group_columns(rows, {"Tss"}), InputError);
  const std::string zhang = groups_table(g, cols, true).str();
  EXPECT_THAT(zhang, HasSubstr("temperature steps executed (mean)"));
  EXPECT_THAT(zhang, HasSubstr("20.0"));  // mean steps of Ts = 10
  EXPECT_THAT(groups_table(g, cols).latex(), HasSubstr("\\toprule"));
  EXPECT_THAT(groups_table(g, cols).markdown(), HasSubstr("| SA | 10.0 | 3 | 1 |"));
}

}  // namespace
}  // namespace pickopt::experiments
