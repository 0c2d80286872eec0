// Issue 8 plausibility: mirrored point pairs (no rigid transform fits) are warned, like a 2x scale already is.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "point_pair_fixtures.hpp"

namespace pickopt::calibration {
namespace {

using ::testing::HasSubstr;

bool has_mirror_warning(const std::vector<std::string>& warnings) {
  for (const auto& w : warnings)
    if (w.find("mirrored") != std::string::npos) return true;
  return false;
}

TEST(PointPairPlausibility, MirroredPairsAreWarned) {
  SyntheticPairs s = test::synthetic(11, 0.002);
  PointPairs mirrored = s.pairs;
  mirrored.camera.row(1) *= -1;  // a flipped camera y axis: a left-handed frame
  const PointCalibration r = calibrate_points(mirrored, test::request("rigid-svd"));
  EXPECT_TRUE(has_mirror_warning(r.warnings));
  EXPECT_GT(r.rms_m, 0.05);  // the best rigid fit is far off: that is what the warning explains
  std::vector<std::string> w;
  EXPECT_TRUE(check_handedness(mirrored, w));
  EXPECT_THAT(w.at(0), HasSubstr("camera axis is probably flipped"));
}

TEST(PointPairPlausibility, GoodAndNoisyPairsAreNotWarned) {
  for (double noise : {0.0, 0.002, 0.01}) {
    SCOPED_TRACE(noise);
    const SyntheticPairs s = test::synthetic(12, noise, 2);
    std::vector<std::string> w;
    EXPECT_FALSE(check_handedness(s.pairs, w));
    EXPECT_FALSE(has_mirror_warning(calibrate_points(s.pairs, test::request("rigid-svd")).warnings));
  }
}

}  // namespace
}  // namespace pickopt::calibration
