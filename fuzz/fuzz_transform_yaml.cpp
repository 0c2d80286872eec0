// libFuzzer target: calibration file reader of `pickopt transform` (pickopt::calibration::static_transform_from_yaml,
// calibration/src/transform_file.cpp), plus the writer -> reader round trip on what it returns.
#include <cmath>

#include "fuzz_common.hpp"
#include "pickopt/calibration/transform_file.hpp"

namespace {
const std::vector<pickopt_fuzz::Known> kKnown = {};
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace cal = pickopt::calibration;
  using pickopt_fuzz::require;
  const std::string text = pickopt_fuzz::as_text(data, size);
  pickopt_fuzz::expect_clean(
      [&] {
        const cal::StaticTransform t = cal::static_transform_from_yaml(text, "fuzz-calibration.yaml");
        require(t.translation.allFinite() && t.rotation.coeffs().allFinite(), "transform finite");
        require(std::abs(t.rotation.norm() - 1.0) < 1e-9, "quaternion normalised");
        // static_transform_yaml() writes 17 significant digits "so reading it back is exact".
        // The `pickopt:` info block is written by calibrate from its own keys, not round-tripped here.
        cal::StaticTransform written = t;
        written.info.clear();
        cal::StaticTransform back;
        try {
          back = cal::static_transform_from_yaml(cal::static_transform_yaml(written), "fuzz-roundtrip.yaml");
        } catch (const pickopt::InputError& e) {
          pickopt_fuzz::finding("static_transform_yaml output refused by static_transform_from_yaml", e.what());
        }
        require(back.parent_frame == t.parent_frame && back.child_frame == t.child_frame,
                "frame names round-trip");  // control characters were once written raw (F2, fuzz/README.md)
        require(back.translation == t.translation, "translation round-trips exactly");
        require(back.affine.has_value() == t.affine.has_value(), "affine block round-trips");
      },
      kKnown);
  return 0;
}
