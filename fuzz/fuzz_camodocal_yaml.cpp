// libFuzzer target: camodocal / OpenCV FileStorage YAML pose-pair reader (pickopt::calibration::read_opencv_pose_pairs)
// and the single-matrix reader read_opencv_transform (calibration/src/handeye_io.cpp). Path-only readers: the input
// goes to a per-process file on /dev/shm.
#include <Eigen/Geometry>

#include "fuzz_common.hpp"
#include "pickopt/calibration/handeye_io.hpp"

namespace {
const std::vector<pickopt_fuzz::Known> kKnown = {};

void check_pose(const Eigen::Isometry3d& t) {
  using pickopt_fuzz::require;
  require(t.matrix().allFinite(), "pose finite");
  const Eigen::Matrix3d r = t.linear();
  require((r.transpose() * r - Eigen::Matrix3d::Identity()).norm() < 1e-6 && r.determinant() > 0, "pose rotation in SO(3)");
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const pickopt_fuzz::InputFile file("TransformPairsInput.yml");
  const std::string& path = file.write(data, size);
  pickopt_fuzz::expect_clean(
      [&] {
        const auto pairs = pickopt::calibration::read_opencv_pose_pairs(path);
        pickopt_fuzz::require(!pairs.empty(), "at least one pair");
        for (const auto& p : pairs) {
          check_pose(p.flange_in_base);
          check_pose(p.marker_in_camera);
        }
      },
      kKnown);
  pickopt_fuzz::expect_clean([&] { check_pose(pickopt::calibration::read_opencv_transform(path, "T1_0")); }, kKnown);
  return 0;
}
