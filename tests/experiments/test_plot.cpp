// Issue 9, figures: pickopt plot trend | convergence | route | residuals. The numbers in each figure's data against
// hand computations over hand-written run directories, the images gnuplot draws (skipped without gnuplot), errors
// that name the bad option, and no image left behind by a failure.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "pickopt/core/errors.hpp"
#include "pickopt/experiments/plot.hpp"
#include "pickopt/experiments/runner.hpp"
#include "pickopt_test.hpp"

namespace pickopt {
namespace {

namespace fs = std::filesystem;
namespace ex = experiments;
using ::testing::HasSubstr;
using ::testing::Not;
using nlohmann::json;
using test::run_pickopt;

using Block = std::vector<std::vector<double>>;

// Blocks of a Plot's data (two blank lines apart), each line's leading numbers (a quoted label ends them).
std::vector<Block> data_blocks(const std::string& data) {
  std::vector<Block> blocks(1);
  std::istringstream in(data);
  int blank = 0;
  for (std::string line; std::getline(in, line);) {
    if (line.empty()) {
      if (++blank == 2 && !blocks.back().empty()) blocks.emplace_back();
      continue;
    }
    blank = 0;
    if (line[0] == '#') continue;
    std::istringstream ls(line);
    std::vector<double> v;
    for (std::string cell; ls >> cell;) {
      if (cell == "NaN") {
        v.push_back(std::nan(""));
        continue;
      }
      try {
        std::size_t used = 0;
        const double d = std::stod(cell, &used);
        if (used != cell.size()) break;
        v.push_back(d);
      } catch (const std::exception&) {
        break;
      }
    }
    blocks.back().push_back(v);
  }
  if (blocks.back().empty()) blocks.pop_back();
  return blocks;
}

double mean_of(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}
double std_of(const std::vector<double>& v) {  // n - 1, as the reports
  const double m = mean_of(v);
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / static_cast<double>(v.size() - 1));
}

bool have_gnuplot() { return !ex::find_gnuplot().empty(); }

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Files in `dir` (the temporary files of an atomic write are hidden: they start with '.').
std::vector<std::string> listing(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

class PlotTest : public test::TempDirTest {
 protected:
  PlotTest() : TempDirTest("pickopt_plot") {}

  // A run directory as pickopt run writes it: rows (one JSON object a line), the plan's order, the resolved experiment.
  std::string run_dir(const std::string& name, const std::vector<json>& rows) {
    const fs::path d = dir_ / name;
    fs::create_directories(d);
    std::ofstream runs(d / "runs.jsonl"), plan(d / "plan.jsonl");
    for (std::size_t i = 0; i < rows.size(); ++i) {
      runs << rows[i].dump() << "\n";
      plan << json{{"index", i}, {"run_id", rows[i]["run_id"]}, {"config", json::object()}}.dump() << "\n";
    }
    std::ofstream(d / "resolved.yaml") << "name: \"" << name << "\"\n";
    return d.string();
  }

  static json sa_row(const std::string& id, const std::string& entry, double ts, double cost, int stagnation = 0) {
    return {{"run_id", id}, {"status", "ok"}, {"experiment", "trend-test"}, {"entry", entry}, {"solver", "sa"},
            {"options.Ts", ts}, {"options.M", 10}, {"options.alpha", 0.9}, {"options.stagnation", stagnation},
            {"problem.objective", "distance-2d"}, {"cost_unit", "m"}, {"problem.end", "closed"}, {"cost", cost}, {"runtime_s", 0.001}, {"evaluations", 500}};
  }

  // Two entries x Ts in {10, 100, 1000} x 3 runs, written out of order, a failed run, and a random run without Ts.
  std::string trend_dir() {
    std::vector<json> rows;
    const double costs_a[3][3] = {{6.0, 5.5, 5.2}, {5.4, 5.3, 5.25}, {5.3, 5.3, 5.3}};
    const double costs_b[3][3] = {{9.0, 10.0, 11.5}, {8.0, 9.5, 9.0}, {7.0, 7.5, 6.9}};
    const double ts[3] = {10, 100, 1000};
    int k = 0;
    for (int p : {2, 0, 1})
      for (int r = 0; r < 3; ++r) {
        rows.push_back(sa_row(id_of("a", k++), "SA (T < Tf)", ts[p], costs_a[p][r]));
        rows.push_back(sa_row(id_of("b", k++), "SA (K = 9)", ts[p], costs_b[p][r], 9));
      }
    json failed = sa_row("f0000000000000001", "SA (T < Tf)", 100, 0.1);
    failed["status"] = "failed";
    failed["message"] = "boom";
    failed.erase("cost");
    rows.push_back(failed);
    rows.push_back({{"run_id", "r0000000000000001"}, {"status", "ok"}, {"experiment", "trend-test"}, {"entry", "random"},
                    {"solver", "random"}, {"problem.objective", "distance-2d"}, {"cost_unit", "m"}, {"cost", 14.0}, {"runtime_s", 0.0}, {"evaluations", 1}});
    return run_dir("trend", rows);
  }

  // A 16-character run id: the prefix, k, zeros.
  static std::string id_of(const std::string& prefix, int k) {
    std::string id = prefix + std::to_string(k);
    return id + std::string(16 - id.size(), '0');
  }

  static ex::TrendRequest trend(const std::string& param) {
    ex::TrendRequest r;
    r.param = param;
    return r;
  }
};

// ---- trend ---------------------------------------------------------------------------------------------------

TEST_F(PlotTest, TrendDataHoldsMeanMinStdOfEveryPointInIncreasingParameter) {
  const auto rows = ex::read_rows(trend_dir());
  const ex::Plot plot = ex::trend_plot(rows, trend("Ts"));
  const auto blocks = data_blocks(plot.data);
  ASSERT_EQ(blocks.size(), 2u) << plot.data;
  const std::vector<std::vector<double>> a = {{6.0, 5.5, 5.2}, {5.4, 5.3, 5.25}, {5.3, 5.3, 5.3}};
  const std::vector<std::vector<double>> b = {{9.0, 10.0, 11.5}, {8.0, 9.5, 9.0}, {7.0, 7.5, 6.9}};
  const double ts[3] = {10, 100, 1000};
  for (int line = 0; line < 2; ++line) {
    ASSERT_EQ(blocks[line].size(), 3u);
    for (int p = 0; p < 3; ++p) {
      const auto& costs = line == 0 ? a[p] : b[p];
      const auto& d = blocks[line][p];
      ASSERT_EQ(d.size(), 6u);
      EXPECT_EQ(d[0], ts[p]);  // sorted by Ts although the rows were not
      EXPECT_EQ(d[1], 3);      // the failed run is not counted
      EXPECT_NEAR(d[2], mean_of(costs), 1e-12);
      EXPECT_NEAR(d[3], *std::min_element(costs.begin(), costs.end()), 1e-12);
      EXPECT_NEAR(d[4], std_of(costs), 1e-12);
    }
  }
  EXPECT_NEAR(blocks[0][2][4], 0.0, 1e-12);  // equal costs: std 0
  EXPECT_THAT(plot.data, HasSubstr("SA (T < Tf)"));
  EXPECT_THAT(plot.data, HasSubstr("SA (K = 9)"));
  // The random entry has no Ts, the failed run is not in the statistics: both said.
  EXPECT_THAT(testing::PrintToString(plot.notes), HasSubstr("random"));
  EXPECT_THAT(testing::PrintToString(plot.notes), HasSubstr("1 failed run"));
  // Axes: the swept parameter with the cost's unit, std on the right axis.
  EXPECT_THAT(plot.commands, HasSubstr("set xlabel 'initial temperature T_s (m)'"));
  EXPECT_THAT(plot.commands, HasSubstr("route length (m)"));
  EXPECT_THAT(plot.commands, HasSubstr("set ylabel 'std (m)'"));  // the lower panel
  EXPECT_THAT(plot.commands, HasSubstr("using 1:5"));
  EXPECT_THAT(plot.commands, Not(HasSubstr("logscale")));
  EXPECT_THAT(ex::trend_plot(rows, [] { auto r = trend("options.Ts"); r.logx = true; return r; }()).commands, HasSubstr("set logscale x"));
}

TEST_F(PlotTest, TrendOfAnotherMetricAndLinesPerOtherSweptColumn) {
  // One entry sweeping Ts and stagnation: one line per stagnation value.
  std::vector<json> rows;
  int k = 0;
  for (double ts : {1.0, 2.0})
    for (int st : {0, 9})
      for (double c : {1.0, 3.0}) {
        json r = sa_row(id_of("c", k++), "SA", ts, c + ts + st, st);
        r["metrics.temperature_steps"] = 10.0 * ts + st + c;
        rows.push_back(r);
      }
  auto req = trend("Ts");
  req.metric = "temperature_steps";  // the one column ending in .temperature_steps
  const ex::Plot plot = ex::trend_plot(ex::read_rows(run_dir("grid", rows)), req);
  const auto blocks = data_blocks(plot.data);
  ASSERT_EQ(blocks.size(), 2u);
  EXPECT_THAT(plot.data, HasSubstr("SA (stagnation = 0)"));
  EXPECT_THAT(plot.data, HasSubstr("SA (stagnation = 9)"));
  EXPECT_NEAR(blocks[1][1][2], mean_of({20 + 9 + 1, 20 + 9 + 3}), 1e-12);  // stagnation 9, Ts 2
  EXPECT_NEAR(blocks[1][1][3], 30, 1e-12);
  EXPECT_THAT(plot.commands, HasSubstr("set ylabel 'temperature steps'"));
}

TEST_F(PlotTest, TrendBadParameterOrMetricIsAnErrorNamingItAndTheColumns) {
  const auto rows = ex::read_rows(trend_dir());
  try {
    ex::trend_plot(rows, trend("Tss"));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().key, "--param");
    EXPECT_EQ(e.value(), "Tss");
    EXPECT_THAT(std::string(e.what()), HasSubstr("did you mean 'options.Ts'"));
    EXPECT_THAT(e.allowed(), HasSubstr("options.Ts"));  // the swept columns listed, first
    EXPECT_EQ(e.allowed().rfind("options.Ts", 0), 0u) << e.allowed();
    EXPECT_THAT(e.allowed(), HasSubstr("options.M"));
  }
  try {
    ex::trend_plot(rows, trend("problem.end"));  // a column, but text
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr("not numeric"));
  }
  auto req = trend("Ts");
  req.metric = "cots";
  try {
    ex::trend_plot(rows, req);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().key, "--metric");
    EXPECT_THAT(std::string(e.what()), HasSubstr("did you mean 'cost'"));
    EXPECT_THAT(e.allowed(), HasSubstr("runtime_s"));
  }
}

TEST_F(PlotTest, CliTrendBadParameterExitsTwoAndWritesNothing) {
  const auto dir = trend_dir();
  const auto png = path("fig.png");
  const auto r = run_pickopt({"plot", "trend", dir, "--param", "Tss", "--out", png});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("--param"));
  EXPECT_THAT(r.err, HasSubstr("'Tss'"));
  EXPECT_THAT(r.err, HasSubstr("did you mean 'options.Ts'"));
  EXPECT_THAT(r.err, HasSubstr("options.alpha"));
  EXPECT_FALSE(fs::exists(png));
  const auto bad_ext = run_pickopt({"plot", "trend", dir, "--param", "Ts", "--out", path("fig.jpg")});
  EXPECT_EQ(bad_ext.exit_code, 2);
  EXPECT_THAT(bad_ext.err, HasSubstr(".png, .svg, .pdf"));
  const auto typo = run_pickopt({"plot", "trnd", dir, "--param", "Ts", "--out", png});
  EXPECT_EQ(typo.exit_code, 2);
  EXPECT_THAT(typo.err, HasSubstr("did you mean 'trend'"));
  const auto no_dir = run_pickopt({"plot", "trend", path("nowhere"), "--param", "Ts", "--out", png});
  EXPECT_EQ(no_dir.exit_code, 2);
  EXPECT_FALSE(fs::exists(png));
}

TEST_F(PlotTest, CliTrendDrawsPngSvgAndPdfWithScriptAndData) {
  if (!have_gnuplot()) GTEST_SKIP() << "gnuplot not installed (Debian package gnuplot-nox)";
  const auto dir = trend_dir();
  const auto r = run_pickopt({"plot", "trend", dir, "--param", "Ts", "--logx", "--out", path("t.png"), "--script-out", path("t.gp"),
                              "--data-out", path("t.dat"), "--format", "json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["format"], "png");
  EXPECT_EQ(j["width_in"], 3.5);
  EXPECT_EQ(j["height_in"], 3.0);
  const std::string png = file_bytes(path("t.png"));
  ASSERT_GT(png.size(), 1000u);
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  // 3.5 x 3 in (a trend's two panels) at 300 dpi: the width and height in the IHDR chunk.
  auto be32 = [&](std::size_t at) { return (std::uint32_t(std::uint8_t(png[at])) << 24) | (std::uint32_t(std::uint8_t(png[at + 1])) << 16) |
                                           (std::uint32_t(std::uint8_t(png[at + 2])) << 8) | std::uint32_t(std::uint8_t(png[at + 3])); };
  EXPECT_EQ(be32(16), 1050u);
  EXPECT_EQ(be32(20), 900u);
  EXPECT_THAT(file_bytes(path("t.gp")), HasSubstr("$data << PICKOPT_EOD"));
  EXPECT_EQ(data_blocks(file_bytes(path("t.dat"))).size(), 2u);
  EXPECT_THAT(r.err, HasSubstr("warning: rows without options.Ts left out (entries: random)"));
  const auto svg = run_pickopt({"plot", "trend", dir, "--param", "Ts", "--out", path("t.svg")});
  ASSERT_EQ(svg.exit_code, 0) << svg.err;
  EXPECT_THAT(file_bytes(path("t.svg")), HasSubstr("<svg"));
  EXPECT_THAT(file_bytes(path("t.svg")), HasSubstr("initial temperature"));
  const auto pdf = run_pickopt({"plot", "trend", dir, "--param", "Ts", "--out", path("t.pdf")});
  if (pdf.exit_code == 3) {
    EXPECT_THAT(pdf.err, HasSubstr("pdfcairo"));
  } else {
    ASSERT_EQ(pdf.exit_code, 0) << pdf.err;
    EXPECT_EQ(file_bytes(path("t.pdf")).substr(0, 5), "%PDF-");
  }
}

// ---- gnuplot missing or failing ---------------------------------------------------------------------------------

class ScopedEnv {
 public:
  ScopedEnv(const char* name, const std::string& value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old, had_ = true;
    ::setenv(name, value.c_str(), 1);
  }
  ~ScopedEnv() { had_ ? ::setenv(name_, old_.c_str(), 1) : ::unsetenv(name_); }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  const char* name_;
  std::string old_;
  bool had_ = false;
};

TEST_F(PlotTest, MissingOrFailingGnuplotExitsThreeAndLeavesNoImage) {
  const auto dir = trend_dir();
  const auto png = path("fig.png");
  {
    ScopedEnv env("PICKOPT_GNUPLOT", path("no-such-gnuplot"));
    const auto r = run_pickopt({"plot", "trend", dir, "--param", "Ts", "--out", png, "--script-out", path("s.gp")});
    EXPECT_EQ(r.exit_code, 3) << r.err;
    EXPECT_THAT(r.err, HasSubstr("PICKOPT_GNUPLOT"));
    EXPECT_FALSE(fs::exists(png));
    EXPECT_TRUE(fs::exists(path("s.gp")));  // the script is right: gnuplot elsewhere can draw it
  }
  {
    ScopedEnv env("PATH", path("empty-bin"));  // no gnuplot on PATH (and no PICKOPT_GNUPLOT)
    ::unsetenv("PICKOPT_GNUPLOT");
    fs::create_directories(path("empty-bin"));
    try {
      ex::render_plot(ex::trend_plot(ex::read_rows(dir), trend("Ts")), png, {"command line", 0, "--out"});
      FAIL() << "no error";
    } catch (const InfeasibleError& e) {
      EXPECT_THAT(std::string(e.what()), HasSubstr("gnuplot-nox"));
    }
    EXPECT_FALSE(fs::exists(png));
  }
  // A gnuplot that fails, and one that prints something that is not an image: no file, the reason said.
  const auto failing = write("failing-gnuplot", "#!/bin/sh\ncat >/dev/null\necho 'line 3: invalid command' >&2\nexit 1\n");
  const auto garbage = write("garbage-gnuplot", "#!/bin/sh\ncat >/dev/null\necho 'not an image'\n");
  fs::permissions(failing, fs::perms::owner_all);
  fs::permissions(garbage, fs::perms::owner_all);
  for (const auto& [exe, said] : {std::pair{failing, "invalid command"}, std::pair{garbage, "no PNG image"}}) {
    ScopedEnv env("PICKOPT_GNUPLOT", exe);
    const auto r = run_pickopt({"plot", "trend", dir, "--param", "Ts", "--out", png});
    EXPECT_EQ(r.exit_code, 3) << r.err;
    EXPECT_THAT(r.err, HasSubstr(said));
    EXPECT_FALSE(fs::exists(png));
  }
  for (const auto& name : listing(dir_.string())) EXPECT_NE(name.rfind(".fig.png", 0), 0u) << "temporary file left: " << name;
}

TEST_F(PlotTest, ScriptHoldsTerminalSizeDataAndQuotedLabels) {
  ex::Plot plot;
  plot.data = "1 2\n";
  plot.commands = "plot $data using 1:2 title 'x'\n";
  ex::FigureStyle style;
  const std::string png = ex::gnuplot_script(plot, ex::ImageFormat::Png, style);
  EXPECT_THAT(png, HasSubstr("size 1050,700"));
  EXPECT_THAT(png, HasSubstr("pngcairo"));
  EXPECT_THAT(png, HasSubstr("$data << PICKOPT_EOD\n1 2\nPICKOPT_EOD\n"));
  EXPECT_THAT(ex::gnuplot_script(plot, ex::ImageFormat::Svg, style), HasSubstr("set terminal svg size 336,224"));
  EXPECT_THAT(ex::gnuplot_script(plot, ex::ImageFormat::Pdf, style), HasSubstr("size 3.5in,2.333in"));
  // A label with a quote, a newline and enhanced-text markup cannot break out of its string.
  std::vector<json> rows;
  for (int k = 0; k < 4; ++k) rows.push_back(sa_row(id_of("q", k), "it's\nbad_{x}", k < 2 ? 1.0 : 2.0, 5.0 + k));
  const ex::Plot p = ex::trend_plot(rows, trend("Ts"));
  EXPECT_THAT(p.commands, HasSubstr("'it''s\\nbad_{x}' noenhanced"));
  EXPECT_THAT(p.data, Not(HasSubstr("it's\nbad")));
  if (!have_gnuplot()) return;
  EXPECT_NO_THROW(ex::render_plot(p, path("q.png"), {"command line", 0, "--out"}));
  EXPECT_TRUE(fs::exists(path("q.png")));
}

// ---- convergence ---------------------------------------------------------------------------------------------------

TEST_F(PlotTest, ConvergenceStepsAreEvaluationsOverMHeldToTheLastEvaluation) {
  json a1 = sa_row("a100000000000000", "SA", 100, 5.5);
  a1["trace"] = json::array({json::array({1, 0.0, 9.0}), json::array({25, 0.001, 7.0}), json::array({130, 0.002, 5.5})});
  json a2 = sa_row("a200000000000000", "SA", 1000, 5.2);  // the best run of SA
  a2["trace"] = json::array({json::array({1, 0.0, 8.0}), json::array({40, 0.001, 6.0}), json::array({300, 0.003, 5.2})});
  a2["runtime_s"] = 0.004;
  json r1 = {{"run_id", "r100000000000000"}, {"status", "ok"}, {"entry", "random"}, {"solver", "random"}, {"problem.objective", "distance-2d"}, {"cost_unit", "m"},
             {"cost", 12.0}, {"evaluations", 1}, {"runtime_s", 0.0}, {"trace", json::array({json::array({1, 0.0, 12.0})})}};
  const auto rows = ex::read_rows(run_dir("conv", {a1, a2, r1}));
  ex::ConvergenceRequest req;
  req.runs.entries = {"SA"};
  ex::Plot plot = ex::convergence_plot(rows, req);
  auto blocks = data_blocks(plot.data);
  ASSERT_EQ(blocks.size(), 1u);
  const Block expect = {{0.1, 1, 0.0, 8.0}, {4.0, 40, 0.001, 6.0}, {30.0, 300, 0.003, 5.2}, {50.0, 500, 0.004, 5.2}};
  ASSERT_EQ(blocks[0].size(), expect.size());
  for (std::size_t i = 0; i < expect.size(); ++i)
    for (std::size_t k = 0; k < 4; ++k) EXPECT_NEAR(blocks[0][i][k], expect[i][k], 1e-12) << i << "," << k;
  EXPECT_THAT(plot.commands, HasSubstr("temperature step (cost evaluations / M)"));
  EXPECT_THAT(plot.commands, HasSubstr("with steps"));
  EXPECT_THAT(plot.commands, HasSubstr("best route length so far (m)"));
  EXPECT_THAT(plot.data, HasSubstr("Ts = 1000"));  // the swept value of the picked run

  // Every entry: the random run has no options.M, so the axis is cost evaluations for both.
  plot = ex::convergence_plot(rows, {});
  blocks = data_blocks(plot.data);
  ASSERT_EQ(blocks.size(), 2u);
  EXPECT_EQ(blocks[0][1][0], 40);
  EXPECT_THAT(plot.commands, HasSubstr("set xlabel 'cost evaluations'"));
  req = {};
  req.x = ex::ConvergenceAxis::Step;
  EXPECT_THROW(ex::convergence_plot(rows, req), InputError);
  req.x = ex::ConvergenceAxis::Time;
  req.runs.run_ids = {"a100"};  // a unique prefix
  blocks = data_blocks(ex::convergence_plot(rows, req).data);
  ASSERT_EQ(blocks.size(), 1u);
  EXPECT_NEAR(blocks[0][2][0], 0.002, 1e-15);
  EXPECT_NEAR(blocks[0].back()[0], 0.002, 1e-15);  // held at the run's last evaluation (500) and its run time
  EXPECT_EQ(blocks[0].back()[1], 500);
}

TEST_F(PlotTest, ConvergenceWithoutOrWithABadTraceIsAnErrorNamingTheRun) {
  json a = sa_row("a100000000000000", "SA", 100, 5.5);
  json b = sa_row("b100000000000000", "SA2", 100, 5.0);
  b["trace"] = json::array({json::array({5, 0.0, 6.0}), json::array({3, 0.0, 5.0})});  // evaluations go back
  const auto rows = ex::read_rows(run_dir("bad", {a, b}));
  ex::ConvergenceRequest req;
  req.runs.run_ids = {"a100000000000000"};
  try {
    ex::convergence_plot(rows, req, "DIR/runs*.jsonl");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, "DIR/runs*.jsonl");
    EXPECT_EQ(e.where().key, "trace");
    EXPECT_EQ(e.value(), "a100000000000000");
    EXPECT_THAT(e.allowed(), HasSubstr("outputs: {trace: true}"));
  }
  req.runs.run_ids = {"b100000000000000"};
  EXPECT_THROW(ex::convergence_plot(rows, req), InputError);
  req.runs.run_ids = {"c1"};
  try {
    ex::convergence_plot(rows, req);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().key, "--run-id");
  }
  req.runs = {};
  req.runs.entries = {"SA3"};
  try {
    ex::convergence_plot(rows, req);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().key, "--entry");
    EXPECT_THAT(std::string(e.what()), HasSubstr("did you mean"));
    EXPECT_THAT(e.allowed(), HasSubstr("SA, SA2"));
  }
}

// ---- routes ----------------------------------------------------------------------------------------------------------

TEST_F(PlotTest, RouteClosesTheLoopOfAClosedTourOnly) {
  json tour = sa_row("t100000000000000", "SA", 100, 4.0);
  tour["route"] = json::array({"3", "1", "2", "4"});
  tour["route_xyz"] = json::array({json::array({0, 0, 0.6}), json::array({1, 0, 0.6}), json::array({1, 1, 0.6}), json::array({0, 1, 0.6})});
  json worse = sa_row("t200000000000000", "SA", 100, 4.8);  // not the best of SA
  worse["route_xyz"] = tour["route_xyz"];
  json path_row = tour;
  path_row["run_id"] = "p100000000000000";
  path_row["entry"] = "open";
  path_row["problem.end"] = "free";
  path_row["cost"] = 3.0;
  const auto rows = ex::read_rows(run_dir("route", {tour, worse, path_row}));
  const ex::Plot plot = ex::route_plot(rows, {});
  const auto blocks = data_blocks(plot.data);
  ASSERT_EQ(blocks.size(), 2u);
  ASSERT_EQ(blocks[0].size(), 5u);  // closed: the start again at the end
  EXPECT_EQ(blocks[0][4], (std::vector<double>{4, 0, 0, 0.6}));
  EXPECT_EQ(blocks[0][2], (std::vector<double>{2, 1, 1, 0.6}));
  ASSERT_EQ(blocks[1].size(), 4u);  // open path: not closed
  EXPECT_THAT(plot.data, HasSubstr("\"3\""));  // the fruit labels travel with the points
  EXPECT_THAT(plot.commands, HasSubstr("set size ratio -1"));
  EXPECT_THAT(plot.commands, HasSubstr("cols = 2\nrows = 1\n"));  // side by side
  EXPECT_THAT(plot.commands, HasSubstr("'SA: 4.0000 m'"));  // Ts is not swept within SA: not in the title
  EXPECT_THAT(plot.commands, HasSubstr("title 'end'"));
  EXPECT_THAT(plot.commands, HasSubstr("set xlabel 'x (m)'"));
  EXPECT_EQ(plot.width_in, 7.0);
}

TEST_F(PlotTest, RouteErrors) {
  std::vector<json> rows;
  for (int k = 0; k < 7; ++k) {
    std::string entry = "E";
    entry += std::to_string(k);  // (not "E" + ...: GCC 12 warns -Wrestrict on that, a false positive)
    json r = sa_row(id_of("e", k), entry, 100, 4.0);
    r["route_xyz"] = json::array({json::array({0, 0, 0}), json::array({1, 0, 0})});
    rows.push_back(r);
  }
  rows[3]["route_xyz"][1] = json::array({1, "x", 0});
  const auto dir = run_dir("many", rows);
  const auto read = ex::read_rows(dir);
  try {
    ex::route_plot(read, {});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr("at most 6"));
  }
  ex::RouteRequest req;
  req.runs.entries = {"E3"};
  try {
    ex::route_plot(read, req, "DIR");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().key, "route_xyz");
    EXPECT_THAT(std::string(e.what()), HasSubstr("element 1"));
  }
  // A CLI failure leaves no image.
  const auto r = run_pickopt({"plot", "route", dir, "--entry", "E3", "--out", path("r.png")});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_FALSE(fs::exists(path("r.png")));
}

TEST_F(PlotTest, CliRouteAndConvergenceDraw) {
  if (!have_gnuplot()) GTEST_SKIP() << "gnuplot not installed (Debian package gnuplot-nox)";
  json a = sa_row("a100000000000000", "SA", 100, 4.0);
  a["route_xyz"] = json::array({json::array({0, 0, 0.6}), json::array({1, 0, 0.6}), json::array({1, 1, 0.6}), json::array({0, 1, 0.6})});
  a["trace"] = json::array({json::array({1, 0.0, 6.0}), json::array({40, 0.001, 4.0})});
  const auto dir = run_dir("draw", {a});
  auto r = run_pickopt({"plot", "route", dir, "--labels", "--out", path("r.png")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(file_bytes(path("r.png")).substr(1, 3), "PNG");
  r = run_pickopt({"plot", "convergence", dir, "--out", path("c.svg")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(file_bytes(path("c.svg")), HasSubstr("temperature step"));
}

// ---- calibration residuals ------------------------------------------------------------------------------------------

TEST_F(PlotTest, ResidualsInMillimetresWithOutliersAndLeaveOneOut) {
  const auto a = write("a.json", json{{"method", "rigid-svd"}, {"residuals_m", {0.001, 0.002, 0.0005}}, {"inliers", {1, 0, 1}},
                                      {"loo_errors_m", {0.0015, nullptr, 0.0007}}, {"rms_m", 0.0013}}.dump());
  const auto b = write("b.json", json{{"method", "ceres"}, {"residuals_m", {0.0011, 0.0019, 0.0004}}, {"inliers", {true, true, true}},
                                      {"rms_m", 0.0012}}.dump());
  const auto ra = ex::read_calibration_json(a);
  EXPECT_EQ(ra.name, "rigid-svd");
  EXPECT_NEAR(ra.residual_mm[1], 2.0, 1e-12);
  EXPECT_NEAR(ra.rms_mm, 1.3, 1e-12);
  const ex::Plot plot = ex::residuals_plot({ra, ex::read_calibration_json(b)}, {});
  const auto blocks = data_blocks(plot.data);
  ASSERT_EQ(blocks.size(), 2u);
  ASSERT_EQ(blocks[0].size(), 3u);
  EXPECT_NEAR(blocks[0][0][2], 1.0, 1e-12);
  EXPECT_NEAR(blocks[0][0][3], 1.5, 1e-12);
  EXPECT_TRUE(std::isnan(blocks[0][1][3]));
  EXPECT_EQ(blocks[0][1][4], 0);  // the outlier
  EXPECT_NEAR(blocks[1][2][2], 0.4, 1e-12);
  EXPECT_LT(blocks[0][0][1], 1.0);  // side by side around pair 1
  EXPECT_GT(blocks[1][0][1], 1.0);
  EXPECT_THAT(plot.commands, HasSubstr("residual norm (mm)"));
  EXPECT_THAT(plot.commands, HasSubstr("outlier"));
  EXPECT_THAT(plot.commands, HasSubstr("'rigid-svd: rms 1.30 mm'"));
  // Not a calibration result, or a different pair count: errors naming the file and key.
  try {
    ex::read_calibration_json(write("c.json", R"({"method": "x", "residuals_m": [0.1, "y"]})"));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().key, "residuals_m");
    EXPECT_THAT(e.where().file, HasSubstr("c.json"));
  }
  EXPECT_THROW(ex::read_calibration_json(write("d.json", "[1, 2]")), InputError);
  const auto two = ex::read_calibration_json(write("e.json", R"({"method": "y", "residuals_m": [0.1, 0.2]})"));
  EXPECT_THROW(ex::residuals_plot({ra, two}, {}), InputError);
}

TEST_F(PlotTest, CliResidualsOfARealCalibration) {
  if (!have_gnuplot()) GTEST_SKIP() << "gnuplot not installed (Debian package gnuplot-nox)";
  // 8 pairs under a known transform, one shifted by 5 cm: rigid-svd with RANSAC finds it.
  std::string csv = "cx,cy,cz,bx,by,bz\n";
  const double pts[8][3] = {{0.1, 0.0, 1.0}, {0.0, 0.2, 0.9}, {-0.2, 0.1, 1.1}, {0.15, -0.1, 0.8},
                            {-0.1, -0.2, 1.0}, {0.2, 0.2, 1.2}, {-0.15, 0.05, 0.85}, {0.05, -0.15, 1.15}};
  for (int i = 0; i < 8; ++i) {
    const double bx = -pts[i][1] + 0.5 + (i == 4 ? 0.05 : 0.0) + 0.0003 * (i % 3), by = pts[i][0] + 0.1, bz = pts[i][2] - 0.2 - 0.0002 * (i % 2);
    csv += std::to_string(pts[i][0]) + "," + std::to_string(pts[i][1]) + "," + std::to_string(pts[i][2]) + "," + std::to_string(bx) + "," +
           std::to_string(by) + "," + std::to_string(bz) + "\n";
  }
  const auto pairs = write("pairs.csv", csv);
  auto r = run_pickopt({"calibrate", "--pairs", pairs, "--method", "rigid-svd", "--ransac", "0.01", "--format", "json"}, "> '" + path("cal.json") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto rec = ex::read_calibration_json(path("cal.json"));
  ASSERT_EQ(rec.residual_mm.size(), 8u);
  EXPECT_FALSE(rec.inlier[4]);
  EXPECT_GT(rec.residual_mm[4], 40.0);
  r = run_pickopt({"plot", "residuals", path("cal.json"), "--out", path("res.png"), "--data-out", path("res.dat")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(file_bytes(path("res.png")).substr(1, 3), "PNG");
  const auto blocks = data_blocks(file_bytes(path("res.dat")));
  ASSERT_EQ(blocks.size(), 1u);
  EXPECT_NEAR(blocks[0][4][2], rec.residual_mm[4], 1e-6);
  const auto bad = run_pickopt({"plot", "residuals", pairs, "--out", path("bad.png")});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_FALSE(fs::exists(path("bad.png")));
}

}  // namespace
TEST_F(PlotTest, JointsOfAPlanOneBlockPerJointInPickingOrder) {
  const std::string plan = write("plan.json", R"({"solver": "multi-weight", "objective": "joint-weighted", "fruits": [
      {"id": "7", "waypoints_deg": {"pre_pick": [10, 20], "pick": [11, 21], "drop_off": [-5, 0]}},
      {"id": "2", "waypoints_deg": {"pre_pick": [30, 40], "pick": [31, 41], "drop_off": [-5, 0]}}]})");
  const ex::PlanAngles p = ex::read_plan_json(plan);
  EXPECT_EQ(p.fruit_ids, (std::vector<std::string>{"7", "2"}));
  const ex::Plot plot = ex::joints_plot(p, {});
  const auto blocks = data_blocks(plot.data);
  ASSERT_EQ(blocks.size(), 2u);  // two joints
  ASSERT_EQ(blocks[1].size(), 6u);  // 2 fruits x 3 waypoints
  EXPECT_EQ(blocks[1][3][0], 4);
  EXPECT_EQ(blocks[1][3][1], 40);  // joint 2 at fruit 2's pre-pick
  EXPECT_THAT(plot.commands, HasSubstr("'7' 1, '2' 4"));
  EXPECT_THAT(plot.commands, HasSubstr("joint angle (deg)"));
  EXPECT_THROW(ex::read_plan_json(write("bad.json", R"({"fruits": []})")), InputError);
  EXPECT_THROW(ex::read_plan_json(write("bad2.json", R"({"fruits": [{"id": "1", "waypoints_deg": {"pick": [1, "x"]}}]})")), InputError);
  EXPECT_THROW(ex::read_plan_json(write("bad3.json", R"({"fruits": [{"id": "1", "waypoints_deg": {"pre_pick": [1, 2], "pick": [1]}}]})")), InputError);
}


TEST_F(PlotTest, EnergyPerMoveStacksEachFruitsSegmentsAndSumsToThePlansEnergy) {
  const std::string fruits = write("f.csv", "id,x,y,z\na,0.45,0.10,0.35\nb,0.45,0.10,0.55\nc,0.40,-0.15,0.30\n");
  const auto r = test::run_pickopt({"plan", "--robot", "aubo_i5", "--fruits", fruits, "--dwell", "1.5", "--format", "json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string plan = write("plan.json", r.out);
  const json j = json::parse(r.out);
  const ex::PlanAngles p = ex::read_plan_json(plan);
  ASSERT_EQ(p.segment_energy_j.size(), 3u);
  EXPECT_EQ(p.segment_energy_j[0].size(), 4u);  // approach, pick, dwell, drop-off
  const ex::Plot plot = ex::energy_plot(p, {});
  std::istringstream data(plot.data);
  double sum = 0;
  int rows = 0;
  for (std::string line; std::getline(data, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream row(line);
    int order = 0;
    std::string id;
    double approach = 0, pick = 0, dwell = 0, drop = 0;
    row >> order >> id >> approach >> pick >> dwell >> drop;
    ASSERT_FALSE(row.fail()) << line;
    EXPECT_EQ(order, ++rows);
    EXPECT_EQ(id, "\"" + j["fruits"][static_cast<std::size_t>(rows - 1)]["id"].get<std::string>() + "\"");
    EXPECT_GT(dwell, 0);
    EXPECT_NEAR(approach + pick + dwell + drop, 3600 * j["fruits"][static_cast<std::size_t>(rows - 1)]["energy_wh"].get<double>(), 1e-9);
    sum += approach + pick + dwell + drop;
  }
  EXPECT_EQ(rows, 3);
  EXPECT_NEAR(sum, 3600 * j["totals"]["energy_wh"].get<double>(), 1e-9);
  EXPECT_THAT(plot.commands, HasSubstr("rowstacked"));
  // a plan without segment energies, and a damaged one, are errors naming the key
  const auto none = test::input_error([&] {
    ex::energy_plot(ex::read_plan_json(write("old.json", R"({"fruits": [{"id": "1", "waypoints_deg": {"pre_pick": [1, 2], "pick": [1, 3]}}]})")), {});
  });
  ASSERT_TRUE(none.has_value());
  EXPECT_EQ(none->where().key, "fruits[0].segments");
  const auto bad = test::input_error([&] {
    ex::read_plan_json(write("bad.json", R"({"fruits": [{"id": "1", "waypoints_deg": {"pick": [1, 3]}, "segments": [{"kind": "fly", "energy_j": 1}]}]})"));
  });
  ASSERT_TRUE(bad.has_value());
  EXPECT_EQ(bad->where().key, "fruits[0].segments[0].kind");
  EXPECT_THAT(bad->allowed(), HasSubstr("approach, pick, dwell, drop_off"));
}

}  // namespace pickopt
