// Issue 8 plausibility: mirrored point pairs (no rigid transform fits) are warned, like a 2x scale already is.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <fstream>

#include "pickopt/calibration/handeye_io.hpp"
#include "pickopt/calibration/point_pairs.hpp"
#include "pickopt/calibration/transform_file.hpp"
#include "pickopt/core/errors.hpp"
#include "pickopt_test.hpp"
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

class HostileCalibrationFiles : public test::TempDirTest {
 protected:
  HostileCalibrationFiles() : TempDirTest("pickopt_hostile") {}
};

TEST_F(HostileCalibrationFiles, DeepJsonAndYamlAreInputErrorsNotCrashes) {
  // 53 000 levels in a 106 KB pose file crashed (SIGSEGV) in the JSON library while the message was built
  const std::string deep_json = write("deep.json", std::string(53'000, '[') + std::string(53'000, ']'));
  try {
    read_moveit_pose_samples(deep_json);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("nested too deeply"));
  }
  const std::string deep_yaml = write("deep.yml", "%YAML:1.0\nT1_0: " + std::string(20'000, '[') + "\n");
  EXPECT_THROW(read_opencv_pose_pairs(deep_yaml), InputError);
  const std::string wide = write("wide.json", "[[[[1,2,3,4],[1,2,3,4],[1,2,3,4],[0,0,0,1]], " + std::string(5000, '"') + "]]");
  EXPECT_THROW(read_moveit_pose_samples(wide), InputError);
  // a sample that is not a pair is described, never dumped (a deep value would recurse)
  const std::string odd = write("odd.json", "[[1, 2, 3]]");
  try {
    read_moveit_pose_samples(odd);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("an array of 3"));
  }
  // a directory is named as one, like every other reader
  EXPECT_THAT([&] {
    try {
      read_pose_pairs(dir_.string());
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  }(), HasSubstr("is a directory"));
}

TEST(TransformFile, FrameNamesWithControlCharactersAreRefused) {
  // found by the calibration-file fuzzer: a frame id "a\n" was written raw and read back differently
  StaticTransform tf;
  tf.parent_frame = "base_link";
  tf.child_frame = "a\n";
  EXPECT_THROW(static_transform_yaml(tf), InputError);
  tf.child_frame = "";
  EXPECT_THROW(static_transform_yaml(tf), InputError);
  tf.child_frame = "camera_color_optical_frame";
  const StaticTransform back = static_transform_from_yaml(static_transform_yaml(tf), "t.yaml");
  EXPECT_EQ(back.child_frame, tf.child_frame);
  EXPECT_THROW(static_transform_from_yaml("header: {frame_id: \"\"}\nchild_frame_id: \"a\\n\"\ntransform:\n  translation: "
                                          "{x: 0, y: 1, z: 0}\n  rotation: {x: 0, y: 0, z: 0, w: 1}\n", "t.yaml"),
               InputError);
}

TEST_F(HostileCalibrationFiles, PairCsvWithByteOrderMarkReads) {
  const SyntheticPairs s = test::synthetic(3, 0.0);
  std::string csv = "\xEF\xBB\xBF" "cx,cy,cz,bx,by,bz\n";
  for (Eigen::Index i = 0; i < s.pairs.camera.cols(); ++i)
    csv += fmt::format("{},{},{},{},{},{}\n", s.pairs.camera(0, i), s.pairs.camera(1, i), s.pairs.camera(2, i),
                       s.pairs.base(0, i), s.pairs.base(1, i), s.pairs.base(2, i));
  const PointPairs p = read_point_pairs(write("bom.csv", csv), LengthUnit::Metre);
  EXPECT_EQ(p.size(), s.pairs.size());
}

}  // namespace
}  // namespace pickopt::calibration
