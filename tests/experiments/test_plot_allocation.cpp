// Issue 12, `pickopt plot allocation`: the figure's data are the allocation's own numbers (each arm's closed tour from
// its home through its order, the bases with their reach radius, the unreachable fruits) and a bad file is an
// InputError naming its key.
#include <gmock/gmock.h>

#include <fstream>
#include <sstream>

#include "pickopt/experiments/allocate.hpp"
#include "pickopt/experiments/plot.hpp"
#include "pickopt_test.hpp"

namespace pickopt::experiments {
namespace {

using ::testing::HasSubstr;

class PlotAllocation : public test::TempDirTest {
 protected:
  PlotAllocation() : TempDirTest("pickopt_plot_allocation") {}
};

/// The data blocks (separated by two blank lines) as rows of numbers.
std::vector<std::vector<std::vector<double>>> blocks(const std::string& data) {
  std::vector<std::vector<std::vector<double>>> out(1);
  std::istringstream in(data);
  std::string line;
  int blank = 0;
  while (std::getline(in, line)) {
    if (line.empty()) {
      if (++blank == 2) out.emplace_back();
      continue;
    }
    blank = 0;
    if (line[0] == '#') continue;
    std::istringstream ls(line);
    std::vector<double> row;
    double v;
    while (ls >> v) row.push_back(v);
    out.back().push_back(row);
  }
  return out;
}

TEST_F(PlotAllocation, TheDataAreEachArmsClosedTourTheBasesAndTheUnreachableFruits) {
  AllocateRequest q;
  q.row.arms = 2;
  q.fruits = {{"a", {0.2, 0.1, 0.6}, 0}, {"b", {0.5, -0.3, 0.6}, 0}, {"c", {1.2, 0.4, 0.6}, 0}, {"d", {0.9, 0.0, 0.6}, 0}, {"e", {4, 0, 0.6}, 0}};
  q.fruits_source = "f.csv";
  const AllocateOutcome o = run_allocate(q);
  const std::string path = write("a.json", allocate_json(o).dump());
  const AllocationFigure fig = read_allocation_json(path);
  ASSERT_EQ(fig.arms.size(), 2u);
  const Plot plot = allocation_plot(fig, {});
  const auto b = blocks(plot.data);
  ASSERT_EQ(b.size(), 4u);  // two tours, the bases, the unreachable fruits
  for (std::size_t a = 0; a < 2; ++a) {
    ASSERT_EQ(b[a].size(), o.result.arms[a].order.size() + 2);
    EXPECT_EQ(b[a].front(), b[a].back());  // closed at the home
    EXPECT_NEAR(b[a].front()[0], o.problem.arms[a].home.x(), 1e-12);
    double length = 0;
    for (std::size_t k = 1; k < b[a].size(); ++k) length += std::hypot(b[a][k][0] - b[a][k - 1][0], b[a][k][1] - b[a][k - 1][1]);
    EXPECT_NEAR(length, o.result.arms[a].length_m, 1e-9);
    EXPECT_NEAR(b[2][a][2], 0.8, 1e-12);  // the reach disc
  }
  ASSERT_EQ(b[3].size(), 1u);
  EXPECT_EQ(b[3][0][2], 5);  // row 5, 4 m out
  EXPECT_THAT(plot.commands, HasSubstr("with circles"));
}

TEST_F(PlotAllocation, ABadFileNamesItsKey) {
  auto err = [&](const std::string& text) { return test::input_error([&] { read_allocation_json(write("bad.json", text)); }); };
  auto e = err(R"({"method": "m", "makespan": 1, "fruit_xy_m": [[0, 0]], "arms": [{"base_xy_m": [0, 0], "home_xy_m": [0, 0], "cost": 1, "order": [2]}]})");
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->where().key, "arms[0].order[0]");
  EXPECT_EQ(e->allowed(), "1 to 1");
  e = err(R"({"method": "m", "makespan": 1, "arms": []})");
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->where().key, "fruit_xy_m");
  e = err("[1, 2]");
  ASSERT_TRUE(e.has_value());
  EXPECT_THAT(e->what(), HasSubstr("not a JSON object"));
}

}  // namespace
}  // namespace pickopt::experiments
