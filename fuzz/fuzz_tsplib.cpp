// libFuzzer target: TSPLIB .tsp reader (pickopt::parse_tsplib, core/src/tsplib.cpp).
#include <cmath>

#include "fuzz_common.hpp"
#include "pickopt/core/tsplib.hpp"

namespace {
const std::vector<pickopt_fuzz::Known> kKnown = {};
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = pickopt_fuzz::as_text(data, size);
  pickopt_fuzz::expect_clean(
      [&] {
        const pickopt::TsplibInstance inst = pickopt::parse_tsplib(text, "fuzz.tsp");
        using pickopt_fuzz::require;
        const std::size_t n = inst.dimension;
        require(n >= 1, "DIMENSION >= 1");
        require(inst.labels.size() == n, "one label per node");
        require(inst.cost != nullptr && inst.cost->size() == n, "cost model over DIMENSION nodes");
        require(inst.coords.empty() || inst.coords.size() == n, "coordinates empty or one per node");
        // Touch the distance function at the corners (GEO / ATT / CEIL_2D / EXPLICIT code paths).
        const std::size_t last = n - 1;
        require(inst.cost->cost(0, 0) == 0 && inst.cost->cost(last, last) == 0, "cost(i, i) = 0");
        const double a = inst.cost->cost(0, last), b = inst.cost->cost(last, 0);
        // Finite: huge coordinates once gave inf (EUC_2D, ATT, CEIL_2D) or NaN (GEO) distances (F5, fuzz/README.md).
        require(std::isfinite(a) && std::isfinite(b), "costs are finite");
        require(!(a < 0) && !(b < 0), "costs are not negative");
      },
      kKnown);
  return 0;
}
