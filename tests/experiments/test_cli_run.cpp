// Issue 9, execution: `pickopt run --out DIR` (threads, shards, merge, resume after SIGKILL, a changed descriptor
// refused), `pickopt report`, `--dry-run`.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <fstream>
#include <set>
#include <spawn.h>
#include <sys/wait.h>
#include <thread>

#include "pickopt_test.hpp"

extern char** environ;

namespace pickopt {
namespace {

using ::testing::HasSubstr;
using nlohmann::json;
using test::run_pickopt;

class CliRunTest : public test::TempDirTest {
 protected:
  CliRunTest() : TempDirTest("pickopt_cli_run") {}

  // 3 points x 4 repetitions of SA and 3 random traversals on 10 fruits: 15 runs, well under a second.
  std::string small_descriptor(const std::string& extra = "") {
    return write("sweep.yaml",
                 "name: small\nproblem:\n  generate: {fruits: 10, seed: 5}\nseed: 7\nentries:\n"
                 "  - label: SA\n    solver: sa\n    set: {M: 30, alpha: 0.9}\n    sweep:\n      grid: {Ts: [5, 50, 500]}\n      repetitions: 4\n"
                 "  - {label: random, solver: random, runs: 3}\n" + extra);
  }

  static std::vector<json> jsonl(const std::string& path) {
    std::vector<json> rows;
    std::ifstream in(path);
    for (std::string line; std::getline(in, line);)
      if (!line.empty()) rows.push_back(json::parse(line));
    return rows;
  }

  // Every row of a directory (all runs*.jsonl), by run id, without the wall-time column.
  std::map<std::string, json> rows_by_id(const std::string& dir) {
    std::map<std::string, json> out;
    for (const auto& e : std::filesystem::directory_iterator(dir)) {
      const std::string name = e.path().filename().string();
      if (name.rfind("runs", 0) != 0 || e.path().extension() != ".jsonl") continue;
      for (auto r : jsonl(e.path().string())) {
        r.erase("runtime_s");
        const std::string id = r["run_id"];
        EXPECT_FALSE(out.count(id)) << "duplicate row " << id << " in " << dir;
        out[id] = r;
      }
    }
    return out;
  }

  json report(const std::string& dir) {
    const auto r = run_pickopt({"report", dir, "--format", "json"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    json j = json::parse(r.out);
    for (auto& g : j["groups"]) g["metrics"].erase("runtime_s");
    return j;
  }
};

TEST_F(CliRunTest, WritesTheFrozenPlanAndOneRowPerRun) {
  const auto d = small_descriptor();
  const auto out = path("out");
  const auto r = run_pickopt({"run", d, "--out", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("SA [Ts = 50]"));
  for (const char* f : {"resolved.yaml", "plan.jsonl", "meta.json", "runs.jsonl", "runs.csv"})
    EXPECT_TRUE(std::filesystem::exists(out + "/" + f)) << f;
  const auto plan = jsonl(out + "/plan.jsonl");
  const auto rows = jsonl(out + "/runs.jsonl");
  ASSERT_EQ(plan.size(), 15u);
  ASSERT_EQ(rows.size(), 15u);
  for (const auto& row : rows) {
    EXPECT_TRUE(row["run_id"].is_string());
    EXPECT_EQ(row["status"], "ok");
    EXPECT_EQ(row["seed"], 7);
    EXPECT_TRUE(row["cost"].is_number());
    EXPECT_TRUE(row["runtime_s"].is_number());
    EXPECT_EQ(row["problem.generate.fruits"], 10);
  }
  EXPECT_EQ(rows[4]["options.Ts"], 50.0);
  EXPECT_EQ(rows[4]["options.M"], 30);
  EXPECT_TRUE(rows[4].contains("metrics.temperature_steps"));
  EXPECT_EQ(test::csv_rows(out + "/runs.csv").size(), 15u);
  std::ifstream meta_in(out + "/meta.json");
  const json meta = json::parse(meta_in);
  for (const char* k : {"pickopt_version", "git_commit", "git_dirty", "host", "compiler", "compiler_flags", "start_time"})
    EXPECT_TRUE(meta.contains(k)) << k;
  // a second run into the same directory without --resume is refused; --resume has nothing left to do
  const auto again = run_pickopt({"run", d, "--out", out});
  EXPECT_EQ(again.exit_code, 2);
  EXPECT_THAT(again.err, HasSubstr("--resume"));
  const auto resumed = run_pickopt({"run", d, "--out", out, "--resume", "--format", "json"});
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_EQ(json::parse(resumed.out)["finished"], 0);
  EXPECT_EQ(json::parse(resumed.out)["skipped"], 15);
}

TEST_F(CliRunTest, RowsAreIdenticalForOneOrTwoThreadsAndTwoShardsMerged) {
  const auto d = small_descriptor();
  ASSERT_EQ(run_pickopt({"run", d, "--out", path("t1")}).exit_code, 0);
  const auto t2 = run_pickopt({"run", d, "--out", path("t2"), "--threads", "2"});
  ASSERT_EQ(t2.exit_code, 0) << t2.err;
  // per-worker row files (a worker that got no run under load writes none, so either may be missing alone)
  EXPECT_TRUE(std::filesystem::exists(path("t2") + "/runs.w0.jsonl") || std::filesystem::exists(path("t2") + "/runs.w1.jsonl"));
  ASSERT_EQ(run_pickopt({"run", d, "--out", path("s0"), "--shard", "0/2"}).exit_code, 0);
  ASSERT_EQ(run_pickopt({"run", d, "--out", path("s1"), "--shard", "1/2"}).exit_code, 0);
  const auto m = run_pickopt({"merge", path("s0"), path("s1"), path("s0"), "--out", path("merged")});
  ASSERT_EQ(m.exit_code, 0) << m.err;
  EXPECT_THAT(m.out, HasSubstr("merged 15 rows"));
  const auto one = rows_by_id(path("t1"));
  ASSERT_EQ(one.size(), 15u);
  EXPECT_EQ(rows_by_id(path("t2")), one);
  EXPECT_EQ(rows_by_id(path("s0")).size(), 8u);  // plan indices 0, 2, ..., 14
  EXPECT_EQ(rows_by_id(path("merged")), one);
  EXPECT_EQ(report(path("merged")), report(path("t1")));
  // the SLURM array variables pick the shard too
  ::setenv("SLURM_ARRAY_TASK_ID", "1", 1);
  ::setenv("SLURM_ARRAY_TASK_COUNT", "2", 1);
  const auto slurm = run_pickopt({"run", d, "--dry-run", "--format", "json"});
  ::unsetenv("SLURM_ARRAY_TASK_ID");
  ::unsetenv("SLURM_ARRAY_TASK_COUNT");
  ASSERT_EQ(slurm.exit_code, 0) << slurm.err;
  EXPECT_EQ(json::parse(slurm.out)["run"].size(), 7u);  // plan indices 1, 3, ..., 13
  EXPECT_EQ(json::parse(slurm.out)["other_shard"].size(), 8u);
}

TEST_F(CliRunTest, SigkillMidSweepThenResumeLosesAndDuplicatesNothing) {
  // 60 SA runs of a few ms each; killed once some rows exist, resumed, compared with an uninterrupted sweep.
  const auto d = write("long.yaml",
                       "name: long\nproblem:\n  generate: {fruits: 20, seed: 5}\nentries:\n"
                       "  - label: SA\n    solver: sa\n    set: {M: 150, alpha: 0.99}\n    sweep:\n      grid: {Ts: [100, 1000, 3000]}\n"
                       "      repetitions: 20\n");
  const std::string out = path("killed");
  const std::string exe = std::getenv("PICKOPT_EXE") ? std::getenv("PICKOPT_EXE") : PICKOPT_EXE_PATH;
  std::vector<std::string> args{exe, "run", d, "--out", out};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, exe.c_str(), nullptr, nullptr, argv.data(), environ), 0);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  std::size_t seen = 0;
  while (std::chrono::steady_clock::now() < deadline) {
    std::ifstream in(out + "/runs.jsonl");
    seen = 0;
    for (std::string line; std::getline(in, line);) seen += !line.empty();
    if (seen >= 5) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the sweep finished before it was killed (" << seen << " rows seen)";
  const auto before = rows_by_id(out);
  ASSERT_GE(before.size(), 5u);
  ASSERT_LT(before.size(), 60u);
  const auto dry = run_pickopt({"run", d, "--out", out, "--resume", "--dry-run"});
  ASSERT_EQ(dry.exit_code, 0) << dry.err;
  EXPECT_THAT(dry.out, HasSubstr(std::to_string(60 - before.size()) + " to run"));
  const auto resumed = run_pickopt({"run", d, "--out", out, "--resume", "--threads", "2"});
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  const auto after = rows_by_id(out);  // fails on a duplicate
  EXPECT_EQ(after.size(), 60u);
  for (const auto& [id, row] : before) EXPECT_EQ(after.at(id), row) << id;  // nothing finished was lost or rerun
  ASSERT_EQ(run_pickopt({"run", d, "--out", path("whole")}).exit_code, 0);
  EXPECT_EQ(after, rows_by_id(path("whole")));
  EXPECT_EQ(report(out), report(path("whole")));
}

TEST_F(CliRunTest, ResumeRefusesAChangedDescriptorAndNamesTheKeys) {
  const auto d = small_descriptor();
  ASSERT_EQ(run_pickopt({"run", d, "--out", path("out")}).exit_code, 0);
  const auto changed = write("sweep.yaml", "name: small\nproblem:\n  generate: {fruits: 10, seed: 5}\nseed: 7\nentries:\n"
                                           "  - label: SA\n    solver: sa\n    set: {M: 31, alpha: 0.9}\n    sweep:\n      grid: {Ts: [5, 50, 500]}\n"
                                           "      repetitions: 4\n  - {label: random, solver: random, runs: 3}\n");
  const auto r = run_pickopt({"run", changed, "--out", path("out"), "--resume"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(test::is_one_error_line(r.err));
  EXPECT_THAT(r.err, HasSubstr("different experiment"));
  EXPECT_THAT(r.err, HasSubstr("entries[0].options.M: 30 -> 31"));
}

TEST_F(CliRunTest, FailedRunsAreRowsAndRetryFailedRerunsThem) {
  const auto d = write("fail.yaml", "name: f\nproblem:\n  generate: {fruits: 9}\nentries:\n"
                                    "  - solver: held-karp\n    sweep: {grid: {max_n: [3, 20]}}\n");
  const auto r = run_pickopt({"run", d, "--out", path("out")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto rows = jsonl(path("out") + "/runs.jsonl");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0]["status"], "failed");
  EXPECT_THAT(rows[0]["message"].get<std::string>(), HasSubstr("max_n"));
  EXPECT_EQ(rows[1]["status"], "ok");
  const json rep = report(path("out"));
  ASSERT_EQ(rep["groups"].size(), 2u);
  EXPECT_EQ(rep["groups"][0]["failed"], 1);
  EXPECT_EQ(rep["groups"][0]["count"], 0);
  EXPECT_EQ(rep["groups"][1]["count"], 1);
  const auto dry = run_pickopt({"run", d, "--out", path("out"), "--retry-failed", "--dry-run"});
  EXPECT_THAT(dry.out, HasSubstr("1 to rerun (failed)"));
  EXPECT_THAT(dry.out, HasSubstr("1 to skip (done)"));
  ASSERT_EQ(run_pickopt({"run", d, "--out", path("out"), "--retry-failed"}).exit_code, 0);
  EXPECT_EQ(jsonl(path("out") + "/runs.jsonl").size(), 3u);  // the failure is kept; the report counts the last row
}

TEST_F(CliRunTest, ReportFormatsAndGroupBy) {
  const auto d = small_descriptor();
  ASSERT_EQ(run_pickopt({"run", d, "--out", path("out")}).exit_code, 0);
  const json j = report(path("out"));
  ASSERT_EQ(j["groups"].size(), 4u);  // SA x 3 values of Ts, random
  EXPECT_EQ(j["groups"][0]["key"]["options.Ts"], 5.0);
  EXPECT_EQ(j["groups"][0]["count"], 4);
  // the report's numbers are the rows' numbers
  std::vector<double> costs;
  for (const auto& r : jsonl(path("out") + "/runs.jsonl"))
    if (r["entry"] == "SA" && r["options.Ts"] == 500.0) costs.push_back(r["cost"]);
  ASSERT_EQ(costs.size(), 4u);
  const double mean = (costs[0] + costs[1] + costs[2] + costs[3]) / 4;
  EXPECT_NEAR(j["groups"][2]["metrics"]["cost"]["mean"].get<double>(), mean, 1e-12);
  EXPECT_DOUBLE_EQ(j["groups"][2]["metrics"]["cost"]["min"].get<double>(), *std::min_element(costs.begin(), costs.end()));
  const auto by = run_pickopt({"report", path("out"), "--group-by", "entry", "--format", "json"});
  ASSERT_EQ(by.exit_code, 0) << by.err;
  EXPECT_EQ(json::parse(by.out)["groups"].size(), 2u);
  for (const char* f : {"table", "csv", "markdown", "latex"}) {
    const auto t = run_pickopt({"report", path("out"), "--format", f, "--layout", "zhang"});
    EXPECT_EQ(t.exit_code, 0) << f << t.err;
    EXPECT_THAT(t.out, HasSubstr("Ts")) << f;
  }
  const auto bad = run_pickopt({"report", path("out"), "--group-by", "Tss"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.err, HasSubstr("did you mean"));
}

TEST_F(CliRunTest, DefaultCommandStillPrintsItsTable) {
  const auto r = run_pickopt({});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("experiment zhang2024-default"));
  EXPECT_THAT(r.out, HasSubstr("T steps (mean)"));
  EXPECT_THAT(r.out, HasSubstr("proven optimum"));
  const auto shipped = run_pickopt({"run", "embedded:zhang2024_table2", "--dry-run", "--format", "json"});
  ASSERT_EQ(shipped.exit_code, 0) << shipped.err;
  EXPECT_EQ(json::parse(shipped.out)["planned"], 240);
}


// The one sharding rule for MPI ranks: `mpirun -np 2 pickopt run` gives the rows of a one-process run (issue 9).
TEST_F(CliRunTest, TwoMpiRanksGiveTheRowsOfOneProcess) {
#ifndef PICKOPT_TEST_HAVE_MPI
  GTEST_SKIP() << "pickopt was built without MPI (libopenmpi-dev not found by CMake)";
#else
  const auto d = small_descriptor();
  ASSERT_EQ(run_pickopt({"run", d, "--out", path("one")}).exit_code, 0);
  const std::string cmd = std::string(PICKOPT_MPIEXEC) + " --allow-run-as-root --oversubscribe -np 2 '" + PICKOPT_EXE_PATH + "' run '" + d +
                          "' --out '" + path("mpi") + "' --format json > '" + path("mpi.out") + "' 2> '" + path("mpi.err") + "'";
  const int status = std::system(cmd.c_str());
  std::ifstream err_in(path("mpi.err"));
  const std::string err((std::istreambuf_iterator<char>(err_in)), std::istreambuf_iterator<char>());
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << cmd << "\n" << err;
  const auto one = rows_by_id(path("one"));
  EXPECT_EQ(rows_by_id(path("mpi")), one);  // rank files runs.s0.jsonl and runs.s1.jsonl, no duplicates
  EXPECT_TRUE(std::filesystem::exists(path("mpi") + "/runs.s1.jsonl"));
  EXPECT_EQ(test::csv_rows(path("mpi") + "/runs.csv").size(), 15u);
  std::ifstream out_in(path("mpi.out"));
  const json printed = json::parse(out_in);  // rank 0 alone prints
  EXPECT_EQ(printed["rows"].size(), 15u);
  EXPECT_EQ(report(path("mpi")), report(path("one")));
#endif
}

TEST_F(CliRunTest, OverridesUseTheDescriptorsOwnKeyPaths) {
  const auto d = small_descriptor();
  const auto r = run_pickopt({"run", d, "sweep.grid.Ts=[5,6]", "entries.SA.sweep.grid.Ts=[7]", "methods.SA.M=11", "seed=9", "--dry-run",
                              "--format", "json"});
  ASSERT_EQ(r.exit_code, 2) << r.err;  // the top-level sweep and the entry's both sweep Ts; random has no Ts either
  EXPECT_THAT(r.err, HasSubstr("2 problems"));
  const auto ok = run_pickopt({"run", d, "entries.SA.sweep.grid.Ts=[7,8]", "methods.SA.M=11", "seed=9", "--out", path("o"), "--format", "json"});
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  const auto rows = jsonl(path("o") + "/runs.jsonl");
  ASSERT_EQ(rows.size(), 2u * 4u + 3u);
  EXPECT_EQ(rows[0]["options.M"], 11);
  EXPECT_EQ(rows[0]["options.Ts"], 7.0);
  EXPECT_EQ(rows[0]["seed"], 9);
  const auto bad = run_pickopt({"run", d, "entries.nope.set.M=1", "--dry-run"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.err, HasSubstr("override 'entries.nope.set.M=1'"));
  EXPECT_THAT(bad.err, HasSubstr("no such list element"));
  // overrides of the embedded default without a file
  const auto def = run_pickopt({"run", "problem.generate.fruits=7", "--format", "json"});
  ASSERT_EQ(def.exit_code, 0) << def.err;
  EXPECT_EQ(json::parse(def.out)["n"], 7);
}

TEST_F(CliRunTest, ValidateReportsEveryProblemAtOnce) {
  const auto d = write("bad.yaml",
                       "name: bad\nproblem:\n  generate: {fruits: 0, shape: disk}\nentries:\n"
                       "  - {solver: sa, set: {alpha: 2}}\n  - {solver: nearst}\n");
  const auto r = run_pickopt({"validate", d});
  EXPECT_EQ(r.exit_code, 2);
  for (const char* part : {"4 problems", "bad.yaml:3: key 'problem.generate.fruits'", "did you mean 'disc'", "bad.yaml:5: key 'entries[0].set.alpha'",
                           "bad.yaml:6: key 'entries[1].solver'", "did you mean 'nearest'"})
    EXPECT_THAT(r.err, HasSubstr(part)) << r.err;
  const auto good = run_pickopt({"validate", small_descriptor(), "--keys"});
  ASSERT_EQ(good.exit_code, 0) << good.err;
  EXPECT_THAT(good.out, HasSubstr("valid; experiment small, task sequence, 2 entries, 15 runs"));
  EXPECT_THAT(good.out, HasSubstr("problem.generate.shape"));
  EXPECT_THAT(good.out, HasSubstr("entry SA (solver sa)"));
  const auto tasks = run_pickopt({"tasks"});
  for (const char* t : {"sequence", "calibrate", "handeye", "workspace"}) EXPECT_THAT(tasks.out, HasSubstr(t));
}

}  // namespace
}  // namespace pickopt
