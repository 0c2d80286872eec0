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

}  // namespace
}  // namespace pickopt
