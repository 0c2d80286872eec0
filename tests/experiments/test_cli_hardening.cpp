// Issue 8, command line: every CLI11 error, bad number, echoed control character and bench refusal is one
// `pickopt: error:` line with exit 2; readers' warnings reach stderr. Each table row would succeed (exit 0) if the
// refused value were accepted, so a row tests the refusal and nothing else.
#include <gmock/gmock.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>

#include "pickopt_test.hpp"

namespace pickopt {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using test::run_pickopt;

struct Case {
  std::vector<std::string> args;
  std::vector<std::string> message;  ///< every piece must be in the error line
};

/// A scratch directory under ::testing::TempDir() with a small fruit set and point-pair file in it.
class CliHardening : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::path(::testing::TempDir()) /
           ("pickopt_hardening_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
    fruits_ = write("fruits.csv", "id,x,y,z\nA,0.1,0.2,0.6\nB,0.3,0.1,0.6\nC,-0.2,0.25,0.65\nD,0,-0.3,0.6\n");
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) {
    const auto p = dir_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }
  std::vector<std::string> solve(std::vector<std::string> more) const {
    std::vector<std::string> args{"solve", "--fruits", fruits_, "--solver", "nearest"};
    args.insert(args.end(), more.begin(), more.end());
    return args;
  }
  void expect_refused(const std::vector<Case>& cases) const {
    for (const auto& c : cases) {
      std::string line;
      for (const auto& a : c.args) line += a.substr(0, 40) + " ";
      SCOPED_TRACE(line);
      const auto r = run_pickopt(c.args);
      EXPECT_EQ(r.exit_code, 2) << r.err;
      EXPECT_TRUE(test::is_one_error_line(r.err));
      for (const auto& piece : c.message) EXPECT_THAT(r.err, HasSubstr(piece));
      EXPECT_TRUE(r.out.empty());
    }
  }
  std::filesystem::path dir_;
  std::string fruits_;
};

TEST_F(CliHardening, TheFixtureCommandsSucceed) {
  const auto r = run_pickopt(solve({"--runs", "3", "--seed", "18446744073709551615", "--max-time", "1", "--target", "-1e300",
                                    "--format", "JSON"}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["runs"].size(), 3u);
  EXPECT_EQ(run_pickopt({"calibrate", "--list-methods", "--ransac", "0.01", "--trim", "3", "--seed", "0"}).exit_code, 0);
  EXPECT_EQ(run_pickopt({"workspace", "--samples", "1000", "--height", "0.4,0.6", "--height", "-0.1"}).exit_code, 0);
}

TEST_F(CliHardening, Cli11ErrorsAreOneLineWithExit2AndSuggestions) {
  expect_refused({
      {solve({"--rnus", "3"}), {"unknown option of 'pickopt solve'", "'--rnus'", "did you mean '--runs'?"}},
      {solve({"--max-tim=3"}), {"'--max-tim'", "did you mean '--max-time'?"}},
      {{"slove"}, {"unknown subcommand", "'slove'", "did you mean 'solve'?", "bench"}},
      {{"sovlers"}, {"unknown subcommand", "did you mean 'solvers'?"}},
      {{"--verbose"}, {"unknown option of 'pickopt'", "'--verbose'"}},
      {{"solvers", "--format", "xml"}, {"'--format'", "unknown output format", "'xml'", "allowed: table, json"}},
      {{"calibrate", "--list-methods", "--format", "xml"}, {"'--format'", "table, json, yaml"}},
      {{"solvers", "--format", "jsno"}, {"did you mean 'json'?"}},
      {{"transform", "--points", fruits_}, {"'--calibration'", "missing required option", "pickopt transform --help"}},
      {{"handeye", "--poses", fruits_, "--setup", "eye-to-hand"}, {"'--method'", "missing required option"}},
      {solve({"--runs"}), {"'--runs'", "needs a value"}},
      {solve({"--runs", "2", "--runs", "3"}), {"'--runs'", "more than once"}},
      {solve({"--runs", "three"}), {"'--runs'", "not an integer", "'three'"}},
      {solve({"--runs", "2.5"}), {"'--runs'", "not an integer"}},
      {solve({"--max-time", "soon"}), {"'--max-time'", "not a number"}},
      {solve({"--bound=maybe"}), {"--bound", "maybe"}},
      {{"run", "a.yaml", "b.yaml"}, {"unexpected argument for 'pickopt run'", "'b.yaml'"}},
  });
}

TEST_F(CliHardening, RangeTextsAreReadable) {
  const auto r = run_pickopt(solve({"--runs", "0"}));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("[1, 10000]"));
  EXPECT_THAT(r.err, Not(HasSubstr("1797")));
  EXPECT_THAT(r.err, Not(HasSubstr("0.000000")));
  const auto t = run_pickopt(solve({"--max-time", "-1"}));
  EXPECT_EQ(t.exit_code, 2);
  EXPECT_THAT(t.err, HasSubstr(">= 0"));
  EXPECT_THAT(t.err, Not(HasSubstr("1797")));
}

TEST_F(CliHardening, HelpAndVersionStillExit0AndHelpDocumentsTheLimits) {
  const auto h = run_pickopt({"solve", "--help"});
  EXPECT_EQ(h.exit_code, 0) << h.err;
  EXPECT_THAT(h.out, HasSubstr("--runs"));
  EXPECT_THAT(h.out, HasSubstr("[1, 10000]"));
  EXPECT_THAT(h.out, HasSubstr("unsigned 64-bit"));
  const auto v = run_pickopt({"--version"});
  EXPECT_EQ(v.exit_code, 0);
  EXPECT_THAT(v.out, HasSubstr("pickopt "));
  EXPECT_EQ(run_pickopt({"--help"}).exit_code, 0);
}

TEST_F(CliHardening, OverflowAndNegativeIntegersAreRefusedNotWrapped) {
  expect_refused({
      {solve({"--runs", "99999999999999999999999"}), {"'--runs'", "out of range", "[1, 10000]"}},
      {solve({"--runs", "0"}), {"'--runs'", "out of range"}},
      {solve({"--runs", "-1"}), {"'--runs'", "negative"}},
      {solve({"--seed", "-5"}), {"'--seed'", "negative", "'-5'"}},
      {solve({"--seed", "18446744073709551616"}), {"'--seed'", "out of range"}},
      {solve({"--max-evaluations", "-1"}), {"'--max-evaluations'", "negative"}},
      {solve({"--max-evaluations", "1e6"}), {"'--max-evaluations'", "not an integer"}},
      {{"workspace", "--samples", "5"}, {"'--samples'", "[1000, 100000000]"}},
      {{"workspace", "--samples", "1e5"}, {"'--samples'", "not an integer"}},
      {{"workspace", "--samples", "2000", "--seed", "-1"}, {"'--seed'", "negative"}},
      {{"calibrate", "--list-methods", "--ransac-iterations", "0"}, {"'--ransac-iterations'", "[1, 10000000]"}},
      {{"calibrate", "--list-methods", "--ransac-iterations", "4294967297"}, {"'--ransac-iterations'", "out of range"}},
      {{"calibrate", "--list-methods", "--seed", "-5"}, {"'--seed'", "negative"}},
  });
}

TEST_F(CliHardening, NanAndInfAreRefused) {
  expect_refused({
      {solve({"--max-time", "nan"}), {"'--max-time'", "NaN"}},
      {solve({"--max-time", "inf"}), {"'--max-time'", "not finite"}},
      {solve({"--max-time", "1e999"}), {"'--max-time'", "not finite"}},
      {solve({"--target", "nan"}), {"'--target'", "NaN"}},
      {solve({"--target=-inf"}), {"'--target'", "not finite"}},
      {{"calibrate", "--list-methods", "--ransac", "nan"}, {"'--ransac'", "NaN"}},
      {{"calibrate", "--list-methods", "--ransac", "inf"}, {"'--ransac'", "not finite"}},
      {{"calibrate", "--list-methods", "--ransac", "0"}, {"'--ransac'", "> 0"}},
      {{"calibrate", "--list-methods", "--trim", "NaN"}, {"'--trim'", "NaN"}},
      {{"calibrate", "--list-methods", "--trim", "-3"}, {"'--trim'", "> 0"}},
      {{"workspace", "--samples", "1000", "--height", "0.4,nan"}, {"'--height'", "NaN"}},
      {{"workspace", "--samples", "1000", "--height", "inf"}, {"'--height'", "not finite"}},
  });
}

TEST_F(CliHardening, HugeCountsAreRefusedAtOnce) {
  const auto t0 = std::chrono::steady_clock::now();
  expect_refused({
      {solve({"--runs", "1000000000"}), {"'--runs'", "out of range", "[1, 10000]"}},
      {solve({"--runs", "10001"}), {"'--runs'", "[1, 10000]"}},
      {{"bench", "--runs", "1000000000"}, {"'--runs'", "[1, 10000]"}},
      {{"workspace", "--samples", "100000000000"}, {"'--samples'", "out of range"}},
  });
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 20.0);
  EXPECT_EQ(run_pickopt(solve({"--runs", "10000", "--max-time", "0.0001"})).exit_code, 0);  // the maximum itself runs
}

TEST_F(CliHardening, EchoedControlCharactersAreEscapedAndLongValuesCut) {
  const std::string osc = "\x1b]0;x\a";
  const std::string big(100000, 'a');  // argv takes at most 128 KiB per argument; the 1 MB value is in a file
  const auto mb = write("big.csv", "id,x,y,z\n1," + std::string(1000000, '7') + "x,0,0\n");
  expect_refused({
      {{"solve", "--fruits", fruits_, "--solver", osc}, {"unknown solver", "\\x1B]0;x\\x07"}},
      {solve({"--" + osc}), {"unknown option", "\\x1B]0;x\\x07"}},
      {{"\x1b[31mslove"}, {"unknown subcommand", "\\x1B[31mslove"}},
      {{"solvers", "--format", osc}, {"'--format'", "\\x1B]0;x\\x07"}},
      {solve({"--runs", "1\x1b[2J"}), {"'--runs'", "\\x1B[2J"}},
      {{"solve", "--fruits", fruits_, "--solver", big}, {"unknown solver", "(100000 bytes)"}},
      {solve({"--runs", big}), {"'--runs'", "(100000 bytes)"}},
      {{big}, {"unknown subcommand", "(100000 bytes)"}},
      {{"solve", "--fruits", mb}, {"big.csv:2", "(1000001 bytes)"}},
  });
  for (const auto& args : std::vector<std::vector<std::string>>{{"solve", "--solver", big}, {big}, {"solve", "--fruits", mb}}) {
    const auto r = run_pickopt(args);
    EXPECT_LT(r.err.size(), 2000u) << "the message is not cut";
  }
}

TEST_F(CliHardening, ReadersWarningsGoToStderr) {
  const auto mm = write("mm.csv", "id,x,y,z\nA,100,200,600\nB,300,100,600\nC,-200,250,650\n");
  const auto r = run_pickopt({"solve", "--fruits", mm, "--solver", "nearest"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("pickopt: warning: "));
  EXPECT_THAT(r.err, HasSubstr("millimetres"));
  EXPECT_THAT(r.out, Not(HasSubstr("warning")));
  const auto failed = run_pickopt({"solve", "--fruits", mm, "--solver", "nearest", "--start", "Z"});
  EXPECT_EQ(failed.exit_code, 2);
  EXPECT_THAT(failed.err, HasSubstr("pickopt: warning: "));  // the warning explains a failure, so it is kept
  EXPECT_TRUE(test::is_one_error_line(failed.err));
  const auto flat = write("flat.csv",
                          "cx,cy,cz,bx,by,bz\n0.1,0.2,1,0.6,0.2,1\n-0.2,0.1,1,0.3,0.1,1\n0.3,-0.1,1,0.8,-0.1,1\n"
                          "0,0,1,0.5,0,1\n-0.1,-0.3,1,0.4,-0.3,1\n0.25,0.3,1,0.75,0.3,1\n");
  const auto c = run_pickopt({"calibrate", "--pairs", flat, "--format", "json"});
  ASSERT_EQ(c.exit_code, 0) << c.err;
  EXPECT_THAT(c.err, HasSubstr("pickopt: warning: the camera points are nearly coplanar"));
  EXPECT_FALSE(nlohmann::json::parse(c.out)["warnings"].empty());  // and the JSON contract still carries them
}

/// bench refuses, before any run, everything that would give an empty table; a table of failed runs only is exit 3.
class CliBench : public CliHardening {};

TEST_F(CliBench, RefusalsAreExit2WithAClearMessage) {
  PICKOPT_REQUIRE_DATA(optima, "tsplib/optima.csv");
  const std::string data = std::filesystem::path(optima).parent_path().string();
  // nearest and sa on eil51 unless the row names its own --solvers / --instances
  auto bench = [&](std::vector<std::string> more) {
    std::vector<std::string> args{"bench", "--data", data};
    if (std::find(more.begin(), more.end(), "--solvers") == more.end()) args.insert(args.end(), {"--solvers", "nearest,sa"});
    if (std::find(more.begin(), more.end(), "--instances") == more.end()) args.insert(args.end(), {"--instances", "eil51"});
    args.insert(args.end(), more.begin(), more.end());
    return args;
  };
  const auto ok = run_pickopt(bench({"--format", "json"}));
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  const auto rows = nlohmann::json::parse(ok.out)["rows"];
  ASSERT_EQ(rows.size(), 2u);
  for (const auto& r : rows) {  // the runner's rows: optimum from optima.csv, both gaps by the one definition
    EXPECT_EQ(r["optimum"], 426.0);
    EXPECT_DOUBLE_EQ(r["gap_to_optimum"].get<double>(), (r["cost"].get<double>() - 426.0) / 426.0);
    EXPECT_TRUE(r.contains("gap_to_bound"));
  }
  // with --out it is a run directory like any other: the report's bench layout is the table bench prints
  const std::string out_dir = (dir_ / "bench_out").string();
  ASSERT_EQ(run_pickopt(bench({"--out", out_dir, "--quiet"})).exit_code, 0);
  const auto rep = run_pickopt({"report", out_dir, "--layout", "bench"});
  ASSERT_EQ(rep.exit_code, 0) << rep.err;
  EXPECT_THAT(rep.out, HasSubstr("gap to opt. (%)"));
  EXPECT_THAT(rep.out, HasSubstr("eil51"));
  // the shipped descriptor is what bench runs: all 16 instances x 7 solvers, files found through ${PICKOPT_DATA}
  ::setenv("PICKOPT_DATA", std::filesystem::path(data).parent_path().string().c_str(), 1);
  const auto v = run_pickopt({"validate", "embedded:tsplib_benchmark"});
  ::unsetenv("PICKOPT_DATA");
  EXPECT_EQ(v.exit_code, 0) << v.err;
  EXPECT_THAT(v.out, HasSubstr("112 runs"));
  const auto all_failed = run_pickopt(bench({"--solvers", "held-karp", "--instances", "berlin52"}));
  EXPECT_EQ(all_failed.exit_code, 3);
  EXPECT_THAT(all_failed.err, ::testing::StartsWith("pickopt: cannot do this: every one of the 1 runs failed"));
  EXPECT_THAT(all_failed.err, HasSubstr("held-karp"));
  EXPECT_TRUE(all_failed.out.empty());
  expect_refused({
      {bench({"--max-n", "-5"}), {"'--max-n'", "negative"}},
      {bench({"--max-n", "0"}), {"'--max-n'", "out of range"}},
      {bench({"--instances", "nope"}), {"'--instances'", "unknown instance", "'nope'", "berlin52"}},
      {bench({"--instances", "berln52"}), {"did you mean 'berlin52'?"}},
      {bench({"--instances", "a280", "--max-n", "100"}), {"'--instances'", "280 nodes", "--max-n"}},
      {{"bench", "--data", data, "--max-n", "10"}, {"'--max-n'", "no instance", "--max-n 48 or more"}},
      {bench({"--set", "sa.alpha=7"}), {"alpha", "'7'", "(0, 1)"}},
      {bench({"--set", "sa.alhpa=0.9"}), {"unknown option", "did you mean 'alpha'?"}},
      {bench({"--set", "ls.kicks=3"}), {"'--set'", "not in --solvers"}},
      {bench({"--set", "alpha=0.9"}), {"'--set'", "solver.key=value"}},
      {bench({"--solvers", "nearest,tabu"}), {"'--solvers'", "unknown solver", "'tabu'", "held-karp"}},
      {bench({"--solvers", "neerest"}), {"did you mean 'nearest'?"}},
      {bench({"--solvers", ","}), {"'--solvers'", "no solver"}},
      {bench({"--max-time", "nan"}), {"'--max-time'", "NaN"}},
      {bench({"--seed", "-5"}), {"'--seed'", "negative"}},
      {{"bench", "--data", (dir_ / "nowhere").string()}, {"optima.csv"}},
  });
}

TEST_F(CliBench, OptimaTableNumbersGoThroughTheIntegerParser) {
  std::filesystem::create_directories(dir_ / "data");
  std::ofstream(dir_ / "data" / "optima.csv") << "name,type,n,optimum\nx,EUC_2D,1e3,10\n";
  expect_refused({{{"bench", "--data", (dir_ / "data").string()}, {"optima.csv:2", "'n'", "not an integer", "'1e3'"}}});
  std::ofstream(dir_ / "data" / "optima.csv", std::ios::trunc) << "name,type,n,optimum\nx,EUC_2D,-5,10\n";
  expect_refused({{{"bench", "--data", (dir_ / "data").string()}, {"optima.csv:2", "'n'", "negative"}}});
  std::ofstream(dir_ / "data" / "optima.csv", std::ios::trunc) << "name,type,n,optimum\nx,EUC_2D,5,nan\n";
  expect_refused({{{"bench", "--data", (dir_ / "data").string()}, {"optima.csv:2", "'optimum'"}}});
}

}  // namespace
}  // namespace pickopt
