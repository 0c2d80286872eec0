// Deprojection: Brown–Conrady distortion and its iterated inverse, pixel + depth <-> camera point, intrinsics YAML.
#include <gmock/gmock.h>

#include "pickopt/calibration/camera.hpp"
#include "pickopt/core/errors.hpp"
#include "pickopt/core/rng.hpp"

namespace pickopt::calibration {
namespace {

using ::testing::HasSubstr;

// Intrinsics of the order of a RealSense D435 colour stream at 640x480, with visible distortion.
CameraIntrinsics d435_like() {
  CameraIntrinsics k;
  k.width = 640;
  k.height = 480;
  k.fx = 615.3;
  k.fy = 615.9;
  k.cx = 324.1;
  k.cy = 238.7;
  k.distortion = {0.12, -0.25, 0.001, -0.0015, 0.09};
  return k;
}

TEST(Distortion, HandComputedValue) {
  // x = 0.2, y = -0.1: r² = 0.05, radial = 1 + 0.1*0.05 + 0.01*0.0025 = 1.005025;
  // xd = 0.2*1.005025 + 2*0.01*0.2*(-0.1) + 0.02*(0.05 + 0.08) = 0.201005 - 0.0004 + 0.0026 = 0.203205
  // yd = -0.1*1.005025 + 0.01*(0.05 + 0.02) + 2*0.02*0.2*(-0.1) = -0.1005025 + 0.0007 - 0.0008 = -0.1006025
  const BrownConrady d{0.1, 0.01, 0.01, 0.02, 0.0};
  const Eigen::Vector2d xd = distort(d, {0.2, -0.1});
  EXPECT_NEAR(xd.x(), 0.203205, 1e-15);
  EXPECT_NEAR(xd.y(), -0.1006025, 1e-15);
}

TEST(Distortion, InverseConvergesToMachinePrecisionOverTheImage) {
  const CameraIntrinsics k = d435_like();
  int worst_iterations = 0;
  for (double u = 0; u <= k.width; u += 40)
    for (double v = 0; v <= k.height; v += 40) {
      const Eigen::Vector2d xd((u - k.cx) / k.fx, (v - k.cy) / k.fy);
      const UndistortResult r = undistort(k.distortion, xd);
      ASSERT_TRUE(r.converged) << u << "," << v;
      EXPECT_LT((distort(k.distortion, r.point) - xd).norm(), 1e-13);
      worst_iterations = std::max(worst_iterations, r.iterations);
    }
  EXPECT_LE(worst_iterations, 8);  // Newton: quadratic convergence from x = xd
}

TEST(Distortion, InverseReportsTheFoldInsteadOfAWrongPoint) {
  // Strong barrel distortion k1 = -0.5: xd(r) = r (1 - 0.5 r²) peaks at r = 0.816 (xd = 0.544), so a distorted
  // radius of 0.6 has no preimage in the monotonic region (only a root beyond the fold, at x = -1.6).
  const BrownConrady d{-0.5, 0, 0, 0, 0};
  const UndistortResult r = undistort(d, {0.6, 0.0});
  EXPECT_FALSE(r.converged);
  const UndistortResult ok = undistort(d, {0.5, 0.0});
  EXPECT_TRUE(ok.converged);
  EXPECT_NEAR(ok.point.x() * (1 - 0.5 * ok.point.x() * ok.point.x()), 0.5, 1e-14);
}

TEST(Deprojection, RoundTripWithDistortion) {
  const CameraIntrinsics k = d435_like();
  Rng rng(3);
  for (int i = 0; i < 500; ++i) {
    const Eigen::Vector2d px(rng.uniform(0, k.width), rng.uniform(0, k.height));
    const double depth = rng.uniform(0.3, 3.0);
    const Eigen::Vector3d p = deproject(k, px, depth);
    EXPECT_NEAR(p.z(), depth, 1e-15);  // depth is z, as in RealSense depth images
    EXPECT_LT((project(k, p) - px).norm(), 1e-9) << px.transpose();
  }
}

TEST(Deprojection, PrincipalPointLiesOnTheOpticalAxis) {
  const CameraIntrinsics k = d435_like();
  const Eigen::Vector3d p = deproject(k, {k.cx, k.cy}, 1.25);
  EXPECT_NEAR(p.x(), 0, 1e-15);
  EXPECT_NEAR(p.y(), 0, 1e-15);
  EXPECT_NEAR(p.z(), 1.25, 1e-15);
}

TEST(Deprojection, WithoutDistortionIsThePinholeFormula) {
  CameraIntrinsics k = d435_like();
  k.distortion = {};
  const Eigen::Vector3d p = deproject(k, {400, 100}, 2.0);
  EXPECT_NEAR(p.x(), (400 - k.cx) / k.fx * 2.0, 1e-15);
  EXPECT_NEAR(p.y(), (100 - k.cy) / k.fy * 2.0, 1e-15);
}

TEST(Deprojection, RefusesBadDepthAndPointsBehindTheCamera) {
  const CameraIntrinsics k = d435_like();
  EXPECT_THROW(deproject(k, {100, 100}, 0.0), InfeasibleError);
  EXPECT_THROW(deproject(k, {100, 100}, -1.0), InfeasibleError);
  EXPECT_THROW(project(k, {0.1, 0.1, -0.5}), InfeasibleError);
}

CameraRows pixel_rows(const std::vector<Eigen::Vector3d>& uvd, const std::vector<int>& lines) {
  CameraRows rows;
  rows.kind = CameraRows::Kind::PixelDepth;
  rows.source = "detections.csv";
  rows.lines = lines;
  rows.values.resize(3, static_cast<Eigen::Index>(uvd.size()));
  for (std::size_t i = 0; i < uvd.size(); ++i) rows.values.col(static_cast<Eigen::Index>(i)) = uvd[i];
  return rows;
}

TEST(CameraPoints, PixelDepthRowsAreDeprojectedAndCameraPointsKept) {
  const CameraIntrinsics k = d435_like();
  const CameraRows rows = pixel_rows({{100, 200, 0.8}, {640, 480, 1.5}, {0, 0, 0.3}}, {2, 3, 5});
  const Eigen::Matrix3Xd c = camera_points(rows, k);
  ASSERT_EQ(c.cols(), 3);
  for (Eigen::Index i = 0; i < 3; ++i) {
    const Eigen::Vector3d uvd = rows.values.col(i);
    EXPECT_LT((c.col(i) - deproject(k, uvd.head<2>(), uvd.z())).norm(), 1e-15) << i;
    EXPECT_LT((project(k, c.col(i)) - uvd.head<2>()).norm(), 1e-9) << i;  // the image corners included
  }
  CameraRows points = rows;
  points.kind = CameraRows::Kind::CameraPoint;
  EXPECT_EQ(camera_points(points, k), points.values);
}

TEST(CameraPoints, APixelOutsideTheImageIsAnInputErrorAtItsRow) {
  const CameraIntrinsics k = d435_like();
  for (const Eigen::Vector3d& bad : {Eigen::Vector3d(641, 100, 1), Eigen::Vector3d(-0.5, 100, 1), Eigen::Vector3d(10, 481, 1),
                                    Eigen::Vector3d(10, -1, 1)}) {
    try {
      camera_points(pixel_rows({{100, 200, 0.8}, bad}, {4, 9}), k);
      FAIL() << bad.transpose();
    } catch (const InputError& e) {
      EXPECT_EQ(e.where().file, "detections.csv");
      EXPECT_EQ(e.where().line, 9);
      EXPECT_EQ(e.where().key, "u,v");
      EXPECT_THAT(e.what(), HasSubstr("pixel outside the image"));
      EXPECT_EQ(e.allowed(), "0 <= u <= 640, 0 <= v <= 480");
    }
  }
  // A depth deproject() refuses is the row's error as well.
  try {
    camera_points(pixel_rows({{100, 200, 0.0}}, {6}), k);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().line, 6);
    EXPECT_EQ(e.where().key, "u,v,depth");
    EXPECT_THAT(e.what(), HasSubstr("not a valid depth"));
  }
}

TEST(IntrinsicsYaml, ReadsAllKeys) {
  const CameraIntrinsics k = intrinsics_from_yaml(
      "width: 640\nheight: 480\nfx: 615.3\nfy: 615.9\ncx: 324.1\ncy: 238.7\ndistortion: [0.1, -0.2, 0.001, 0.002, 0.05]\n",
      "cam.yaml");
  EXPECT_EQ(k.width, 640);
  EXPECT_EQ(k.height, 480);
  EXPECT_DOUBLE_EQ(k.fx, 615.3);
  EXPECT_DOUBLE_EQ(k.cy, 238.7);
  EXPECT_DOUBLE_EQ(k.distortion.k1, 0.1);
  EXPECT_DOUBLE_EQ(k.distortion.p2, 0.002);
  EXPECT_DOUBLE_EQ(k.distortion.k3, 0.05);
  const CameraIntrinsics four = intrinsics_from_yaml(
      "width: 640\nheight: 480\nfx: 600\nfy: 600\ncx: 320\ncy: 240\ndistortion: [0.1, -0.2, 0.001, 0.002]\n", "cam.yaml");
  EXPECT_DOUBLE_EQ(four.distortion.k3, 0.0);
  const CameraIntrinsics none = intrinsics_from_yaml("width: 640\nheight: 480\nfx: 600\nfy: 600\ncx: 320\ncy: 240\n", "c");
  EXPECT_TRUE(none.distortion.is_zero());
}

void expect_yaml_error(const std::string& text, int line, const std::string& key, const std::string& message) {
  try {
    intrinsics_from_yaml(text, "cam.yaml");
    FAIL() << "expected InputError for:\n" << text;
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, "cam.yaml");
    EXPECT_EQ(e.where().line, line) << e.what();
    EXPECT_EQ(e.where().key, key) << e.what();
    EXPECT_THAT(e.what(), HasSubstr(message));
  }
}

TEST(IntrinsicsYaml, BadKeysAndValuesNameLineAndKey) {
  const std::string ok = "width: 640\nheight: 480\nfx: 600\nfy: 600\ncx: 320\ncy: 240\n";
  expect_yaml_error(ok + "k1: 0.1\n", 7, "k1", "unknown key");
  expect_yaml_error("width: 640\nheight: 480\nfx: -600\nfy: 600\ncx: 320\ncy: 240\n", 3, "fx", "focal length must be positive");
  expect_yaml_error("width: 640\nheight: 480\nfx: 600\nfy: abc\ncx: 320\ncy: 240\n", 4, "fy", "not a number");
  expect_yaml_error("width: 640.5\nheight: 480\nfx: 600\nfy: 600\ncx: 320\ncy: 240\n", 1, "width", "whole number");
  expect_yaml_error("width: 640\nheight: 480\nfx: 600\nfy: 600\ncx: 320\n", 0, "cy", "missing key");
  expect_yaml_error(ok + "distortion: [0.1, 0.2, 0.3]\n", 7, "distortion", "Brown–Conrady");
  expect_yaml_error(ok + "distortion: [0.1, nan, 0, 0, 0]\n", 7, "distortion", "not finite");
  expect_yaml_error("width: [640\n", 2, "", "YAML syntax error");
}

TEST(IntrinsicsYaml, MissingFileIsAnInputError) {
  EXPECT_THROW(load_intrinsics("no_such_dir/cam.yaml"), InputError);
}

}  // namespace
}  // namespace pickopt::calibration
