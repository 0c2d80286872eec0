// libFuzzer target: the plan JSON readers of `pickopt plot joints` (pickopt::experiments::read_plan_json,
// experiments/src/plot.cpp) and of `pickopt wear --add` (read_plan_wear, experiments/src/plan.cpp). The reader takes a path: the input goes to a per-process file on /dev/shm.
#include <cmath>

#include "fuzz_common.hpp"
#include "pickopt/experiments/plan.hpp"
#include "pickopt/experiments/plot.hpp"

namespace {
const std::vector<pickopt_fuzz::Known> kKnown = {};
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const pickopt_fuzz::InputFile file("plan.json");
  const std::string& path = file.write(data, size);
  pickopt_fuzz::expect_clean(
      [&] {
        const auto p = pickopt::experiments::read_plan_json(path);
        using pickopt_fuzz::require;
        require(p.fruit_ids.size() == p.waypoints_deg.size(), "one waypoint list per fruit");
        for (const auto& f : p.waypoints_deg)
          for (const auto& w : f) {
            require(!w.empty(), "a waypoint has joint angles");
            for (double a : w) require(std::isfinite(a), "finite angles");
          }
        const auto plot = pickopt::experiments::joints_plot(p, {});
        require(plot.commands.find("plot ") != std::string::npos, "a gnuplot plot command");
      },
      kKnown);
  pickopt_fuzz::expect_clean(
      [&] {
        const auto w = pickopt::experiments::read_plan_wear(path);  // pickopt wear --add
        pickopt_fuzz::require(!w.task.joints.empty() && w.task.task_time_s >= 0, "a wear block with joints");
      },
      kKnown);
  return 0;
}
