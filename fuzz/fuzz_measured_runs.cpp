// libFuzzer target: the measured-runs CSV of `pickopt energy fit` (pickopt::energy::parse_measured_runs,
// energy/src/energy_fit.cpp), then a fit of P0 and an offset to what it returns.
#include <cmath>

#include "fuzz_common.hpp"
#include "pickopt/energy/energy_fit.hpp"

namespace {
const std::vector<pickopt_fuzz::Known> kKnown = {};
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = pickopt_fuzz::as_text(data, size);
  pickopt_fuzz::expect_clean(
      [&] {
        const auto runs = pickopt::energy::parse_measured_runs(text, "fuzz-runs.csv");
        using pickopt_fuzz::require;
        require(!runs.empty(), "at least one run");
        for (const auto& r : runs) require(r.measured_wh > 0 && r.time_s > 0, "energy and time > 0");
        pickopt::energy::EnergyFitOptions o;
        o.terms = {"p0", "offset"};
        const auto f = pickopt::energy::fit_energy(runs, o, {"fuzz", 0, "terms"});
        for (const auto& c : f.coefficients) require(c.value >= 0 && std::isfinite(c.value), "coefficients >= 0 and finite");
      },
      kKnown);
  return 0;
}
