// libFuzzer target: camera intrinsics YAML reader (pickopt::calibration::intrinsics_from_yaml, calibration/src/camera.cpp),
// plus one project/deproject round of the camera it returns.
#include "fuzz_common.hpp"
#include "pickopt/calibration/camera.hpp"

namespace {
const std::vector<pickopt_fuzz::Known> kKnown = {};
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace cal = pickopt::calibration;
  const std::string text = pickopt_fuzz::as_text(data, size);
  pickopt_fuzz::expect_clean(
      [&] {
        const cal::CameraIntrinsics k = cal::intrinsics_from_yaml(text, "fuzz-intrinsics.yaml");
        cal::validate_intrinsics(k, "fuzz-intrinsics.yaml");  // what the reader returns passes its own check
        const Eigen::Vector2d centre(k.cx, k.cy);
        (void)cal::deproject(k, centre, 1.0);  // InfeasibleError allowed (pixel beyond the distortion fold)
        (void)cal::project(k, Eigen::Vector3d(0.01, -0.02, 1.0));
      },
      kKnown);
  return 0;
}
