// libFuzzer target: the wear ledger reader (pickopt::energy::read_wear_ledger, energy/src/wear.cpp), then a forecast
// of the ledger it returns and a write -> read round trip. The reader takes a path: the input goes to a per-process
// file on /dev/shm.
#include <cmath>

#include "fuzz_common.hpp"
#include "pickopt/energy/wear.hpp"

namespace {
const std::vector<pickopt_fuzz::Known> kKnown = {};
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const pickopt_fuzz::InputFile file("wear.json");
  static const pickopt_fuzz::InputFile copy("wear-copy.json");
  const std::string& path = file.write(data, size);
  pickopt_fuzz::expect_clean(
      [&] {
        const auto l = pickopt::energy::read_wear_ledger(path);
        using pickopt_fuzz::require;
        require(!l.joints.empty(), "at least one joint");
        for (const auto& t : l.tasks) require(t.joints.size() == l.joints.size(), "every task has the ledger's joints");
        const auto f = pickopt::energy::forecast(l, 0.9);
        require(f.size() == l.joints.size(), "one forecast per joint");
        for (const auto& j : f) require(j.tasks_left >= 0 && !std::isnan(j.tasks_left), "tasks left >= 0");
        pickopt::energy::write_wear_ledger(copy.path(), l, {"fuzz", 0, "copy"});
        const auto back = pickopt::energy::read_wear_ledger(copy.path());
        require(back.tasks.size() == l.tasks.size() && back.fingerprint == l.fingerprint, "write -> read round trip");
      },
      kKnown);
  return 0;
}
