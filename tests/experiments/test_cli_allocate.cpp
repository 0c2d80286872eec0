// Issue 12, `pickopt allocate` on the idealised row: the JSON contract, every fruit once or unreachable, makespan
// proven and never worse than Zhang's greedy, and bad options as exit 2 naming the option.
#include <gmock/gmock.h>
#include <nlohmann/json.hpp>

#include <set>

#include "pickopt_test.hpp"

namespace pickopt {
namespace {

using ::testing::HasSubstr;
using nlohmann::json;
using test::run_pickopt;

class CliAllocate : public test::TempDirTest {
 protected:
  CliAllocate() : TempDirTest("pickopt_allocate") {}
  void SetUp() override {
    TempDirTest::SetUp();
    fruits_ = write("f.csv", "id,x,y,z\n1,-0.3,0.2,0.6\n2,0.2,-0.4,0.6\n3,0.5,0.1,0.6\n4,0.9,0.3,0.6\n5,1.4,-0.2,0.6\n6,1.1,-0.5,0.6\n"
                             "7,0.5,-0.3,0.6\n8,0.45,0.5,0.6\n9,3.0,0.0,0.6\n");
  }
  json allocate(const std::string& method) {
    const auto r = run_pickopt({"allocate", "--arms", "2", "--spacing", "1", "--reach-radius", "0.8", "--fruits", fruits_, "--method", method,
                                "--format", "json"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return r.exit_code == 0 ? json::parse(r.out) : json::object();
  }
  std::string fruits_;
};

TEST_F(CliAllocate, EveryMethodAllocatesEachFruitOnceAndMakespanIsProvenAndNoWorse) {
  double greedy = 0;
  for (const char* method : {"zhang-greedy", "balanced-fruit", "makespan"}) {
    const json j = allocate(method);
    ASSERT_EQ(j["method"], method);
    std::multiset<int> rows;
    double longest = 0;
    for (const auto& a : j["arms"]) {
      for (const auto& f : a["fruits"]) rows.insert(f.get<int>());
      EXPECT_EQ(a["fruits"].size(), a["order"].size());
      longest = std::max(longest, a["length"].get<double>());
    }
    EXPECT_EQ(rows, (std::multiset<int>{1, 2, 3, 4, 5, 6, 7, 8}));
    EXPECT_EQ(j["unreachable"], json::array({9}));
    EXPECT_DOUBLE_EQ(j["makespan"].get<double>(), longest);
    int counted = 0;
    for (const auto& r : j["regions"]) counted += r["fruits"].get<int>();
    EXPECT_EQ(counted, 8);
    if (std::string(method) == "zhang-greedy") greedy = j["makespan"].get<double>();
    if (std::string(method) == "makespan") {
      EXPECT_TRUE(j["proven_optimal"].get<bool>()) << j.dump();
      EXPECT_LE(j["makespan"].get<double>(), greedy + 1e-12);
    }
  }
}

TEST_F(CliAllocate, BadOptionsAreExit2NamingTheOption) {
  const auto zero = run_pickopt({"allocate", "--arms", "0", "--fruits", fruits_});
  EXPECT_EQ(zero.exit_code, 2);
  EXPECT_THAT(zero.err, HasSubstr("--arms"));
  const auto overlap = run_pickopt({"allocate", "--arms", "2", "--spacing", "0", "--fruits", fruits_});
  EXPECT_EQ(overlap.exit_code, 2);
  EXPECT_THAT(overlap.err, HasSubstr("--spacing"));
  const auto method = run_pickopt({"allocate", "--fruits", fruits_, "--method", "zhang"});
  EXPECT_EQ(method.exit_code, 2);
  EXPECT_THAT(method.err, HasSubstr("zhang-greedy"));
  const auto off = run_pickopt({"allocate", "--fruits", write("off.csv", "id,x,y,z\n1,0,0,0.6\n2,0.3,0,0.9\n")});
  EXPECT_EQ(off.exit_code, 2);
  EXPECT_THAT(off.err, HasSubstr("plane"));
}

TEST_F(CliAllocate, ALayoutFileWithTheTimeObjectiveTimesEveryArmAndKeepsTheContract) {
  const std::string layout = write("two.yaml", "plane_height_m: 0.6\nrobot: aubo_i5\napproach: vertical-up\npre_pick_offset_m: 0.1\n"
                                               "dwell_s: 1\nrow: {arms: 2, spacing_m: 1.0}\n");
  const auto r = run_pickopt({"allocate", "--layout", layout, "--fruits", fruits_, "--objective", "time", "--format", "json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["objective"], "time");
  EXPECT_EQ(j["reach"], "ik");
  EXPECT_TRUE(j["proven_optimal"].get<bool>()) << j.dump();
  double slowest = 0;
  std::size_t fruits = 0;
  for (const auto& a : j["arms"]) {
    EXPECT_NEAR(a["time_s"].get<double>(), a["cost"].get<double>(), 1e-9);
    EXPECT_GE(a["cost"].get<double>(), 1.0 * static_cast<double>(a["fruits"].size()));  // at least the dwell
    slowest = std::max(slowest, a["cost"].get<double>());
    fruits += a["fruits"].size();
  }
  EXPECT_DOUBLE_EQ(j["makespan"].get<double>(), slowest);
  EXPECT_EQ(fruits + j["unreachable"].size(), 9u);
  EXPECT_THAT(j["unreachable"], ::testing::Contains(9));  // 3 m out
  const auto circle = run_pickopt({"allocate", "--layout", write("c.yaml", "plane_height_m: 0.6\nrobot: aubo_i5\nreach: circle\nrow: {arms: 2, spacing_m: 1.0}\n"),
                                   "--fruits", fruits_, "--format", "json"});
  ASSERT_EQ(circle.exit_code, 0) << circle.err;
  EXPECT_EQ(json::parse(circle.out)["circle_fit"].size(), 2u);
}

TEST_F(CliAllocate, GeneratedFruitsLieInTheArmsDiscsAndFollowTheirSeed) {
  auto run = [](const char* seed) {
    const auto r = run_pickopt({"allocate", "--arms", "3", "--generate", "25", "--generate-seed", seed, "--method", "zhang-greedy", "--format", "json"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return r.exit_code == 0 ? json::parse(r.out) : json::object();
  };
  const json a = run("3"), b = run("3"), c = run("4");
  EXPECT_TRUE(a["unreachable"].empty());  // inside the union of the discs: every fruit reached
  EXPECT_EQ(a["fruit_xy_m"].size(), 25u);
  EXPECT_EQ(a["fruit_xy_m"], b["fruit_xy_m"]);
  EXPECT_NE(a["fruit_xy_m"], c["fruit_xy_m"]);
  // far-apart tiny discs: the rejection sampler gives up with a clear message instead of spinning
  const auto sparse = run_pickopt({"allocate", "--bases", "0,0 1000,0", "--generate", "5", "--generate-radius", "0.001"});
  EXPECT_EQ(sparse.exit_code, 3) << sparse.err;
  EXPECT_THAT(sparse.err, HasSubstr("cover too little"));
  const auto none = run_pickopt({"allocate", "--arms", "2"});
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_THAT(none.err, HasSubstr("--generate N"));
}

TEST_F(CliAllocate, ALayoutExcludesTheRowOptionsAndItsErrorsNameItsLines) {
  const std::string layout = write("two.yaml", "plane_height_m: 0.6\nrobot: aubo_i5\nrow: {arms: 2, spacing_m: 1.0}\n");
  const auto both = run_pickopt({"allocate", "--layout", layout, "--arms", "2", "--fruits", fruits_});
  EXPECT_EQ(both.exit_code, 2);
  EXPECT_THAT(both.err, HasSubstr("--layout excludes --arms"));
  const auto bad = run_pickopt({"allocate", "--layout", write("bad.yaml", "plane_height_m: 0.6\nrobot: aubo_i5\nrow: {arms: 2, spacing_m: 0.05}\n"),
                                "--fruits", fruits_});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.err, HasSubstr("bad.yaml:3"));
  EXPECT_THAT(bad.err, HasSubstr("overlap"));
  const auto row_time = run_pickopt({"allocate", "--arms", "2", "--fruits", fruits_, "--objective", "time"});
  EXPECT_EQ(row_time.exit_code, 2);
  EXPECT_THAT(row_time.err, HasSubstr("--objective"));
}

}  // namespace
}  // namespace pickopt
