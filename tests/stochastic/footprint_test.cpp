// The elements' footprint on screen (footprint.h): what Eq 2 and Eq 23 take in place of b.
#include "stochastic/footprint.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "stochastic/contrast.h"
#include "stochastic/detail_level.h"

namespace thicket::stochastic {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(Footprint, CompactElementsCoverBSquaredOfAPixel) {
  // A leaf no longer than its size: its pixels go as b^2, and so does lambda at h = 1/2, which
  // keeps lambda N / b^2 (the kept elements per covered pixel) constant.
  for (double c : {0.0, 0.5, 1.0}) {
    for (double b : {0.9, 0.5, 0.1, 1e-3, 1e-150}) {
      EXPECT_DOUBLE_EQ(footprint_size(b, c), b * b) << c << " " << b;
      EXPECT_NEAR(lambda_size(footprint_size(b, c), 0.5), b * b, 1e-12 * b * b);
    }
  }
}

TEST(Footprint, LongElementsKeepThePapersLinearModelWhileLongerThanAPixel) {
  // A hair 100 sizes long is longer than a pixel for b >= 1/100: its pixels (its length) go as
  // b, Eq 2's lambda = b; below, it is a dot and goes as c b^2, continuous at b = 1/c.
  const double c = 100;
  for (double b : {0.5, 0.1, 0.02, 0.01}) EXPECT_DOUBLE_EQ(footprint_size(b, c), b) << b;
  EXPECT_DOUBLE_EQ(footprint_size(0.005, c), c * 0.005 * 0.005);
  EXPECT_NEAR(footprint_size(std::nextafter(0.01, 0.0), c), 0.01, 1e-15);
  // Unknown length: the linear model everywhere.
  for (double b : {0.5, 1e-3, 1e-200}) EXPECT_EQ(footprint_size(b, kInf), b);
}

TEST(Footprint, ContinuousMonotoneAndOneFromBEqualsOne) {
  for (double c : {0.3, 1.0, 2.2, 9.4, 1e6}) {
    double previous = 0;
    for (double b = 1e-6; b < 1.2; b *= 1.01) {
      const double g = footprint_size(b, c);
      EXPECT_GT(g, previous) << c << " " << b;  // strictly increasing below 1
      EXPECT_LE(g, std::min(b, 1.0)) << c << " " << b;  // never above the linear model
      EXPECT_GE(g, std::min(b * b, 1.0)) << c << " " << b;  // never below the compact one
      if (b >= 1) {
        EXPECT_EQ(g, 1.0);
      }
      previous = b >= 1 ? 0 : g;
    }
  }
  EXPECT_THROW(footprint_size(-1e-300, 1), std::invalid_argument);
  EXPECT_THROW(footprint_size(0.5, -1), std::invalid_argument);
  EXPECT_THROW(footprint_size(std::nan(""), 1), std::invalid_argument);
}

TEST(Footprint, Eq23SeesTheElementsTouchingAPixel) {
  // k_unsimplified = k1 / footprint: a compact element at b = 0.1 has 100 k1 touching a pixel,
  // so with k_max = 16 and k1 = 1 the contrast is saturated down to lambda = 0.16.
  const double g = footprint_size(0.1, 1.0);
  EXPECT_DOUBLE_EQ(contrast_alpha(0.5, 1.0, g, 16), 1.0);
  EXPECT_NEAR(contrast_alpha(0.16, 1.0, g, 16), 1.0, 1e-12);
  EXPECT_NEAR(contrast_alpha(0.04, 1.0, g, 16), 0.5, 1e-12);  // sqrt(4 / 16)
}

}  // namespace
}  // namespace thicket::stochastic
