// libFuzzer target: TSPLIB .tour reader (pickopt::parse_tsplib_tour, core/src/tsplib.cpp).
#include "fuzz_common.hpp"
#include "pickopt/core/tsplib.hpp"

namespace {
const std::vector<pickopt_fuzz::Known> kKnown = {};
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = pickopt_fuzz::as_text(data, size);
  pickopt_fuzz::expect_clean(
      [&] {
        const std::vector<int> order = pickopt::parse_tsplib_tour(text, "fuzz.tour");
        // tsplib.hpp: ids in range, none repeated, count = DIMENSION (or 1..n without DIMENSION): a permutation.
        std::vector<char> seen(order.size(), 0);
        for (const int v : order) {
          pickopt_fuzz::require(v >= 0 && static_cast<std::size_t>(v) < order.size(), "tour is a permutation of 0..n-1");
          pickopt_fuzz::require(seen[static_cast<std::size_t>(v)]++ == 0, "tour visits each node once");
        }
        if (!order.empty()) (void)pickopt::format_tsplib_tour("fuzz", order, 0.0);  // the writer accepts what the reader gives
      },
      kKnown);
  return 0;
}
