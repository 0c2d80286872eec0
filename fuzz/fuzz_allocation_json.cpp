// libFuzzer target: the allocation JSON reader of `pickopt plot allocation` (pickopt::experiments::read_allocation_json,
// experiments/src/plot.cpp), then the figure's data. The reader takes a path: the input goes to a per-process file on
// /dev/shm.
#include "fuzz_common.hpp"
#include "pickopt/experiments/plot.hpp"

namespace {
const std::vector<pickopt_fuzz::Known> kKnown = {};
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const pickopt_fuzz::InputFile file("allocation.json");
  const std::string& path = file.write(data, size);
  pickopt_fuzz::expect_clean(
      [&] {
        const auto f = pickopt::experiments::read_allocation_json(path);
        using pickopt_fuzz::require;
        require(!f.arms.empty(), "at least one arm");
        for (const auto& a : f.arms)
          for (const auto r : a.order) require(r < f.fruit_xy.size(), "tour rows are fruit rows");
        for (const auto r : f.unreachable) require(r < f.fruit_xy.size(), "unreachable rows are fruit rows");
        const auto plot = pickopt::experiments::allocation_plot(f, {});
        require(plot.commands.find("plot ") != std::string::npos, "a gnuplot plot command");
      },
      kKnown);
  return 0;
}
