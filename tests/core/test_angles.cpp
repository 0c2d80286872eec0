// atan2_batch (the IK's batched angles) against std::atan2: unit pairs over the whole circle, the quadrant
// edges and signed zeros, unnormalised pairs, batch sizes around the vector width; mismatched spans refused.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "pickopt/core/angles.hpp"
#include "pickopt/core/rng.hpp"

namespace pickopt {
namespace {

double angle_difference(double a, double b) {
  const double d = std::abs(a - b);
  return std::min(d, std::abs(d - 2 * M_PI));  // pi and -pi are the same direction
}

TEST(Atan2Batch, MatchesStdAtan2OnUnitAndScaledPairs) {
  Rng rng(11);
  std::vector<double> y, x;
  for (int k = 0; k < 20000; ++k) {
    const double a = rng.uniform(-M_PI, M_PI), r = k % 3 == 0 ? 1.0 : std::exp(rng.uniform(-20, 20));
    y.push_back(r * std::sin(a));
    x.push_back(r * std::cos(a));
  }
  for (double e : {0.0, -0.0, 1.0, -1.0, 1e-300, -1e-300}) {  // axes, signed zeros, tiny components
    for (double f : {0.0, -0.0, 1.0, -1.0}) {
      y.push_back(e);
      x.push_back(f);
      y.push_back(f);
      x.push_back(e);
    }
  }
  std::vector<double> out(y.size());
  atan2_batch(y, x, out);
  double worst = 0;
  for (std::size_t i = 0; i < y.size(); ++i) {
    ASSERT_TRUE(std::isfinite(out[i])) << y[i] << ", " << x[i];
    EXPECT_LE(std::abs(out[i]), M_PI) << y[i] << ", " << x[i];
    worst = std::max(worst, angle_difference(out[i], std::atan2(y[i], x[i])));
  }
  EXPECT_LT(worst, 2e-15);
}

TEST(Atan2Batch, EveryBatchSizeIsComplete) {
  for (std::size_t n = 0; n <= 19; ++n) {
    std::vector<double> y(n), x(n), out(n, 99.0);
    for (std::size_t i = 0; i < n; ++i) {
      y[i] = std::sin(0.3 * static_cast<double>(i) - 2);
      x[i] = std::cos(0.3 * static_cast<double>(i) - 2);
    }
    atan2_batch(y, x, out);
    for (std::size_t i = 0; i < n; ++i) EXPECT_NEAR(out[i], std::atan2(y[i], x[i]), 1e-15) << n << " " << i;
  }
}

TEST(Atan2Batch, SpansOfDifferentSizesAreRefused) {
  std::vector<double> y(3), x(2), out(3);
  EXPECT_THROW(atan2_batch(y, x, out), std::invalid_argument);
}

}  // namespace
}  // namespace pickopt
