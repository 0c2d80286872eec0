// Issue 8: descriptor values that were accepted silently or failed with exit 4 are clear InputErrors at the
// descriptor's file and line; errors raised by lower layers for a descriptor value point at the descriptor.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "pickopt/core/errors.hpp"
#include "pickopt/experiments/descriptor.hpp"
#include "pickopt/experiments/runner.hpp"
#include "pickopt_test.hpp"

namespace pickopt::experiments {
namespace {

using ::testing::HasSubstr;

const char* const kHead = "name: t\nproblem:\n  generate: {fruits: 6, seed: 3}\n";

struct BadDescriptor {
  std::string text;
  int line;                 // expected line in the message (0 = not checked)
  std::string key;          // expected key
  std::string problem;      // substring of the message
};

TEST(DescriptorHardening, EveryBadValueIsAClearErrorAtItsLine) {
  const std::string entries = "entries:\n  - {solver: nearest}\n";
  const std::vector<BadDescriptor> cases = {
      {std::string(kHead) + "entries:\n  - {solver: nearest, bound: maybe}\n", 5, "entries[0].bound", "not a boolean"},
      {std::string(kHead) + "budget: {max_time_s: -3}\n" + entries, 4, "budget.max_time_s", "out of range"},
      {std::string(kHead) + "budget: {max_time_s: nan}\n" + entries, 4, "budget.max_time_s", "not finite"},
      {std::string(kHead) + "name: again\n" + entries, 4, "name", "key given twice"},
      {std::string(kHead) + "seed: {a: 1}\n" + entries, 4, "seed", "got a mapping"},
      {std::string(kHead) + "seed: 18446744073709551616\n" + entries, 4, "seed", "out of range"},
      {std::string(kHead) + "seed: -5\n" + entries, 4, "seed", "negative"},
      {std::string(kHead) + "entries:\n  - {solver: nearest, runs: 99999999999999999999}\n", 5, "entries[0].runs", "out of range"},
      {std::string(kHead) + "entries:\n  - {solver: nearest, runs: 1000000000}\n", 5, "entries[0].runs", "out of range"},
      {std::string(kHead) + "entries:\n  - {solver: nearest, set: {starts: [1]}}\n", 5, "entries[0].set.starts", "got a list"},
      {std::string(kHead) + "entries:\n  - {solver: nearst}\n", 5, "entries[0].solver", "unknown solver"},
      {std::string(kHead) + "entries:\n  - {solver: nearest, sett: {}}\n", 5, "entries[0].sett", "did you mean 'set'"},
      {"name: t\nproblem:\n  generate: {fruits: 6}\n  objective: 4d\n" + entries, 4, "problem.objective", "unknown objective"},
      {"name: t\nproblem:\n  generate: {fruits: 6}\n  objective: time\n" + entries, 4, "problem.objective", "distance-2d|distance-3d"},
      {"name: t\nproblem:\n  instance: a.tsp\n  objective: distance-3d\n" + entries, 4, "problem.objective", "does not apply to the source 'instance'"},
      {"name: t\nproblem:\n  generate: {fruits: 6}\n  end: 99\n" + entries, 4, "problem.end", "no node with this id"},
      {"name: t\nproblem:\n  generate: {fruits: 6}\n  start: 0\n" + entries, 4, "problem.start", "no node with this id"},
      {"name: t\nproblem:\n  generate: {fruits: 6}\n  fruits: f.csv\n" + entries, 3, "problem.generate.fruits",
       "exactly one problem source"},
      {"name: t\nproblem:\n  generate: {fruits: 2000000}\n" + entries, 3, "problem.generate.fruits", "out of range"},
      {"name: t\nproblem:\n  generate: {fruits: 100000000000}\n" + entries, 3, "problem.generate.fruits", "out of range"},
      {"name: t\nproblem:\n  generate: {fruits: 6, radius_m: 0}\n" + entries, 3, "problem.generate.radius_m", "out of range"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.text);
    try {
      const auto plan = make_plan(parse_descriptor(c.text, "study.yaml"));
      std::vector<std::size_t> all(plan.runs.size());
      for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
      const ProblemSet problems(plan, all);  // lower-layer checks (start/end against the nodes) run when problems are built
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.where().file, "study.yaml") << e.what();
      if (c.line) {
        EXPECT_EQ(e.where().line, c.line) << e.what();
      }
      EXPECT_EQ(e.where().key, c.key) << e.what();
      EXPECT_THAT(e.what(), HasSubstr(c.problem));
      EXPECT_THAT(e.what(), ::testing::Not(HasSubstr("command line")));
    }
  }
}

TEST(DescriptorHardening, ValidValuesStillParse) {
  const auto d = parse_descriptor(std::string(kHead) + "seed: 18446744073709551615\nbudget: {max_time_s: 0.5}\n"
                                  "entries:\n  - {solver: nearest, bound: true, runs: 10000}\n", "ok.yaml");
  ASSERT_EQ(d.entries.size(), 1u);
  EXPECT_TRUE(d.entries[0].run.bound);
  EXPECT_EQ(d.entries[0].run.runs, kMaxRuns);
  EXPECT_EQ(d.entries[0].run.seed, std::numeric_limits<std::uint64_t>::max());
  EXPECT_DOUBLE_EQ(d.entries[0].run.budget.max_time_s, 0.5);
}

}  // namespace
}  // namespace pickopt::experiments
