// libFuzzer target: experiment descriptor reader (pickopt::experiments::parse_descriptor,
// experiments/src/descriptor.cpp), which also validates every entry's solver options through the solver registry.
// Parsing only: nothing is solved and no referenced file is opened.
#include "fuzz_common.hpp"
#include "pickopt/experiments/descriptor.hpp"

namespace {
const std::vector<pickopt_fuzz::Known> kKnown = {};
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = pickopt_fuzz::as_text(data, size);
  pickopt_fuzz::expect_clean(
      [&] {
        const auto d = pickopt::experiments::parse_descriptor(text, "fuzz-descriptor.yaml", "/nonexistent-base");
        using pickopt_fuzz::require;
        require(!d.entries.empty(), "at least one entry");
        for (const auto& e : d.entries) require(e.run.runs >= 1, "runs >= 1");
      },
      kKnown);
  return 0;
}
