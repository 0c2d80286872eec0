// libFuzzer target: MoveIt pose_samples.json reader (pickopt::calibration::read_moveit_pose_samples,
// calibration/src/handeye_io.cpp). The reader takes a path: the input goes to a per-process file on /dev/shm.
#include <Eigen/Geometry>

#include "fuzz_common.hpp"
#include "pickopt/calibration/handeye_io.hpp"

namespace {
// Findings to step over with PICKOPT_FUZZ_SKIP_KNOWN=1 while a library fix is pending (none now; fuzz/README.md).
const std::vector<pickopt_fuzz::Known> kKnown = {};

void check_pose(const Eigen::Isometry3d& t) {
  using pickopt_fuzz::require;
  require(t.matrix().allFinite(), "pose finite");
  const Eigen::Matrix3d r = t.linear();
  require((r.transpose() * r - Eigen::Matrix3d::Identity()).norm() < 1e-6 && r.determinant() > 0, "pose rotation in SO(3)");
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const pickopt_fuzz::InputFile file("pose_samples.json");
  const std::string& path = file.write(data, size);
  pickopt_fuzz::expect_clean(
      [&] {
        for (const auto& p : pickopt::calibration::read_moveit_pose_samples(path)) {
          check_pose(p.flange_in_base);
          check_pose(p.marker_in_camera);
        }
      },
      kKnown);
  return 0;
}
