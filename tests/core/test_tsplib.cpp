// TSPLIB reader: every shared instance, distances against formulas re-derived here and hand/published
// values, EXPLICIT matrix formats, malformed files with their lines, .tour round trips.
#include <gmock/gmock.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>

#include "pickopt/core/errors.hpp"
#include "pickopt/core/sequencing.hpp"
#include "pickopt/core/tsplib.hpp"
#include "pickopt_test.hpp"

namespace pickopt {
namespace {

using ::testing::HasSubstr;

// Independent re-statements of TSPLIB95 section 2 (integer arithmetic as in the C reference code).
int ref_euc(double x1, double y1, double x2, double y2) {
  const double d = std::sqrt((x1 - x2) * (x1 - x2) + (y1 - y2) * (y1 - y2));
  return static_cast<int>(d + 0.5);
}
int ref_att(double x1, double y1, double x2, double y2) {
  const double r = std::sqrt(((x1 - x2) * (x1 - x2) + (y1 - y2) * (y1 - y2)) / 10.0);
  const int t = static_cast<int>(r + 0.5);
  return t < r ? t + 1 : t;
}

InputError input_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected InputError, got: " << e.what();
    return InputError({}, "", "wrong exception");
  }
  ADD_FAILURE() << "expected InputError, nothing thrown";
  return InputError({}, "", "nothing thrown");
}

InputError tsp_error(const std::string& text) {
  return input_error([&] { parse_tsplib(text, "bad.tsp"); });
}

std::string temp_path(const std::string& name) {
  return (std::filesystem::path(::testing::TempDir()) / ("pickopt_tsplib_" + name)).string();
}

void write_file(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

/// Node coordinates straight from the file, for the independent sums below.
std::vector<std::pair<double, double>> raw_coords(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::vector<std::pair<double, double>> c;
  bool in_section = false;
  while (std::getline(in, line)) {
    std::istringstream is(line);
    std::string first;
    if (!(is >> first)) continue;
    if (first == "NODE_COORD_SECTION") {
      in_section = true;
    } else if (first == "EOF") {
      break;
    } else if (in_section) {
      double x = 0, y = 0;
      is >> x >> y;
      c.emplace_back(x, y);
    }
  }
  return c;
}

struct Optimum {
  std::string type;
  std::size_t n = 0;
  double optimum = 0;
};

std::map<std::string, Optimum> read_optima(const std::string& path) {
  std::map<std::string, Optimum> out;  // header name,type,n,optimum
  for (const auto& row : test::csv_rows(path)) {
    const auto& name = row.at("name");
    if (!name.empty()) out[name] = {row.at("type"), std::stoul(row.at("n")), std::stod(row.at("optimum"))};
  }
  return out;
}

/// Exact closed-tour optimum by Held-Karp dynamic programming (small n only), to check published optima.
double held_karp_closed(const SequencingProblem& p) {
  const int n = static_cast<int>(p.n);
  const std::size_t full = std::size_t{1} << (n - 1);
  std::vector<double> dp(full * static_cast<std::size_t>(n), INFINITY);
  for (int j = 1; j < n; ++j) dp[(std::size_t{1} << (j - 1)) * static_cast<std::size_t>(n) + static_cast<std::size_t>(j)] = p.c(0, j);
  for (std::size_t s = 1; s < full; ++s)
    for (int j = 1; j < n; ++j) {
      const double v = dp[s * static_cast<std::size_t>(n) + static_cast<std::size_t>(j)];
      if (((s >> (j - 1)) & 1) == 0 || v == INFINITY) continue;
      for (int k = 1; k < n; ++k) {
        if ((s >> (k - 1)) & 1) continue;
        double& w = dp[(s | std::size_t{1} << (k - 1)) * static_cast<std::size_t>(n) + static_cast<std::size_t>(k)];
        w = std::min(w, v + p.c(j, k));
      }
    }
  double best = INFINITY;
  for (int j = 1; j < n; ++j) best = std::min(best, dp[(full - 1) * static_cast<std::size_t>(n) + static_cast<std::size_t>(j)] + p.c(j, 0));
  return best;
}

std::vector<int> zero_based(const std::vector<int>& one_based) {
  std::vector<int> v;
  for (int id : one_based) v.push_back(id - 1);
  return v;
}

// ------------------------------------------------------------------ shared instances

TEST(TsplibShared, EveryInstanceParsesWithItsDimensionAndType) {
  PICKOPT_REQUIRE_DATA(optima_csv, "tsplib/optima.csv");
  const auto optima = read_optima(optima_csv);
  ASSERT_EQ(optima.size(), 16u);
  for (const auto& [name, opt] : optima) {
    SCOPED_TRACE(name);
    PICKOPT_REQUIRE_DATA(path, "tsplib/" + name + ".tsp");
    const TsplibInstance inst = read_tsplib(path);
    EXPECT_EQ(inst.name, name);
    EXPECT_EQ(inst.type, "TSP");
    EXPECT_EQ(inst.edge_weight_type, opt.type);
    EXPECT_EQ(inst.dimension, opt.n);
    EXPECT_EQ(inst.coords.size(), opt.n);
    ASSERT_TRUE(inst.cost);
    EXPECT_EQ(inst.cost->size(), opt.n);
    EXPECT_EQ(inst.cost->kind(), "tsplib:" + opt.type);
    ASSERT_EQ(inst.labels.size(), opt.n);
    EXPECT_EQ(inst.labels.front(), "1");
    EXPECT_EQ(inst.labels.back(), std::to_string(opt.n));
    // Coordinates are the file's, node by node.
    const auto raw = raw_coords(path);
    ASSERT_EQ(raw.size(), opt.n);
    for (std::size_t k = 0; k < opt.n; ++k) {
      EXPECT_EQ(inst.coords[k].x(), raw[k].first);
      EXPECT_EQ(inst.coords[k].y(), raw[k].second);
    }
  }
}

TEST(TsplibShared, IdentityTourEqualsIndependentSumOnEveryInstance) {
  PICKOPT_REQUIRE_DATA(optima_csv, "tsplib/optima.csv");
  for (const auto& [name, opt] : read_optima(optima_csv)) {
    if (opt.n > 300) continue;  // the dense matrix of the large ones adds nothing here
    SCOPED_TRACE(name);
    PICKOPT_REQUIRE_DATA(path, "tsplib/" + name + ".tsp");
    const auto raw = raw_coords(path);
    const TsplibInstance inst = read_tsplib(path);
    const SequencingProblem p = make_problem(inst.cost, inst.name);
    EXPECT_TRUE(p.symmetric);
    EXPECT_TRUE(p.integral);
    double sum = 0;
    std::vector<int> identity;
    for (std::size_t k = 0; k < raw.size(); ++k) {
      const auto& a = raw[k];
      const auto& b = raw[(k + 1) % raw.size()];
      sum += opt.type == "ATT" ? ref_att(a.first, a.second, b.first, b.second) : ref_euc(a.first, a.second, b.first, b.second);
      identity.push_back(static_cast<int>(k));
    }
    EXPECT_EQ(route_cost(p, identity), sum);
    // No tour is shorter than the proven optimum.
    EXPECT_GE(route_cost(p, identity), opt.optimum);
  }
}

TEST(TsplibShared, IdentityTourLengthsComputedOutsideThisCode) {
  // Values computed separately (Python, TSPLIB95 formulas) from the shared files.
  const std::map<std::string, double> identity = {{"att48", 49840}, {"berlin52", 22205}, {"eil51", 1308}, {"a280", 2808}};
  for (const auto& [name, length] : identity) {
    SCOPED_TRACE(name);
    PICKOPT_REQUIRE_DATA(path, "tsplib/" + name + ".tsp");
    const TsplibInstance inst = read_tsplib(path);
    std::vector<int> order(inst.dimension);
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = static_cast<int>(k);
    EXPECT_EQ(inst.cost->sequence_cost(order, true), length);
  }
}

TEST(TsplibShared, HandComputedPairs) {
  PICKOPT_REQUIRE_DATA(att48, "tsplib/att48.tsp");
  PICKOPT_REQUIRE_DATA(eil51, "tsplib/eil51.tsp");
  PICKOPT_REQUIRE_DATA(berlin52, "tsplib/berlin52.tsp");
  // att48 1 (6734, 1453) - 2 (2233, 10): r = sqrt((4501^2 + 1443^2) / 10) = sqrt(2234125) = 1494.70, nint 1495 > r.
  EXPECT_EQ(read_tsplib(att48).cost->cost(0, 1), 1495);
  // The plain Euclidean rounding would give sqrt(22341250) = 4726.65 -> 4727: ATT really is pseudo-Euclidean.
  EXPECT_EQ(ref_euc(6734, 1453, 2233, 10), 4727);
  // eil51 1 (37, 52) - 2 (49, 49): sqrt(144 + 9) = 12.37 -> 12.
  EXPECT_EQ(read_tsplib(eil51).cost->cost(0, 1), 12);
  // berlin52 1 (565, 575) - 2 (25, 185): sqrt(540^2 + 390^2) = 666.11 -> 666; 1 - 3 (345, 750): sqrt(220^2 + 175^2) = 281.11 -> 281.
  const TsplibInstance b = read_tsplib(berlin52);
  EXPECT_EQ(b.cost->cost(0, 1), 666);
  EXPECT_EQ(b.cost->cost(0, 2), 281);
  EXPECT_EQ(b.cost->cost(2, 0), 281);
  EXPECT_EQ(b.cost->cost(4, 4), 0);
}

TEST(TsplibShared, PublishedOptimalToursHaveThePublishedLength) {
  PICKOPT_REQUIRE_DATA(att48, "tsplib/att48.tsp");
  PICKOPT_REQUIRE_DATA(berlin52, "tsplib/berlin52.tsp");
  // TSPLIB's att48.opt.tour and berlin52.opt.tour (optima 10628 and 7542 in optima.csv).
  const std::vector<int> att48_opt = {1,  8,  38, 31, 44, 18, 7,  28, 6,  37, 19, 27, 17, 43, 30, 36,
                                      46, 33, 20, 47, 21, 32, 39, 48, 5,  42, 24, 10, 45, 35, 4,  26,
                                      2,  29, 34, 41, 16, 22, 3,  23, 14, 25, 13, 11, 12, 15, 40, 9};
  const std::vector<int> berlin52_opt = {1,  49, 32, 45, 19, 41, 8,  9,  10, 43, 33, 51, 11, 52, 14, 13, 47, 26,
                                         27, 28, 12, 25, 4,  6,  15, 5,  24, 48, 38, 37, 40, 39, 36, 35, 34, 44,
                                         46, 16, 29, 50, 20, 23, 30, 2,  7,  42, 21, 17, 3,  18, 31, 22};
  const TsplibInstance a = read_tsplib(att48);
  const SequencingProblem pa = make_problem(a.cost, a.name);
  EXPECT_EQ(route_violation(pa, zero_based(att48_opt)), "");
  EXPECT_EQ(route_cost(pa, zero_based(att48_opt)), 10628);
  const TsplibInstance b = read_tsplib(berlin52);
  const SequencingProblem pb = make_problem(b.cost, b.name);
  EXPECT_EQ(route_violation(pb, zero_based(berlin52_opt)), "");
  EXPECT_EQ(route_cost(pb, zero_based(berlin52_opt)), 7542);
}

TEST(TsplibShared, FileWithoutEofAndWithLeadingSpacesParses) {
  PICKOPT_REQUIRE_DATA(pr1002, "tsplib/pr1002.tsp");  // ends without EOF
  PICKOPT_REQUIRE_DATA(rat783, "tsplib/rat783.tsp");  // node lines start with a space
  EXPECT_EQ(read_tsplib(pr1002).coords.back(), Eigen::Vector2d(14550, 11650));
  EXPECT_EQ(read_tsplib(rat783).coords.front(), Eigen::Vector2d(13, 6));
}

// ------------------------------------------------------------------ distance functions and synthetic files

TEST(TsplibDistances, RoundingRules) {
  const Eigen::Vector2d o(0, 0);
  EXPECT_EQ(tsplib_euc_2d(o, {3, 4}), 5);
  EXPECT_EQ(tsplib_euc_2d(o, {1, 1}), 1);        // 1.414 -> 1
  EXPECT_EQ(tsplib_euc_2d(o, {1.5, 1.5}), 2);    // 2.121 -> 2
  EXPECT_EQ(tsplib_euc_2d(o, {0, 2.5}), 3);      // (int)(2.5 + 0.5): halves round up
  EXPECT_EQ(tsplib_ceil_2d(o, {3, 4}), 5);       // exact stays
  EXPECT_EQ(tsplib_ceil_2d(o, {3, 4.1}), 6);     // 5.08 -> 6
  EXPECT_EQ(tsplib_ceil_2d(o, {1, 1}), 2);
  EXPECT_EQ(tsplib_att(o, {10, 0}), 4);          // r = sqrt(10) = 3.16, nint 3 < r -> 4
  EXPECT_EQ(tsplib_att(o, {30, 40}), 16);        // r = sqrt(250) = 15.81, nint 16 >= r -> 16
  EXPECT_EQ(tsplib_att(o, {30, 10}), 10);       // r = sqrt(1000 / 10) = 10 exactly
}

TEST(TsplibDistances, GeoHandComputed) {
  // Along a meridian: 0.30 is 0 deg 30 min = 0.5 deg; 6378.388 * 0.5 * 3.141593 / 180 = 55.66 -> (int)(55.66 + 1) = 56.
  EXPECT_EQ(tsplib_geo({0, 0}, {0.30, 0}), 56);
  // Along the equator, one degree of longitude: 111.32 -> 112.
  EXPECT_EQ(tsplib_geo({0, 1.0}, {0, 2.0}), 112);
  // 12.55 is 12 deg 55 min (deg = (int) x, not nint): 12.9167 deg -> 1437.93 -> 1438 (nint would give 12.25 deg, 1364).
  EXPECT_EQ(tsplib_geo({0, 0}, {12.55, 0}), 1438);
  // Negative coordinates truncate towards zero: -12.55 and 12.55 are 2 * 12.9167 deg apart: 2875.87 -> 2876.
  EXPECT_EQ(tsplib_geo({-12.55, 0}, {12.55, 0}), 2876);
  // Identical points: TSPLIB's formula gives 1 (acos(1) = 0, + 1.0).
  EXPECT_EQ(tsplib_geo({16.47, 96.10}, {16.47, 96.10}), 1);
}

TEST(TsplibDistances, GeoTwoNodeFile) {
  const TsplibInstance inst = parse_tsplib(
      "NAME: two\nTYPE: TSP\nDIMENSION: 2\nEDGE_WEIGHT_TYPE: GEO\nNODE_COORD_SECTION\n1 0.0 1.0\n2 0.0 2.0\nEOF\n", "two.tsp");
  EXPECT_EQ(inst.edge_weight_type, "GEO");
  EXPECT_EQ(inst.cost->kind(), "tsplib:GEO");
  EXPECT_EQ(inst.cost->cost(0, 1), 112);
  EXPECT_EQ(inst.cost->cost(1, 0), 112);
  EXPECT_EQ(inst.cost->cost(0, 0), 0);  // a node to itself costs nothing (the formula's 1 is not a travel cost)
}

TEST(TsplibDistances, Burma14GeoMatchesPublishedMatrixRowAndOptimum) {
  // TSPLIB burma14 (GEO): its published first matrix row and its optimum 3323, checked by exact DP here.
  const std::string text =
      "NAME: burma14\nTYPE: TSP\nCOMMENT: 14-Staedte in Burma (Zaw Win)\nDIMENSION: 14\nEDGE_WEIGHT_TYPE: GEO\n"
      "EDGE_WEIGHT_FORMAT: FUNCTION \nDISPLAY_DATA_TYPE: COORD_DISPLAY\nNODE_COORD_SECTION\n"
      "   1  16.47       96.10\n   2  16.47       94.44\n   3  20.09       92.54\n   4  22.39       93.37\n"
      "   5  25.23       97.24\n   6  22.00       96.05\n   7  20.47       97.02\n   8  17.20       96.29\n"
      "   9  16.30       97.38\n  10  14.05       98.12\n  11  16.53       97.38\n  12  21.52       95.59\n"
      "  13  19.41       97.13\n  14  20.09       94.55\nEOF\n";
  const TsplibInstance inst = parse_tsplib(text, "burma14.tsp");
  const std::vector<double> row1 = {0, 153, 510, 706, 966, 581, 455, 70, 160, 372, 157, 567, 342, 398};
  for (std::size_t j = 0; j < row1.size(); ++j) EXPECT_EQ(inst.cost->cost(0, j), row1[j]) << "j = " << j;
  const SequencingProblem p = make_problem(inst.cost, inst.name);
  EXPECT_TRUE(p.symmetric);
  EXPECT_EQ(held_karp_closed(p), 3323);
  std::vector<int> identity(14);
  for (int k = 0; k < 14; ++k) identity[static_cast<std::size_t>(k)] = k;
  EXPECT_EQ(route_cost(p, identity), 4562);  // computed separately from the same formulas
}

TEST(TsplibDistances, Ceil2dFile) {
  const TsplibInstance inst = parse_tsplib(
      "NAME : c\nTYPE : TSP\nDIMENSION : 3\nEDGE_WEIGHT_TYPE : CEIL_2D\nNODE_COORD_SECTION\n1 0 0\n2 3 4.1\n3 3 4\nEOF\n",
      "c.tsp");
  EXPECT_EQ(inst.cost->kind(), "tsplib:CEIL_2D");
  EXPECT_EQ(inst.cost->cost(0, 1), 6);
  EXPECT_EQ(inst.cost->cost(0, 2), 5);
  EXPECT_EQ(inst.cost->cost(1, 2), 1);  // 0.1 -> 1
}

TEST(TsplibDistances, MakeTsplibCostRejectsOtherTypes) {
  const auto cost = make_tsplib_cost("att", {{0, 0}, {10, 0}});
  EXPECT_EQ(cost->cost(0, 1), 4);
  const InputError e = input_error([] { make_tsplib_cost("EUC_3D", {}); });
  EXPECT_EQ(e.where().key, "EDGE_WEIGHT_TYPE");
  EXPECT_THAT(e.allowed(), HasSubstr("CEIL_2D"));
}

// ------------------------------------------------------------------ header forms and EXPLICIT formats

TEST(TsplibParse, HeaderFormsCrLfBlankLinesAndComments) {
  const TsplibInstance inst = parse_tsplib(
      "NAME:tiny\r\nCOMMENT : first\r\nCOMMENT: second : with colon\r\nTYPE :TSP\r\n\r\n  DIMENSION  :  3  \r\n"
      "EDGE_WEIGHT_TYPE: EUC_2D\r\nNODE_COORD_TYPE : TWOD_COORDS\r\nNODE_COORD_SECTION\r\n3 6 8\r\n\r\n1 0 0\r\n2 +3.0e0 4\r\n",
      "tiny.tsp");
  EXPECT_EQ(inst.name, "tiny");
  EXPECT_EQ(inst.comment, "first\nsecond : with colon");
  EXPECT_EQ(inst.dimension, 3u);
  EXPECT_EQ(inst.coords[2], Eigen::Vector2d(6, 8));  // ids may come in any order
  EXPECT_EQ(inst.cost->cost(0, 1), 5);
  EXPECT_EQ(inst.cost->cost(0, 2), 10);
  EXPECT_EQ(inst.cost->cost(1, 2), 5);
}

TEST(TsplibParse, MissingTypeMeansTsp) {
  const TsplibInstance inst =
      parse_tsplib("DIMENSION: 2\nEDGE_WEIGHT_TYPE: EUC_2D\nNODE_COORD_SECTION\n1 0 0\n2 1 0\n", "t.tsp");
  EXPECT_EQ(inst.type, "TSP");
  EXPECT_EQ(inst.name, "");
}

// The same symmetric 4-node matrix d = [0 1 2 3; 1 0 4 5; 2 4 0 6; 3 5 6 0] in every format, numbers wrapped anyhow.
std::string explicit_file(const std::string& format, const std::string& weights, const std::string& type = "TSP") {
  return "NAME: m4\nTYPE: " + type + "\nDIMENSION: 4\nEDGE_WEIGHT_TYPE: EXPLICIT\nEDGE_WEIGHT_FORMAT: " + format +
         "\nEDGE_WEIGHT_SECTION\n" + weights + "EOF\n";
}

TEST(TsplibParse, AllExplicitFormatsGiveTheSameMatrix) {
  const std::map<std::string, std::string> files = {
      {"FULL_MATRIX", " 0 1 2 3\n 1 0 4 5\n 2 4 0 6\n 3 5 6 0\n"},
      {"UPPER_ROW", "1 2 3 4\n5\n\n6\n"},
      {"LOWER_ROW", "1\n2 4\n3 5 6\n"},
      {"UPPER_DIAG_ROW", "0 1 2 3 0 4 5 0 6 0\n"},
      {"LOWER_DIAG_ROW", "0\n1 0\n2 4 0\n3 5 6 0\n"},
      {"UPPER_COL", "1\n2 4\n3 5 6\n"},              // column j of the upper triangle = row j of the lower
      {"LOWER_COL", "1 2 3\n4 5\n6\n"},
      {"UPPER_DIAG_COL", "0 1 0 2 4 0 3 5 6 0\n"},
      {"LOWER_DIAG_COL", "0 1 2 3\n0 4 5\n0 6\n0\n"},
  };
  const double expected[4][4] = {{0, 1, 2, 3}, {1, 0, 4, 5}, {2, 4, 0, 6}, {3, 5, 6, 0}};
  for (const auto& [format, weights] : files) {
    SCOPED_TRACE(format);
    const TsplibInstance inst = parse_tsplib(explicit_file(format, weights), "m4.tsp");
    EXPECT_EQ(inst.edge_weight_type, "EXPLICIT");
    EXPECT_EQ(inst.edge_weight_format, format);
    EXPECT_EQ(inst.cost->kind(), "tsplib:EXPLICIT");
    EXPECT_TRUE(inst.coords.empty());
    for (std::size_t i = 0; i < 4; ++i)
      for (std::size_t j = 0; j < 4; ++j) EXPECT_EQ(inst.cost->cost(i, j), expected[i][j]) << i << "," << j;
  }
}

TEST(TsplibParse, DiagonalIgnoredAndDisplayDataKept) {
  const TsplibInstance inst = parse_tsplib(
      "NAME: d\nTYPE: TSP\nDIMENSION: 2\nEDGE_WEIGHT_TYPE: EXPLICIT\nEDGE_WEIGHT_FORMAT: FULL_MATRIX\n"
      "DISPLAY_DATA_TYPE: TWOD_DISPLAY\nEDGE_WEIGHT_SECTION\n9999 7\n7 9999\nDISPLAY_DATA_SECTION\n1 1.5 2.5\n2 3 4\nEOF\n",
      "d.tsp");
  EXPECT_EQ(inst.cost->cost(0, 0), 0);
  EXPECT_EQ(inst.cost->cost(0, 1), 7);
  ASSERT_EQ(inst.coords.size(), 2u);
  EXPECT_EQ(inst.coords[0], Eigen::Vector2d(1.5, 2.5));
}

TEST(TsplibParse, AtspFullMatrixIsAsymmetric) {
  const TsplibInstance inst = parse_tsplib(explicit_file("FULL_MATRIX", "0 1 2 3\n10 0 4 5\n20 40 0 6\n30 50 60 0\n", "ATSP"),
                                           "a.tsp");
  EXPECT_EQ(inst.type, "ATSP");
  EXPECT_EQ(inst.cost->cost(0, 1), 1);
  EXPECT_EQ(inst.cost->cost(1, 0), 10);
  const SequencingProblem p = make_problem(inst.cost, inst.name);
  EXPECT_FALSE(p.symmetric);
  EXPECT_TRUE(p.integral);
  EXPECT_EQ(route_cost(p, {0, 1, 2, 3}), 1 + 4 + 6 + 30);
  EXPECT_EQ(route_cost(p, {0, 3, 2, 1}), 3 + 60 + 40 + 10);
}

TEST(TsplibParse, TspWithAsymmetricMatrixIsRefused) {
  const InputError e = tsp_error(explicit_file("FULL_MATRIX", "0 1 2 3\n10 0 4 5\n2 4 0 6\n3 5 6 0\n"));
  EXPECT_EQ(e.where().key, "TYPE");
  EXPECT_EQ(e.where().line, 2);
  EXPECT_THAT(e.what(), HasSubstr("d(1,2) = 1 but d(2,1) = 10"));
  EXPECT_THAT(e.allowed(), HasSubstr("ATSP"));
}

// ------------------------------------------------------------------ malformed .tsp

const std::string kHead = "NAME: x\nTYPE: TSP\nDIMENSION: 3\nEDGE_WEIGHT_TYPE: EUC_2D\n";  // lines 1-4

TEST(TsplibErrors, MissingDimension) {
  InputError e = tsp_error("NAME: x\nTYPE: TSP\nEDGE_WEIGHT_TYPE: EUC_2D\nNODE_COORD_SECTION\n1 0 0\nEOF\n");
  EXPECT_EQ(e.where().file, "bad.tsp");
  EXPECT_EQ(e.where().line, 4);
  EXPECT_EQ(e.where().key, "DIMENSION");
  EXPECT_THAT(e.what(), HasSubstr("missing DIMENSION"));
  e = tsp_error("NAME: x\nTYPE: TSP\nEDGE_WEIGHT_TYPE: EUC_2D\n");
  EXPECT_EQ(e.where().line, 3);
  EXPECT_EQ(e.where().key, "DIMENSION");
}

TEST(TsplibErrors, FewerCoordinatesThanDimension) {
  InputError e = tsp_error(kHead + "NODE_COORD_SECTION\n1 0 0\n2 1 1\nEOF\n");
  EXPECT_EQ(e.where().line, 8);
  EXPECT_EQ(e.where().key, "NODE_COORD_SECTION");
  EXPECT_THAT(e.what(), HasSubstr("fewer coordinates than DIMENSION"));
  EXPECT_THAT(e.what(), HasSubstr("2 of 3"));
  e = tsp_error(kHead + "NODE_COORD_SECTION\n1 0 0\n");  // file ends
  EXPECT_EQ(e.where().line, 6);
  EXPECT_THAT(e.what(), HasSubstr("end of file after 1 of 3"));
  e = tsp_error(kHead + "EOF\n");  // no section at all
  EXPECT_EQ(e.where().key, "NODE_COORD_SECTION");
  EXPECT_THAT(e.what(), HasSubstr("fewer coordinates"));
}

TEST(TsplibErrors, UnknownEdgeWeightTypeListsTheSupportedOnes) {
  const InputError e = tsp_error("NAME: x\nDIMENSION: 3\nEDGE_WEIGHT_TYPE : EUC_3D\nNODE_COORD_SECTION\n");
  EXPECT_EQ(e.where().line, 3);
  EXPECT_EQ(e.where().key, "EDGE_WEIGHT_TYPE");
  EXPECT_EQ(e.value(), "EUC_3D");
  EXPECT_EQ(e.allowed(), "EUC_2D, CEIL_2D, ATT, GEO, EXPLICIT");
}

TEST(TsplibErrors, UnknownEdgeWeightFormat) {
  const InputError e = tsp_error(explicit_file("DIAGONAL_ONLY", "1 2 3\n"));
  EXPECT_EQ(e.where().line, 5);
  EXPECT_EQ(e.where().key, "EDGE_WEIGHT_FORMAT");
  EXPECT_THAT(e.allowed(), HasSubstr("UPPER_DIAG_ROW"));
}

TEST(TsplibErrors, NonNumericCoordinate) {
  const InputError e = tsp_error(kHead + "NODE_COORD_SECTION\n1 0 0\n2 1,5 2\n3 1 1\n");
  EXPECT_EQ(e.where().line, 7);
  EXPECT_EQ(e.where().key, "NODE_COORD_SECTION");
  EXPECT_EQ(e.value(), "1,5");
  EXPECT_THAT(e.what(), HasSubstr("x coordinate of node 2"));
  EXPECT_EQ(tsp_error(kHead + "NODE_COORD_SECTION\n1 0 nan\n").value(), "nan");
}

TEST(TsplibErrors, NodeIdsOutOfRangeDuplicatedOrNotIntegers) {
  InputError e = tsp_error(kHead + "NODE_COORD_SECTION\n1 0 0\n4 1 1\n3 1 1\n");
  EXPECT_EQ(e.where().line, 7);
  EXPECT_THAT(e.what(), HasSubstr("node id out of range"));
  EXPECT_EQ(e.allowed(), "1..3");
  e = tsp_error(kHead + "NODE_COORD_SECTION\n1 0 0\n2 1 1\n1 5 5\n");
  EXPECT_EQ(e.where().line, 8);
  EXPECT_THAT(e.what(), HasSubstr("duplicate node id (first on line 6)"));
  e = tsp_error(kHead + "NODE_COORD_SECTION\n1 0 0\n2.5 1 1\n");
  EXPECT_THAT(e.what(), HasSubstr("node id is not an integer"));
  e = tsp_error(kHead + "NODE_COORD_SECTION\n1 0 0\n2 1\n");
  EXPECT_THAT(e.what(), HasSubstr("expected 3 fields"));
}

TEST(TsplibErrors, MoreNodesThanDimension) {
  const InputError e = tsp_error(kHead + "NODE_COORD_SECTION\n1 0 0\n2 1 1\n3 2 2\n4 3 3\nEOF\n");
  EXPECT_EQ(e.where().line, 9);
  EXPECT_THAT(e.what(), HasSubstr("number outside a data section"));
}

TEST(TsplibErrors, HeaderKeywordProblems) {
  InputError e = tsp_error("NAME: x\nDIMENSON: 3\n");
  EXPECT_EQ(e.where().line, 2);
  EXPECT_THAT(e.what(), HasSubstr("unknown keyword"));
  EXPECT_THAT(e.allowed(), HasSubstr("DIMENSION"));
  e = tsp_error("NAME: x\nDIMENSION: 3\nDIMENSION: 4\n");
  EXPECT_EQ(e.where().line, 3);
  EXPECT_THAT(e.what(), HasSubstr("repeated (first on line 2)"));
  e = tsp_error("DIMENSION: three\n");
  EXPECT_EQ(e.where().key, "DIMENSION");
  EXPECT_EQ(e.value(), "three");
  EXPECT_THAT(tsp_error("DIMENSION: 0\n").what(), HasSubstr("positive integer"));
  e = tsp_error("TYPE: CVRP\n");
  EXPECT_EQ(e.allowed(), "TSP, ATSP");
  e = tsp_error("DIMENSION 3\n");
  EXPECT_THAT(e.what(), HasSubstr("expected `DIMENSION : value`"));
  e = tsp_error(kHead + "FIXED_EDGES_SECTION\n1 2\n-1\n");
  EXPECT_EQ(e.where().line, 5);
  EXPECT_THAT(e.what(), HasSubstr("unsupported section"));
  e = tsp_error("NAME: x\nDIMENSION: 3\nNODE_COORD_SECTION\n1 0 0\n2 0 0\n3 0 0\n");
  EXPECT_EQ(e.where().key, "EDGE_WEIGHT_TYPE");
  EXPECT_THAT(e.what(), HasSubstr("missing EDGE_WEIGHT_TYPE"));
  e = tsp_error("NAME: x\nDIMENSION: 3\nNODE_COORD_TYPE: THREED_COORDS\n");
  EXPECT_EQ(e.where().key, "NODE_COORD_TYPE");
  e = tsp_error("NAME: x\n: 3\n");
  EXPECT_EQ(e.where().line, 2);
  EXPECT_THAT(e.what(), HasSubstr("line without a keyword"));
}

TEST(TsplibErrors, EdgeWeightSectionProblems) {
  InputError e = tsp_error(explicit_file("UPPER_ROW", "1 2 3\n4 5\n"));  // 5 of 6 numbers
  EXPECT_EQ(e.where().line, 9);
  EXPECT_EQ(e.where().key, "EDGE_WEIGHT_SECTION");
  EXPECT_THAT(e.what(), HasSubstr("too few edge weights"));
  EXPECT_THAT(e.allowed(), HasSubstr("6 numbers for UPPER_ROW"));
  e = tsp_error(explicit_file("UPPER_ROW", "1 2 3\n4 5 6 7\n"));
  EXPECT_EQ(e.where().line, 8);
  EXPECT_EQ(e.value(), "7");
  EXPECT_THAT(e.what(), HasSubstr("more edge weights"));
  e = tsp_error(explicit_file("UPPER_ROW", "1 2 3\n4 x 6\n"));
  EXPECT_EQ(e.where().line, 8);
  EXPECT_EQ(e.value(), "x");
  e = tsp_error(explicit_file("UPPER_ROW", "1 2 -3\n4 5 6\n"));
  EXPECT_THAT(e.what(), HasSubstr("negative edge weight"));
  e = tsp_error("NAME: m\nDIMENSION: 2\nEDGE_WEIGHT_TYPE: EXPLICIT\nEDGE_WEIGHT_SECTION\n1\nEOF\n");
  EXPECT_EQ(e.where().key, "EDGE_WEIGHT_FORMAT");
  EXPECT_EQ(e.where().line, 4);
  e = tsp_error("NAME: m\nDIMENSION: 2\nEDGE_WEIGHT_TYPE: EXPLICIT\nEDGE_WEIGHT_FORMAT: UPPER_ROW\nEOF\n");
  EXPECT_THAT(e.what(), HasSubstr("without EDGE_WEIGHT_SECTION"));
  e = tsp_error("NAME: m\nDIMENSION: 2\nEDGE_WEIGHT_TYPE: EUC_2D\nEDGE_WEIGHT_FORMAT: UPPER_ROW\nEDGE_WEIGHT_SECTION\n1\n");
  EXPECT_EQ(e.where().key, "EDGE_WEIGHT_TYPE");
  EXPECT_EQ(e.where().line, 5);
}

TEST(TsplibErrors, MissingEmptyOrDirectoryFile) {
  InputError e = input_error([] { read_tsplib("no_such_dir/dir/none.tsp"); });
  EXPECT_EQ(e.where().file, "no_such_dir/dir/none.tsp");
  EXPECT_THAT(e.what(), HasSubstr("cannot open"));
  const std::string empty = temp_path("empty.tsp");
  write_file(empty, "  \n\n");
  e = input_error([&] { read_tsplib(empty); });
  EXPECT_EQ(e.where().file, empty);
  EXPECT_THAT(e.what(), HasSubstr("empty file"));
  e = input_error([] { read_tsplib(::testing::TempDir()); });
  EXPECT_THAT(e.what(), HasSubstr("is a directory"));
}

// ------------------------------------------------------------------ .tour files

TEST(TsplibTour, FormatIsTsplibTourText) {
  EXPECT_EQ(format_tsplib_tour("t3", {2, 0, 1}, 12),
            "NAME : t3\nCOMMENT : Length = 12\nTYPE : TOUR\nDIMENSION : 3\nTOUR_SECTION\n3\n1\n2\n-1\nEOF\n");
  EXPECT_THAT(format_tsplib_tour("x", {0}, 0.1), HasSubstr("Length = 0.1\n"));
  EXPECT_THROW(format_tsplib_tour("x", {0, 0}, 0), std::invalid_argument);
  EXPECT_THROW(format_tsplib_tour("x", {0, 2}, 0), std::invalid_argument);
}

TEST(TsplibTour, RoundTripThroughAFile) {
  const std::vector<int> order = {4, 2, 0, 1, 3, 5};
  const std::string path = temp_path("rt.tour");
  write_file(path, format_tsplib_tour("rt", order, 42));
  EXPECT_EQ(read_tsplib_tour(path), order);
}

TEST(TsplibTour, OptimalTourOfBerlin52RoundTrips) {
  PICKOPT_REQUIRE_DATA(berlin52, "tsplib/berlin52.tsp");
  const TsplibInstance inst = read_tsplib(berlin52);
  const std::vector<int> tour = zero_based({1,  49, 32, 45, 19, 41, 8,  9,  10, 43, 33, 51, 11, 52, 14, 13, 47, 26,
                                           27, 28, 12, 25, 4,  6,  15, 5,  24, 48, 38, 37, 40, 39, 36, 35, 34, 44,
                                           46, 16, 29, 50, 20, 23, 30, 2,  7,  42, 21, 17, 3,  18, 31, 22});
  const std::vector<int> back = parse_tsplib_tour(format_tsplib_tour(inst.name, tour, 7542), "berlin52.opt.tour");
  EXPECT_EQ(back, tour);
  EXPECT_EQ(inst.cost->sequence_cost(back, true), 7542);
}

TEST(TsplibTour, ReaderToleratesSeveralIdsPerLineAndAFinalExtraMinusOne) {
  EXPECT_EQ(parse_tsplib_tour("NAME: a\nTYPE: TOUR\nDIMENSION: 4\nTOUR_SECTION\n1 3\n2 4 -1\n-1\nEOF\n", "a.tour"),
            (std::vector<int>{0, 2, 1, 3}));
  EXPECT_EQ(parse_tsplib_tour("TOUR_SECTION\r\n2\r\n1\r\n-1\r\n", "b.tour"), (std::vector<int>{1, 0}));  // no DIMENSION
}

InputError tour_error(const std::string& text) {
  return input_error([&] { parse_tsplib_tour(text, "bad.tour"); });
}

TEST(TsplibTour, Errors) {
  InputError e = tour_error("NAME: a\nTYPE: TSP\nDIMENSION: 2\nTOUR_SECTION\n1\n2\n-1\n");
  EXPECT_EQ(e.where().line, 2);
  EXPECT_EQ(e.allowed(), "TYPE : TOUR");
  e = tour_error("TYPE: TOUR\nDIMENSION: 3\nTOUR_SECTION\n1\n2\n3\nEOF\n");
  EXPECT_EQ(e.where().line, 7);
  EXPECT_THAT(e.what(), HasSubstr("not terminated by -1"));
  e = tour_error("TYPE: TOUR\nDIMENSION: 3\nTOUR_SECTION\n1\n2\n2\n-1\n");
  EXPECT_EQ(e.where().line, 6);
  EXPECT_THAT(e.what(), HasSubstr("visited twice (first on line 5)"));
  e = tour_error("TYPE: TOUR\nDIMENSION: 3\nTOUR_SECTION\n1\n4\n2\n-1\n");
  EXPECT_EQ(e.where().line, 5);
  EXPECT_EQ(e.allowed(), "1..3");
  e = tour_error("TYPE: TOUR\nDIMENSION: 3\nTOUR_SECTION\n1\n2\n-1\n");
  EXPECT_EQ(e.where().key, "DIMENSION");
  EXPECT_THAT(e.what(), HasSubstr("differs from DIMENSION"));
  e = tour_error("TYPE: TOUR\nDIMENSION: 2\nTOUR_SECTION\n1\nb\n-1\n");
  EXPECT_THAT(e.what(), HasSubstr("not terminated by -1"));
  e = tour_error("TYPE: TOUR\nDIMENSION: 2\nTOUR_SECTION\n1 2.0\n-1\n");
  EXPECT_THAT(e.what(), HasSubstr("not an integer"));
  e = tour_error("TYPE: TOUR\nDIMENSION: 2\n");
  EXPECT_THAT(e.what(), HasSubstr("missing TOUR_SECTION"));
  e = tour_error("TOUR_SECTION\n1\n3\n-1\n");
  EXPECT_THAT(e.what(), HasSubstr("ids are not 1..n"));
  e = tour_error("TYPE: TOUR\nDIMENSION: 2\nTOUR_SECTION\n1 2 -1 2 1 -1\n");
  EXPECT_THAT(e.what(), HasSubstr("one tour per file"));
  EXPECT_THAT(tour_error("").what(), HasSubstr("empty file"));
  EXPECT_THAT(tour_error(":\n").what(), HasSubstr("line without a keyword"));
  e = input_error([] { read_tsplib_tour("no_such_dir/t.tour"); });
  EXPECT_THAT(e.what(), HasSubstr("cannot open"));
}

}  // namespace
}  // namespace pickopt
