// libFuzzer target: pose CSV readers (calibration/src/handeye_io.cpp): one-row-per-pair files
// (read_csv_pose_pairs), two pose streams (read_csv_pose_streams, here the input as both streams), and the
// format detection by content of read_pose_pairs (a file without extension). Path-only readers: the input goes
// to per-process files on /dev/shm.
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
void check_pairs(const std::vector<pickopt::calibration::PosePair>& pairs) {
  for (const auto& p : pairs) {
    check_pose(p.flange_in_base);
    check_pose(p.marker_in_camera);
  }
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace cal = pickopt::calibration;
  static const pickopt_fuzz::InputFile csv("poses.csv");
  static const pickopt_fuzz::InputFile bare("poses");
  const std::string& path = csv.write(data, size);
  pickopt_fuzz::expect_clean([&] { check_pairs(cal::read_csv_pose_pairs(path)); }, kKnown);
  pickopt_fuzz::expect_clean([&] { check_pairs(cal::read_csv_pose_streams(path, path)); }, kKnown);
  const std::string& bare_path = bare.write(data, size);
  pickopt_fuzz::expect_clean([&] { check_pairs(cal::read_pose_pairs(bare_path)); }, kKnown);
  return 0;
}
