// libFuzzer target: fruit CSV reader (pickopt::parse_fruits_csv, core/src/fruits.cpp).
#include <set>

#include "fuzz_common.hpp"
#include "pickopt/core/fruits.hpp"

namespace {
const std::vector<pickopt_fuzz::Known> kKnown = {};
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = pickopt_fuzz::as_text(data, size);
  pickopt_fuzz::expect_clean(
      [&] {
        const std::vector<pickopt::Fruit> fruits = pickopt::parse_fruits_csv(text, "fuzz.csv");
        using pickopt_fuzz::require;
        require(!fruits.empty(), "at least one fruit");
        std::set<std::string> ids;
        for (const auto& f : fruits) {
          require(!f.id.empty() && ids.insert(f.id).second, "ids non-empty and unique");
          require(f.position_m.allFinite(), "positions finite");
          require(f.mass_g >= 0, "mass >= 0");
        }
        // The writer's output must read back exactly (fruits.hpp: "numbers written to round-trip exactly").
        bool with_mass = false;
        for (const auto& f : fruits) with_mass = with_mass || f.mass_g != 0;
        std::vector<pickopt::Fruit> again;
        try {
          again = pickopt::parse_fruits_csv(pickopt::format_fruits_csv(fruits, with_mass), "fuzz-roundtrip.csv");
        } catch (const pickopt::InputError& e) {
          pickopt_fuzz::finding("format_fruits_csv output refused by parse_fruits_csv", e.what());
        }
        require(again.size() == fruits.size(), "fruit CSV round trip keeps the rows");
        for (std::size_t i = 0; i < fruits.size(); ++i)
          require(again[i].id == fruits[i].id && again[i].position_m == fruits[i].position_m &&
                      again[i].mass_g == fruits[i].mass_g,
                  "fruit CSV round trip is exact");
      },
      kKnown);
  return 0;
}
