// Readers of hand–eye pose pairs: MoveIt JSON, camodocal OpenCV YAML, CSV; and their error messages.
#include <gtest/gtest.h>

#include <filesystem>
#include <fmt/format.h>

#include "pickopt/calibration/handeye.hpp"
#include "pickopt/calibration/handeye_io.hpp"
#include "pickopt/calibration/handeye_synthetic.hpp"
#include "pickopt_test.hpp"

namespace pc = pickopt::calibration;
namespace fs = std::filesystem;

namespace {

/// A file in a fresh temporary directory, removed with the fixture.
class TempFiles : public pickopt::test::TempDirTest {
 protected:
  TempFiles() : TempDirTest("pickopt_handeye") {}
};

std::string matrix_json(const Eigen::Isometry3d& t) {
  const Eigen::Matrix4d m = t.matrix();
  std::string s = "[";
  for (int r = 0; r < 4; ++r)
    s += fmt::format("{}[{:.17g}, {:.17g}, {:.17g}, {:.17g}]", r ? ", " : "", m(r, 0), m(r, 1), m(r, 2), m(r, 3));
  return s + "]";
}

std::string moveit_json(const std::vector<pc::PosePair>& pairs) {
  std::string s = "[\n";
  for (std::size_t i = 0; i < pairs.size(); ++i)
    s += fmt::format("  [{}, {}]{}\n", matrix_json(pairs[i].flange_in_base), matrix_json(pairs[i].marker_in_camera),
                     i + 1 < pairs.size() ? "," : "");
  return s + "]\n";
}

std::string opencv_matrix(const std::string& key, const Eigen::Isometry3d& t) {
  const Eigen::Matrix4d m = t.matrix();
  std::string s = key + ": !!opencv-matrix\n   rows: 4\n   cols: 4\n   dt: d\n   data: [ ";
  for (int k = 0; k < 16; ++k) s += fmt::format("{:.17e}{}", m(k / 4, k % 4), k < 15 ? (k % 4 == 3 ? ",\n       " : ", ") : " ]\n");
  return s;
}

std::string opencv_yaml(const std::vector<pc::PosePair>& pairs) {
  std::string s = "%YAML:1.0\nframeCount: " + std::to_string(pairs.size()) + "\n";
  for (std::size_t i = 0; i < pairs.size(); ++i)
    s += opencv_matrix("T1_" + std::to_string(i), pairs[i].flange_in_base) +
         opencv_matrix("T2_" + std::to_string(i), pairs[i].marker_in_camera);
  return s;
}

std::string pose_cells(const Eigen::Isometry3d& t, bool flip_quaternion = false) {
  Eigen::Quaterniond q(t.linear());
  if (flip_quaternion) q.coeffs() = -q.coeffs();
  return fmt::format("{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g}", t.translation().x(), t.translation().y(),
                     t.translation().z(), q.x(), q.y(), q.z(), q.w());
}

std::vector<pc::PosePair> synthetic(std::size_t n = 12) {
  pc::SyntheticHandEyeSpec spec;
  spec.X.linear() = Eigen::AngleAxisd(2.2, Eigen::Vector3d(1, -1, 2).normalized()).toRotationMatrix();
  spec.X.translation() = Eigen::Vector3d(1.0, 0.2, 0.9);
  spec.Z.translation() = Eigen::Vector3d(0.0, 0.05, 0.02);
  spec.pairs = n;
  pickopt::Rng rng(17, 0);
  return pc::make_synthetic_pose_pairs(spec, rng);
}

void expect_same_pairs(const std::vector<pc::PosePair>& a, const std::vector<pc::PosePair>& b, double tol) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_TRUE(pickopt::test::poses_near(a[i].flange_in_base, b[i].flange_in_base, tol)) << i;
    EXPECT_TRUE(pickopt::test::poses_near(a[i].marker_in_camera, b[i].marker_in_camera, tol)) << i;
  }
}

/// The InputError thrown by f, or fail.
template <class F>
pickopt::InputError input_error(F&& f) {
  try {
    f();
  } catch (const pickopt::InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError thrown";
  return pickopt::InputError({}, "", "none");
}

}  // namespace

using HandEyeIo = TempFiles;

TEST_F(HandEyeIo, MoveItJsonRoundTrip) {
  const auto pairs = synthetic();
  const auto path = write("pose_samples.json", moveit_json(pairs));
  EXPECT_EQ(pc::detect_pose_file_format(path), pc::PoseFileFormat::MoveItJson);
  expect_same_pairs(pc::read_pose_pairs(path), pairs, 1e-12);
  // A flat array of 16 per matrix is accepted too.
  const Eigen::Matrix4d a = pairs[0].flange_in_base.matrix(), b = pairs[0].marker_in_camera.matrix();
  std::string flat = "[[[";
  for (int k = 0; k < 16; ++k) flat += fmt::format("{:.17g}{}", a(k / 4, k % 4), k < 15 ? "," : "],[");
  for (int k = 0; k < 16; ++k) flat += fmt::format("{:.17g}{}", b(k / 4, k % 4), k < 15 ? "," : "]]]");
  const auto one = pc::read_moveit_pose_samples(write("flat.json", flat));
  expect_same_pairs(one, {pairs[0]}, 1e-12);
}

TEST_F(HandEyeIo, MoveItJsonErrorsNameTheLine) {
  const auto pairs = synthetic(3);
  std::string text = moveit_json(pairs);
  // Malformed: a missing comma in the second sample (line 3).
  std::string broken = text;
  const auto pos = broken.find("], [", broken.find('\n', broken.find('\n') + 1));
  broken.replace(pos, 4, "] [");
  auto e = input_error([&] { pc::read_moveit_pose_samples(write("broken.json", broken)); });
  EXPECT_EQ(e.where().line, 3) << e.what();
  EXPECT_NE(std::string(e.what()).find("malformed JSON"), std::string::npos);
  // Not a rotation in sample 2 (line 4): scale the first row of the rotation.
  auto bad = pairs;
  bad[2].flange_in_base.matrix()(0, 0) *= 1.1;
  e = input_error([&] { pc::read_moveit_pose_samples(write("scaled.json", moveit_json(bad))); });
  EXPECT_EQ(e.where().line, 4) << e.what();
  EXPECT_NE(std::string(e.what()).find("not a rotation"), std::string::npos) << e.what();
  EXPECT_NE(e.where().key.find("sample 2 eef_wrt_world"), std::string::npos) << e.what();
  // A reflection (det -1) is refused too.
  bad = pairs;
  bad[1].marker_in_camera.matrix().row(0) *= -1.0;
  e = input_error([&] { pc::read_moveit_pose_samples(write("mirror.json", moveit_json(bad))); });
  EXPECT_NE(std::string(e.what()).find("det"), std::string::npos) << e.what();
  // Wrong shapes.
  e = input_error([&] { pc::read_moveit_pose_samples(write("shape.json", "[\n [[1,2,3]]\n]")); });
  EXPECT_EQ(e.where().line, 2) << e.what();
  e = input_error([&] { pc::read_moveit_pose_samples(write("object.json", "{\"a\": 1}")); });
  EXPECT_NE(std::string(e.what()).find("not an array"), std::string::npos) << e.what();
  e = input_error([&] { pc::read_moveit_pose_samples(write("row.json", "[[[[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,1,1]],"
                                                                         "[[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]]]")); });
  EXPECT_NE(std::string(e.what()).find("last row"), std::string::npos) << e.what();
}

TEST_F(HandEyeIo, MissingFile) {
  const auto e = input_error([&] { pc::read_pose_pairs((dir_ / "nope.json").string()); });
  EXPECT_NE(std::string(e.what()).find("not found"), std::string::npos) << e.what();
  EXPECT_EQ(e.where().file, (dir_ / "nope.json").string());
}

TEST_F(HandEyeIo, OpenCvYamlRoundTrip) {
  const auto pairs = synthetic();
  const auto path = write("pairs.yml", opencv_yaml(pairs));
  EXPECT_EQ(pc::detect_pose_file_format(path), pc::PoseFileFormat::OpenCvYaml);
  expect_same_pairs(pc::read_pose_pairs(path), pairs, 1e-12);
  // Content detection without an extension.
  const auto bare = write("pairs_noext", opencv_yaml(pairs));
  EXPECT_EQ(pc::detect_pose_file_format(bare), pc::PoseFileFormat::OpenCvYaml);
  const auto single = write("calib.yml", "%YAML:1.0\n---\n" + opencv_matrix("ArmTipToMarkerTagTransform", pairs[3].marker_in_camera));
  EXPECT_TRUE(pickopt::test::poses_near(pc::read_opencv_transform(single, "ArmTipToMarkerTagTransform"), pairs[3].marker_in_camera, 1e-12));
  EXPECT_THROW(pc::read_opencv_transform(single, "Other"), pickopt::InputError);
}

TEST_F(HandEyeIo, OpenCvYamlErrors) {
  const auto pairs = synthetic(3);
  // frameCount disagrees with the pairs present.
  std::string text = opencv_yaml(pairs);
  text.replace(text.find("frameCount: 3"), 13, "frameCount: 4");
  auto e = input_error([&] { pc::read_opencv_pose_pairs(write("count.yml", text)); });
  EXPECT_EQ(e.where().line, 2) << e.what();
  EXPECT_EQ(e.where().key, "frameCount");
  // T1 without its T2.
  text = "%YAML:1.0\n" + opencv_matrix("T1_0", pairs[0].flange_in_base);
  e = input_error([&] { pc::read_opencv_pose_pairs(write("partner.yml", text)); });
  EXPECT_NE(std::string(e.what()).find("partner"), std::string::npos) << e.what();
  // A 3x4 matrix.
  text = opencv_yaml(pairs);
  text.replace(text.find("rows: 4", text.find("T2_1")), 7, "rows: 3");
  e = input_error([&] { pc::read_opencv_pose_pairs(write("shape.yml", text)); });
  EXPECT_EQ(e.where().key, "T2_1");
  EXPECT_GT(e.where().line, 1);
  // A non-number inside data.
  text = opencv_yaml(pairs);
  const auto at = text.find("data: [ ", text.find("T1_2")) + 8;
  text.replace(at, text.find(',', at) - at, "abc");
  e = input_error([&] { pc::read_opencv_pose_pairs(write("nan.yml", text)); });
  EXPECT_EQ(e.where().key, "T1_2");
  const int expected_line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n'));
  EXPECT_EQ(e.where().line, expected_line) << e.what();
  // Malformed YAML.
  e = input_error([&] { pc::read_opencv_pose_pairs(write("bad.yml", "%YAML:1.0\nT1_0: [1, 2\nT2_0: 3\n")); });
  EXPECT_NE(std::string(e.what()).find("YAML syntax error"), std::string::npos) << e.what();
  EXPECT_GT(e.where().line, 0);
  // No pairs at all.
  e = input_error([&] { pc::read_opencv_pose_pairs(write("empty.yml", "%YAML:1.0\nfoo: 1\n")); });
  EXPECT_NE(std::string(e.what()).find("no pose pairs"), std::string::npos) << e.what();
}

TEST_F(HandEyeIo, CsvOneRowPerPair) {
  const auto pairs = synthetic();
  std::string text = "# recorded 2024-05-01\nt,mx,my,mz,mqx,mqy,mqz,mqw,fx,fy,fz,fqx,fqy,fqz,fqw\n";
  std::string flipped = text;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    text += fmt::format("{},{},{}\n", i, pose_cells(pairs[i].marker_in_camera), pose_cells(pairs[i].flange_in_base));
    // q and -q are the same rotation: the reader must not care.
    flipped += fmt::format("{},{},{}\n", i, pose_cells(pairs[i].marker_in_camera, i % 2 == 0),
                           pose_cells(pairs[i].flange_in_base, i % 3 == 0));
  }
  const auto path = write("pairs.csv", text);
  EXPECT_EQ(pc::detect_pose_file_format(path), pc::PoseFileFormat::Csv);
  const auto read = pc::read_pose_pairs(path);
  expect_same_pairs(read, pairs, 1e-12);
  expect_same_pairs(pc::read_pose_pairs(write("flipped.csv", flipped)), pairs, 1e-12);
  // Same calibration from the file as from memory.
  const auto a = pc::calibrate_handeye(pairs, pc::HandEyeSetup::EyeToHand, "daniilidis");
  const auto b = pc::calibrate_handeye(read, pc::HandEyeSetup::EyeToHand, "daniilidis");
  EXPECT_TRUE(pickopt::test::poses_near(a.X, b.X, 1e-9));
}

TEST_F(HandEyeIo, CsvErrorsNameLineAndColumn) {
  const auto pairs = synthetic(3);
  const std::string header = "fx,fy,fz,fqx,fqy,fqz,fqw,mx,my,mz,mqx,mqy,mqz,mqw\n";
  const std::string row0 = pose_cells(pairs[0].flange_in_base) + "," + pose_cells(pairs[0].marker_in_camera) + "\n";
  auto e = input_error([&] { pc::read_csv_pose_pairs(write("cols.csv", header + row0 + "1,2,3\n")); });
  EXPECT_EQ(e.where().line, 3) << e.what();
  EXPECT_NE(std::string(e.what()).find("column count"), std::string::npos) << e.what();
  std::string bad = row0;
  bad.replace(0, bad.find(','), "x0.5");
  e = input_error([&] { pc::read_csv_pose_pairs(write("num.csv", header + row0 + bad)); });
  EXPECT_EQ(e.where().line, 3) << e.what();
  EXPECT_EQ(e.where().key, "fx");
  e = input_error([&] { pc::read_csv_pose_pairs(write("missing.csv", "fx,fy,fz,fqx,fqy,fqz,fqw\n1,2,3,0,0,0,1\n")); });
  EXPECT_EQ(e.where().key, "mx") << e.what();
  e = input_error([&] { pc::read_csv_pose_pairs(write("unknown.csv", "t,u," + header.substr(0, header.size() - 1) + "\n")); });
  EXPECT_EQ(e.where().key, "u") << e.what();
  // Quaternion far from unit length: likely wrong column order.
  std::string lengthy = "fx,fy,fz,fqx,fqy,fqz,fqw,mx,my,mz,mqx,mqy,mqz,mqw\n0,0,0,0.5,0.5,0.5,0.9,0,0,0,0,0,0,1\n";
  e = input_error([&] { pc::read_csv_pose_pairs(write("unit.csv", lengthy)); });
  EXPECT_EQ(e.where().line, 2);
  EXPECT_NE(std::string(e.what()).find("unit"), std::string::npos) << e.what();
  e = input_error([&] { pc::read_csv_pose_pairs(write("nohdr.csv", row0)); });
  EXPECT_NE(std::string(e.what()).find("header"), std::string::npos) << e.what();
  e = input_error([&] { pc::read_csv_pose_pairs(write("inf.csv", header + "inf" + row0.substr(row0.find(',')))); });
  EXPECT_EQ(e.where().line, 2) << e.what();
}

TEST_F(HandEyeIo, CsvTwoStreams) {
  const auto pairs = synthetic();
  std::string robot = "t,x,y,z,qx,qy,qz,qw\n", camera;  // the camera stream has no header: 8 columns t,x..qw
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    robot += fmt::format("{},{}\n", 0.5 * static_cast<double>(i), pose_cells(pairs[i].flange_in_base));
    camera += fmt::format("{},{}\n", 0.5 * static_cast<double>(i) + 0.01, pose_cells(pairs[i].marker_in_camera));
  }
  const auto r = write("robot.csv", robot), c = write("camera.csv", camera);
  expect_same_pairs(pc::read_pose_pairs(r, c), pairs, 1e-12);
  // A single stream alone is refused with a hint.
  auto e = input_error([&] { pc::read_pose_pairs(r, {}, {"command line", 0, "--poses2"}); });
  EXPECT_NE(std::string(e.what()).find("--poses2"), std::string::npos) << e.what();  // the caller's option
  e = input_error([&] { pc::read_pose_pairs(r); });
  EXPECT_NE(std::string(e.what()).find("give the matching camera stream as a second file"), std::string::npos) << e.what();
  EXPECT_EQ(std::string(e.what()).find("--"), std::string::npos) << e.what();  // the library names no flag
  // Row counts must match.
  e = input_error([&] { pc::read_pose_pairs(r, write("short.csv", camera.substr(0, camera.rfind('\n', camera.size() - 2) + 1))); });
  EXPECT_NE(std::string(e.what()).find("same number of rows"), std::string::npos) << e.what();
  // A second file only goes with CSV streams.
  const auto j = write("p.json", moveit_json(pairs));
  EXPECT_THROW(pc::read_pose_pairs(j, c), pickopt::InputError);
  // Header-less 6 columns are not a pose stream.
  e = input_error([&] { pc::read_pose_pairs(r, write("six.csv", "1,2,3,4,5,6\n")); });
  EXPECT_NE(std::string(e.what()).find("7 or 8"), std::string::npos) << e.what();
}

TEST_F(HandEyeIo, FewerThanThreePairsFromAFileIsAnInputError) {
  const auto pairs = synthetic(2);
  const auto read = pc::read_pose_pairs(write("two.json", moveit_json(pairs)));
  EXPECT_THROW(pc::calibrate_handeye(read, pc::HandEyeSetup::EyeToHand, "park"), pickopt::InputError);
}
