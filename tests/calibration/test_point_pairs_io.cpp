// Point-pair and camera-row CSV readers: layouts, units, and errors with file and line.
#include <gmock/gmock.h>

#include "pickopt/calibration/point_pairs.hpp"
#include "pickopt/core/errors.hpp"

namespace pickopt::calibration {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

const std::string kRows =
    "0.1,0.0,1.0,0.5,-0.1,1.3\n"
    "0.0,0.2,0.9,0.3,-0.2,1.2\n"
    "-0.2,0.1,1.1,0.4,-0.4,1.4\n"
    "0.15,-0.1,0.8,0.6,-0.05,1.1\n";

TEST(PointPairCsv, HeaderInAnyOrderAndComments) {
  const PointPairs p = parse_point_pairs(
      "# recorded 2024-05-01\nbx,by,bz,cx,cy,cz\n\n0.5,-0.1,1.3,0.1,0.0,1.0\n0.3,-0.2,1.2,0.0,0.2,0.9\n"
      "0.4,-0.4,1.4,-0.2,0.1,1.1\n# end\n",
      "pairs.csv", LengthUnit::Metre);
  ASSERT_EQ(p.size(), 3u);
  EXPECT_DOUBLE_EQ(p.camera(0, 0), 0.1);
  EXPECT_DOUBLE_EQ(p.camera(2, 0), 1.0);
  EXPECT_DOUBLE_EQ(p.base(0, 0), 0.5);
  EXPECT_DOUBLE_EQ(p.base(2, 2), 1.4);
  EXPECT_EQ(p.lines, (std::vector<int>{4, 5, 6}));
  EXPECT_EQ(p.source, "pairs.csv");
}

TEST(PointPairCsv, HeaderlessSixColumnsWithCrLf) {
  std::string text = kRows;
  std::string crlf;
  for (char c : text) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  const PointPairs p = parse_point_pairs(crlf, "p.csv", LengthUnit::Metre);
  ASSERT_EQ(p.size(), 4u);
  EXPECT_DOUBLE_EQ(p.camera(1, 1), 0.2);
  EXPECT_DOUBLE_EQ(p.base(1, 3), -0.05);
  EXPECT_EQ(p.lines.front(), 1);
}

TEST(PointPairCsv, MillimetresAreDividedBy1000) {
  const PointPairs p = parse_point_pairs("cx,cy,cz,bx,by,bz\n100,0,1000,500,-100,1300\n0,200,900,300,-200,1200\n"
                                         "-200,100,1100,400,-400,1400\n",
                                         "mm.csv", LengthUnit::Millimetre);
  EXPECT_DOUBLE_EQ(p.camera(2, 0), 1.0);
  EXPECT_DOUBLE_EQ(p.base(0, 1), 0.3);
}

void expect_error(const std::string& text, int line, const std::string& key, const std::string& message,
                  LengthUnit unit = LengthUnit::Metre) {
  try {
    parse_point_pairs(text, "pairs.csv", unit);
    FAIL() << "expected InputError for:\n" << text;
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, "pairs.csv");
    EXPECT_EQ(e.where().line, line) << e.what();
    EXPECT_EQ(e.where().key, key) << e.what();
    EXPECT_THAT(e.what(), HasSubstr(message));
    EXPECT_THAT(e.what(), HasSubstr("pairs.csv"));
  }
}

TEST(PointPairCsv, FewerThanThreePairs) {
  expect_error("cx,cy,cz,bx,by,bz\n0.1,0,1,0.5,-0.1,1.3\n0,0.2,0.9,0.3,-0.2,1.2\n", 3, "", "fewer than 3 point pairs");
}

TEST(PointPairCsv, NanAndInfNameTheLineAndColumn) {
  expect_error("cx,cy,cz,bx,by,bz\n0.1,0,1,0.5,-0.1,1.3\n0,nan,0.9,0.3,-0.2,1.2\n", 3, "cy", "not finite");
  expect_error("0.1,0,1,0.5,-0.1,1.3\n0,0.2,0.9,0.3,-0.2,1.2\n-0.2,0.1,1.1,0.4,inf,1.4\n", 3, "by", "not finite");
}

TEST(PointPairCsv, WrongColumnCount) {
  expect_error("cx,cy,cz,bx,by,bz\n0.1,0,1,0.5,-0.1,1.3\n0,0.2,0.9,0.3,-0.2\n", 3, "", "wrong column count");
  expect_error(kRows + "0.1,0.2,0.3,0.4,0.5,0.6,0.7\n", 5, "", "wrong column count");
  expect_error("0.1,0,1,0.5,-0.1,1.3,\n", 1, "", "wrong column count");  // trailing comma = an empty 7th cell
}

TEST(PointPairCsv, NonNumericCellsAndBadHeaders) {
  expect_error("cx,cy,cz,bx,by,bz\n0.1,0,1,0.5,-0.1,1.3\n0,0.2,abc,0.3,-0.2,1.2\n", 3, "cz", "not a number");
  expect_error("x,y,z,X,Y,Z\n" + kRows, 1, "header", "unrecognised point-pair header");
  expect_error("cx,cy,cz,bx,by,by\n" + kRows, 1, "header", "unrecognised point-pair header");
  expect_error("0.1,0,1,0.5,-0.1,1.3\n0,0.2,0.9,0.3,-,1.2\n", 2, "by", "not a number");
}

TEST(PointPairCsv, MixedUnitsAreCaughtWithAHint) {
  // Camera in metres, base in millimetres: the base points are spread 1000x as wide.
  expect_error("0.1,0.0,1.0,500,-100,1300\n0.0,0.2,0.9,300,-200,1200\n-0.2,0.1,1.1,400,-400,1400\n"
               "0.15,-0.1,0.8,600,-50,1100\n",
               0, "bx,by,bz", "mixed units");
  // And the other way round.
  expect_error("100,0,1000,0.5,-0.1,1.3\n0,200,900,0.3,-0.2,1.2\n-200,100,1100,0.4,-0.4,1.4\n", 0, "cx,cy,cz",
               "mixed units");
  // Everything in mm but read as metres / everything in m but read as mm.
  expect_error("100,0,1000,500,-100,1300\n0,200,900,300,-200,1200\n-200,100,1100,400,-400,1400\n", 0, "cx,cy,cz",
               "look like millimetres");
  expect_error(kRows, 0, "cx,cy,cz", "look like metres", LengthUnit::Millimetre);
  // The hint names where the caller lets the unit be set (a command-line option here), the library no flag.
  const std::string mixed = "0.1,0.0,1.0,500,-100,1300\n0.0,0.2,0.9,300,-200,1200\n-0.2,0.1,1.1,400,-400,1400\n";
  try {
    parse_point_pairs(mixed, "p.csv", LengthUnit::Metre, {"command line", 0, "--units"});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("given with --units m|mm"));
  }
  try {
    parse_point_pairs(mixed, "p.csv", LengthUnit::Metre);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("given with units m|mm"));
    EXPECT_THAT(e.what(), Not(HasSubstr("--")));
  }
}

TEST(PointPairCsv, ScaleMismatchBelowTheErrorLevelIsAWarning) {
  // Base spread 1.5x the camera spread: not a unit mix-up, but not rigid either.
  const PointPairs p = parse_point_pairs("0,0,1,0,0,1\n0.1,0,1,0.15,0,1\n0,0.1,1,0,0.15,1\n0,0,1.1,0,0,1.15\n", "p.csv",
                                         LengthUnit::Metre);
  ASSERT_EQ(p.warnings.size(), 1u);
  EXPECT_THAT(p.warnings[0], HasSubstr("1.5x"));
  const PointPairs rigid = parse_point_pairs("0,0,1,1,2,3\n0.1,0,1,1.1,2,3\n0,0.1,1,1,2.1,3\n0,0,1.1,1,2,3.1\n", "p.csv",
                                             LengthUnit::Metre);
  EXPECT_TRUE(rigid.warnings.empty());
}

TEST(PointPairCsv, MissingFile) {
  try {
    read_point_pairs("no_such_dir/pairs.csv", LengthUnit::Metre);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("cannot open"));
  }
}

TEST(PointPairs, SubsetKeepsLinesAndOrder) {
  const PointPairs p = parse_point_pairs(kRows, "p.csv", LengthUnit::Metre);
  const PointPairs s = p.subset({1, 0, 1, 1});
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s.lines, (std::vector<int>{1, 3, 4}));
  EXPECT_DOUBLE_EQ(s.camera(0, 1), -0.2);
  const PointPairs w = p.without(0);
  EXPECT_EQ(w.lines, (std::vector<int>{2, 3, 4}));
}

TEST(CameraRowsCsv, PointAndPixelLayouts) {
  const CameraRows pts = parse_camera_rows("cx,cy,cz\n0.1,0.2,1.0\n", "r.csv", LengthUnit::Metre);
  EXPECT_EQ(pts.kind, CameraRows::Kind::CameraPoint);
  EXPECT_DOUBLE_EQ(pts.values(1, 0), 0.2);
  const CameraRows px = parse_camera_rows("u,v,depth\n320,240,1200\n10,20,800\n", "r.csv", LengthUnit::Millimetre);
  EXPECT_EQ(px.kind, CameraRows::Kind::PixelDepth);
  EXPECT_DOUBLE_EQ(px.values(0, 0), 320);  // pixels stay pixels
  EXPECT_DOUBLE_EQ(px.values(2, 0), 1.2);  // depth in mm -> m
  EXPECT_EQ(px.lines, (std::vector<int>{2, 3}));
  const CameraRows headerless = parse_camera_rows("320,240,1.2\n", "r.csv", LengthUnit::Metre, CameraRows::Kind::PixelDepth);
  EXPECT_EQ(headerless.kind, CameraRows::Kind::PixelDepth);
}

TEST(CameraRowsCsv, Errors) {
  EXPECT_THROW(parse_camera_rows("u,v,depth\n320,240,0\n", "r.csv", LengthUnit::Metre), InputError);
  EXPECT_THROW(parse_camera_rows("u,v,d\n320,240,1\n", "r.csv", LengthUnit::Metre), InputError);
  EXPECT_THROW(parse_camera_rows("cx,cy,cz\n", "r.csv", LengthUnit::Metre), InputError);
  try {
    parse_camera_rows("cx,cy,cz\n0.1,0.2,1\n0.1,0.2\n", "r.csv", LengthUnit::Metre);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().line, 3);
    EXPECT_THAT(e.what(), HasSubstr("wrong column count"));
  }
}

TEST(LengthUnitOption, OnlyMetresAndMillimetres) {
  EXPECT_EQ(parse_length_unit("m"), LengthUnit::Metre);
  EXPECT_EQ(parse_length_unit("mm"), LengthUnit::Millimetre);
  EXPECT_THROW(parse_length_unit("cm"), InputError);
  try {
    parse_length_unit("cm", {"study.yaml", 3, "calibration.units"});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, "study.yaml");
    EXPECT_EQ(e.where().line, 3);
    EXPECT_EQ(e.where().key, "calibration.units");
  }
}

}  // namespace
}  // namespace pickopt::calibration
