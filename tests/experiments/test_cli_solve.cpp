// The `pickopt solve` / `solvers` / `run` contract and its errors.
#include <gmock/gmock.h>
#include <nlohmann/json.hpp>

#include <fstream>
#include <numeric>

#include "pickopt/core/tsplib.hpp"
#include "pickopt_test.hpp"

namespace pickopt {
namespace {

using ::testing::HasSubstr;
using test::run_pickopt;

std::string temp_file(const std::string& name, const std::string& contents) {
  const auto p = std::filesystem::temp_directory_path() / ("pickopt_test_" + name);
  std::ofstream(p) << contents;
  return p.string();
}

TEST(CliSolve, JsonContractOnBerlin52) {
  PICKOPT_REQUIRE_DATA(tsp, "tsplib/berlin52.tsp");
  const auto r = run_pickopt({"solve", "--instance", tsp, "--solver", "sa", "--runs", "2", "--seed", "1", "--bound", "--format", "json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["solver"], "sa");
  EXPECT_EQ(j["instance"], "berlin52");
  EXPECT_EQ(j["n"], 52);
  ASSERT_EQ(j["runs"].size(), 2u);
  EXPECT_EQ(j["runs"][0]["seed"], 1);  // the master seed; run r is its stream r (never seed + r)
  EXPECT_EQ(j["runs"][1]["seed"], 1);
  EXPECT_EQ(j["runs"][1]["stream"], 1);
  // --seed 2 shares no run with --seed 1 (with seed + r its run 0 would equal --seed 1's run 1)
  const auto r2 = run_pickopt({"solve", "--instance", tsp, "--solver", "random", "--runs", "3", "--seed", "2", "--format", "json"});
  const auto r1 = run_pickopt({"solve", "--instance", tsp, "--solver", "random", "--runs", "3", "--seed", "1", "--format", "json"});
  ASSERT_EQ(r1.exit_code, 0);
  ASSERT_EQ(r2.exit_code, 0);
  const auto j1 = nlohmann::json::parse(r1.out);  // named: a range-for over parse(...)["runs"] would dangle
  const auto j2 = nlohmann::json::parse(r2.out);
  for (const auto& a : j1["runs"])
    for (const auto& b : j2["runs"]) EXPECT_NE(a["cost"], b["cost"]);
  std::vector<int> order = j["runs"][0]["order"].get<std::vector<int>>();
  std::vector<int> ids(52);
  std::iota(ids.begin(), ids.end(), 1);
  EXPECT_TRUE(test::is_permutation_of(order, ids));
  EXPECT_LE(j["best_cost"].get<double>(), j["mean_cost"].get<double>());
  EXPECT_GE(j["best_cost"].get<double>(), 7542.0);            // the proven optimum
  EXPECT_LE(j["lower_bound"].get<double>(), 7542.0);          // a certified bound never exceeds it
  EXPECT_GT(j["lower_bound"].get<double>(), 0.95 * 7542.0);   // and the 1-tree bound is tight
  EXPECT_TRUE(j["runs"][0]["termination"].is_string());
}

TEST(CliSolve, SameSeedSameJson) {
  PICKOPT_REQUIRE_DATA(tsp, "tsplib/eil51.tsp");
  const std::vector<std::string> args{"solve", "--instance", tsp, "--solver", "aco-pso", "--seed", "5", "--set", "aco_iterations=20", "--format", "json"};
  const auto a = run_pickopt(args), b = run_pickopt(args);
  ASSERT_EQ(a.exit_code, 0) << a.err;
  auto ja = nlohmann::json::parse(a.out), jb = nlohmann::json::parse(b.out);
  EXPECT_EQ(ja["runs"][0]["order"], jb["runs"][0]["order"]);
  EXPECT_EQ(ja["best_cost"], jb["best_cost"]);
}

TEST(CliSolve, BnbProvesTheOptimumAndWritesATourFile) {
  PICKOPT_REQUIRE_DATA(tsp, "tsplib/eil51.tsp");
  const auto tour = (std::filesystem::temp_directory_path() / "pickopt_eil51.tour").string();
  std::filesystem::remove(tour);
  const auto r = run_pickopt({"solve", "--instance", tsp, "--solver", "bnb", "--tour-out", tour, "--format", "json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["best_cost"].get<double>(), 426.0);  // optima.csv
  EXPECT_TRUE(j["proven_optimal"].get<bool>());
  const auto order = read_tsplib_tour(tour);
  EXPECT_EQ(order.size(), 51u);
  std::filesystem::remove(tour);
}

TEST(CliSolve, OpenPathWithStartAndEnd) {
  PICKOPT_REQUIRE_DATA(tsp, "tsplib/berlin52.tsp");
  const auto r = run_pickopt({"solve", "--instance", tsp, "--solver", "bnb", "--start", "1", "--end", "52", "--format", "json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["runs"][0]["order"].front(), 1);
  EXPECT_EQ(j["runs"][0]["order"].back(), 52);
  EXPECT_EQ(j["best_cost"].get<double>(), 7387.0);  // open_path_optima.csv: berlin52, start 1, end 52
  const auto f = run_pickopt({"solve", "--instance", tsp, "--solver", "bnb", "--start", "1", "--end", "free", "--format", "json"});
  ASSERT_EQ(f.exit_code, 0) << f.err;
  EXPECT_EQ(nlohmann::json::parse(f.out)["best_cost"].get<double>(), 7302.0);  // end = free
}

TEST(CliSolve, FruitCsvUsesFruitIds) {
  const auto csv = temp_file("fruits.csv", "id,x,y,z\nA,0,0,1\nB,1,0,1\nC,1,1,1\nD,0,1,1\n");
  const auto r = run_pickopt({"solve", "--fruits", csv, "--solver", "held-karp", "--start", "C", "--format", "json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["runs"][0]["order"][0], "C");
  EXPECT_NEAR(j["best_cost"].get<double>(), 4.0, 1e-12);
}

TEST(CliSolve, BadInputIsAClearErrorWithNonZeroExit) {
  PICKOPT_REQUIRE_DATA(tsp, "tsplib/berlin52.tsp");
  struct Case {
    std::vector<std::string> args;
    std::string message;
  };
  const auto no_dim = temp_file("nodim.tsp", "NAME : x\nTYPE : TSP\nEDGE_WEIGHT_TYPE : EUC_2D\nNODE_COORD_SECTION\n1 0 0\n2 1 1\nEOF\n");
  const auto nan_csv = temp_file("nan.csv", "id,x,y,z\n1,0,0,0\n2,nan,0,0\n3,1,1,0\n");
  const std::vector<Case> cases{
      {{"solve", "--instance", tsp, "--solver", "tabu"}, "unknown solver"},
      {{"solve", "--instance", tsp, "--solver", "sa", "--set", "alpha=1"}, "alpha"},
      {{"solve", "--instance", tsp, "--solver", "sa", "--set", "Ts=0.01"}, "Ts"},
      {{"solve", "--instance", tsp, "--solver", "sa", "--set", "M=0"}, "M"},
      {{"solve", "--instance", tsp, "--solver", "sa", "--set", "colour=red"}, "unknown option"},
      {{"solve", "--instance", tsp, "--solver", "sa", "--start", "53"}, "--start"},
      {{"solve", "--instance", tsp, "--solver", "sa", "--end", "sideways"}, "--end"},
      {{"solve", "--instance", no_dim, "--solver", "sa"}, "DIMENSION"},
      {{"solve", "--fruits", nan_csv, "--solver", "sa"}, ":3"},
      {{"solve", "--solver", "sa"}, "--instance"},
      {{"solve", "--instance", tsp, "--fruits", nan_csv, "--solver", "sa"}, "exactly one"},
      {{"solve", "--instance", "no_such_dir/x.tsp", "--solver", "sa"}, "x.tsp"},
  };
  for (const auto& c : cases) {
    const auto r = run_pickopt(c.args);
    EXPECT_NE(r.exit_code, 0) << c.message;
    EXPECT_THAT(r.err, HasSubstr(c.message));
    EXPECT_TRUE(r.out.empty()) << c.message;
  }
}

TEST(CliSolve, HeldKarpRefusesLargeProblemsAndNoTourFileIsLeft) {
  PICKOPT_REQUIRE_DATA(tsp, "tsplib/berlin52.tsp");
  const auto tour = (std::filesystem::temp_directory_path() / "pickopt_refused.tour").string();
  std::filesystem::remove(tour);
  const auto r = run_pickopt({"solve", "--instance", tsp, "--solver", "held-karp", "--tour-out", tour});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_THAT(r.err, HasSubstr("held-karp"));
  EXPECT_FALSE(std::filesystem::exists(tour));
}

TEST(CliSolvers, ListsSolversWithTheirOptions) {
  const auto r = run_pickopt({"solvers", "--format", "json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  bool sa = false;
  for (const auto& s : j["solvers"])
    if (s["name"] == "sa") {
      sa = true;
      bool alpha = false;
      for (const auto& o : s["options"]) alpha = alpha || (o["name"] == "alpha" && o["default"] == "0.99");
      EXPECT_TRUE(alpha);
    }
  EXPECT_TRUE(sa);
}

TEST(CliRun, DefaultExperimentComparesAgainstTheProvenOptimum) {
  const auto r = run_pickopt({});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("random traversal"));
  EXPECT_THAT(r.out, HasSubstr("SA (Zhang defaults)"));
  EXPECT_THAT(r.out, HasSubstr("proven optimum"));
  const auto j = run_pickopt({"run", "--format", "json"});
  ASSERT_EQ(j.exit_code, 0) << j.err;
  const auto rows = nlohmann::json::parse(j.out)["rows"];
  EXPECT_EQ(rows.size(), 10u + 10u + 1u + 1u);
  double optimum = 0, best_sa = 1e300, best_random = 1e300;
  for (const auto& row : rows) {
    if (row["entry"] == "proven optimum") {
      optimum = row["cost"].get<double>();
      EXPECT_TRUE(row["proven_optimal"].get<bool>());
    }
    if (row["solver"] == "sa") best_sa = std::min(best_sa, row["cost"].get<double>());
    if (row["solver"] == "random") best_random = std::min(best_random, row["cost"].get<double>());
  }
  EXPECT_NEAR(best_sa, optimum, 1e-9);   // the best of 10 SA runs is the proven optimum
  EXPECT_GT(best_random, 1.5 * optimum);  // random traversal is far from it
}

TEST(CliRun, DescriptorErrorsNameFileLineAndKey) {
  const auto d = temp_file("bad.yaml", "name: x\nproblem:\n  generate: {fruits: 5}\nentries:\n  - {solver: sa, runz: 3}\n");
  const auto r = run_pickopt({"run", d});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_THAT(r.err, HasSubstr(d + ":5"));
  EXPECT_THAT(r.err, HasSubstr("runz"));
  const auto o = temp_file("badopt.yaml", "name: x\nproblem:\n  generate: {fruits: 5}\nentries:\n  - solver: sa\n    set: {alpha: 2}\n");
  const auto ro = run_pickopt({"run", o});
  EXPECT_NE(ro.exit_code, 0);
  EXPECT_THAT(ro.err, HasSubstr(o + ":6"));
  EXPECT_THAT(ro.err, HasSubstr("alpha"));
}

}  // namespace
}  // namespace pickopt
