// Fruit sets: CSV reading (good and bad files), writing, the generated picking disc, Euclidean costs.
#include <gmock/gmock.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>

#include "pickopt/core/errors.hpp"
#include "pickopt/core/fruits.hpp"
#include "pickopt/core/rng.hpp"
#include "pickopt_test.hpp"

namespace pickopt {
namespace {

using ::testing::HasSubstr;

InputError csv_error(const std::string& text) {
  try {
    parse_fruits_csv(text, "f.csv");
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "expected InputError for:\n" << text;
  return InputError({}, "", "nothing thrown");
}

TEST(FruitCsv, ReadsRowsWithAndWithoutMass) {
  auto f = parse_fruits_csv("id,x,y,z\na,0.1,0.2,0.3\nb,-1,2.5e-1,0\n", "f.csv");
  ASSERT_EQ(f.size(), 2u);
  EXPECT_EQ(f[0].id, "a");
  EXPECT_EQ(f[0].position_m, Eigen::Vector3d(0.1, 0.2, 0.3));
  EXPECT_EQ(f[0].mass_g, 0);
  EXPECT_EQ(f[1].position_m, Eigen::Vector3d(-1, 0.25, 0));
  f = parse_fruits_csv("id,x,y,z,mass_g\n7,1,2,3,180.5\n", "f.csv");
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0].id, "7");
  EXPECT_EQ(f[0].mass_g, 180.5);
}

TEST(FruitCsv, ToleratesWhitespaceCrLfBlankLinesAndByteOrderMark) {
  const auto f = parse_fruits_csv("\xEF\xBB\xBF Id , X , Y , Z , Mass_g \r\n\r\n  apple 1 , 0.5 ,\t-0.25, 0.6 , 0 \r\nb,1,1,1,2\r\n\r\n",
                                  "f.csv");
  ASSERT_EQ(f.size(), 2u);
  EXPECT_EQ(f[0].id, "apple 1");
  EXPECT_EQ(f[0].position_m, Eigen::Vector3d(0.5, -0.25, 0.6));
  EXPECT_EQ(f[1].mass_g, 2);
}

TEST(FruitCsv, WrongHeader) {
  InputError e = csv_error("id,x,y\n1,2,3\n");
  EXPECT_EQ(e.where().line, 1);
  EXPECT_EQ(e.where().key, "header");
  EXPECT_THAT(e.what(), HasSubstr("wrong header: 3 columns"));
  EXPECT_THAT(e.allowed(), HasSubstr("id,x,y,z,mass_g"));
  e = csv_error("\nid,x,yy,z\n1,2,3,4\n");
  EXPECT_EQ(e.where().line, 2);
  EXPECT_EQ(e.value(), "yy");
  EXPECT_THAT(e.what(), HasSubstr("column 3 must be 'y'"));
  e = csv_error("1,0.1,0.2,0.3\n2,0.1,0.2,0.3\n");  // data without a header
  EXPECT_EQ(e.where().line, 1);
  EXPECT_THAT(e.what(), HasSubstr("column 1 must be 'id'"));
}

TEST(FruitCsv, WrongColumnCount) {
  const InputError e = csv_error("id,x,y,z\n1,0,0,0\n2,0,0\n");
  EXPECT_EQ(e.where().file, "f.csv");
  EXPECT_EQ(e.where().line, 3);
  EXPECT_EQ(e.value(), "3 columns");
  EXPECT_THAT(e.allowed(), HasSubstr("4 columns"));
  EXPECT_EQ(csv_error("id,x,y,z\n1,0,0,0,5\n").where().line, 2);
}

TEST(FruitCsv, NonNumericAndNonFiniteValuesNameTheColumn) {
  InputError e = csv_error("id,x,y,z\n1,0,0,0\n2,0,abc,0\n");
  EXPECT_EQ(e.where().line, 3);
  EXPECT_EQ(e.where().key, "y");
  EXPECT_EQ(e.value(), "abc");
  EXPECT_THAT(e.what(), HasSubstr("not a number"));
  e = csv_error("id,x,y,z\n1,NaN,0,0\n");
  EXPECT_EQ(e.where().key, "x");
  EXPECT_THAT(e.what(), HasSubstr("not finite"));
  e = csv_error("id,x,y,z,mass_g\n1,0,0,-inf,3\n");
  EXPECT_EQ(e.where().key, "z");
  EXPECT_THAT(e.what(), HasSubstr("not finite"));
  e = csv_error("id,x,y,z\n1,0,,0\n");
  EXPECT_EQ(e.where().key, "y");
  e = csv_error("id,x,y,z,mass_g\n1,0,0,0,1e999\n");
  EXPECT_EQ(e.where().key, "mass_g");
}

TEST(FruitCsv, DuplicateOrEmptyIdsAndNegativeMass) {
  InputError e = csv_error("id,x,y,z\na,0,0,0\nb,1,1,1\n a ,2,2,2\n");
  EXPECT_EQ(e.where().line, 4);
  EXPECT_EQ(e.where().key, "id");
  EXPECT_EQ(e.value(), "a");
  EXPECT_THAT(e.what(), HasSubstr("duplicate id (first on line 2)"));
  e = csv_error("id,x,y,z\n ,0,0,0\n");
  EXPECT_THAT(e.what(), HasSubstr("empty id"));
  e = csv_error("id,x,y,z,mass_g\na,0,0,0,-5\n");
  EXPECT_EQ(e.where().line, 2);
  EXPECT_EQ(e.where().key, "mass_g");
  EXPECT_THAT(e.what(), HasSubstr("negative mass"));
}

TEST(FruitCsv, EmptyFileOrNoRows) {
  EXPECT_THAT(csv_error("").what(), HasSubstr("empty file"));
  EXPECT_THAT(csv_error(" \r\n\n").what(), HasSubstr("empty file"));
  const InputError e = csv_error("id,x,y,z\n\n");
  EXPECT_EQ(e.where().key, "rows");
  EXPECT_THAT(e.what(), HasSubstr("no data rows"));
}

TEST(FruitCsv, FileRoundTripAndMissingFile) {
  const std::vector<Fruit> fruits = generate_fruits_disc(7, 0.8, 0.6, 11);
  const std::string path = (std::filesystem::path(::testing::TempDir()) / "pickopt_fruits_rt.csv").string();
  {
    std::ofstream out(path, std::ios::binary);
    out << format_fruits_csv(fruits, false);
  }
  const std::vector<Fruit> back = read_fruits_csv(path);
  ASSERT_EQ(back.size(), fruits.size());
  for (std::size_t k = 0; k < fruits.size(); ++k) {
    EXPECT_EQ(back[k].id, fruits[k].id);
    EXPECT_EQ(back[k].position_m, fruits[k].position_m);  // shortest round-trip text: exact
  }
  std::vector<Fruit> heavy = fruits;
  heavy[3].mass_g = 123.25;
  EXPECT_EQ(parse_fruits_csv(format_fruits_csv(heavy, true), "m.csv")[3].mass_g, 123.25);
  try {
    read_fruits_csv("no_such_dir/fruits.csv");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, "no_such_dir/fruits.csv");
    EXPECT_THAT(e.what(), HasSubstr("cannot open"));
  }
}

TEST(FruitDisc, InsideTheDiscAtTheHeightWithIdsOneToN) {
  const auto f = generate_fruits_disc(500, 0.8, 0.6, 3);
  ASSERT_EQ(f.size(), 500u);
  for (std::size_t k = 0; k < f.size(); ++k) {
    EXPECT_EQ(f[k].id, std::to_string(k + 1));
    EXPECT_LT(f[k].position_m.head<2>().norm(), 0.8);
    EXPECT_EQ(f[k].position_m.z(), 0.6);
    EXPECT_EQ(f[k].mass_g, 0);
  }
}

TEST(FruitDisc, ReproduciblePerSeedAndFollowsTheDocumentedMapping) {
  const auto a = generate_fruits_disc(20, 0.8, 0.6, 42);
  const auto b = generate_fruits_disc(20, 0.8, 0.6, 42);
  const auto c = generate_fruits_disc(20, 0.8, 0.6, 43);
  for (std::size_t k = 0; k < a.size(); ++k) EXPECT_EQ(a[k].position_m, b[k].position_m);
  EXPECT_NE(a[0].position_m, c[0].position_m);
  // r = R sqrt(u), phi = 2 pi u' with (u, u') the next two Rng(seed).uniform() draws.
  Rng rng(42);
  for (std::size_t k = 0; k < a.size(); ++k) {
    const double u = rng.uniform(), u2 = rng.uniform();
    const double r = 0.8 * std::sqrt(u), phi = 2 * M_PI * u2;
    EXPECT_DOUBLE_EQ(a[k].position_m.x(), r * std::cos(phi));
    EXPECT_DOUBLE_EQ(a[k].position_m.y(), r * std::sin(phi));
  }
}

TEST(FruitDisc, UniformByArea) {
  // Half the area lies within R / sqrt(2), a quarter in each quadrant: 20000 points, tolerance ~ 4 sigma.
  const auto f = generate_fruits_disc(20000, 0.8, 0.0, 7);
  int inner = 0, first_quadrant = 0;
  for (const auto& x : f) {
    if (x.position_m.head<2>().norm() < 0.8 / std::sqrt(2.0)) ++inner;
    if (x.position_m.x() > 0 && x.position_m.y() > 0) ++first_quadrant;
  }
  EXPECT_NEAR(inner / 20000.0, 0.5, 0.015);
  EXPECT_NEAR(first_quadrant / 20000.0, 0.25, 0.013);
}

TEST(FruitDisc, BadRadiusAndEmptySet) {
  EXPECT_THROW(generate_fruits_disc(3, 0.0, 0.6, 1), InputError);
  EXPECT_THROW(generate_fruits_disc(3, -1.0, 0.6, 1), InputError);
  EXPECT_THROW(generate_fruits_disc(3, 0.8, NAN, 1), InputError);
  EXPECT_TRUE(generate_fruits_disc(0, 0.8, 0.6, 1).empty());
}

TEST(EuclideanCostModel, TwoDimensionsIgnoreHeightThreeUseIt) {
  const std::vector<Eigen::Vector3d> p = {{0, 0, 0}, {3, 4, 12}, {0, 0, 1}};
  const EuclideanCost c2(p, 2), c3(p, 3);
  EXPECT_EQ(c2.kind(), "euclidean-2d");
  EXPECT_EQ(c3.kind(), "euclidean-3d");
  EXPECT_DOUBLE_EQ(c2.cost(0, 1), 5);
  EXPECT_DOUBLE_EQ(c3.cost(0, 1), 13);
  EXPECT_DOUBLE_EQ(c2.cost(0, 2), 0);
  EXPECT_DOUBLE_EQ(c3.cost(2, 0), 1);
  EXPECT_EQ(c3.size(), 3u);
}

TEST(EuclideanCostModel, RejectsOtherDimensionsAndNonFinitePoints) {
  for (int d : {0, 1, 4}) {
    try {
      EuclideanCost c({{0, 0, 0}}, d);
      ADD_FAILURE() << "dimension " << d << " accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.where().key, "dimensions");
      EXPECT_EQ(e.allowed(), "2 or 3");
    }
  }
  EXPECT_THROW(EuclideanCost({{0, 0, 0}, {1, INFINITY, 0}}, 3), InputError);
}

TEST(EuclideanCostModel, FruitProblemIsSymmetricAndNotIntegral) {
  const auto fruits = generate_fruits_disc(20, 0.8, 0.6, 1);
  const auto cost = std::make_shared<EuclideanCost>(fruit_positions(fruits), 2);
  const SequencingProblem p = make_problem(cost, "disc", -1, EndRule::Closed, -1, fruit_ids(fruits));
  EXPECT_TRUE(p.symmetric);
  EXPECT_FALSE(p.integral);
  EXPECT_EQ(p.labels[19], "20");
  EXPECT_DOUBLE_EQ(p.c(3, 7), (fruits[3].position_m - fruits[7].position_m).head<2>().norm());
}

}  // namespace
}  // namespace pickopt
