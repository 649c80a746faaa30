#include "stochastic/detail_level.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace thicket::stochastic {
namespace {

TEST(DetailLevel, HalfOfTheElementsAtBEqualsH) {
  // Section 3.1: "half of the elements are used (lambda = 1/2) at b = h".
  for (double h : {0.01, 0.1, 0.25, 0.4, 0.5}) {
    EXPECT_NEAR(lambda_size(h, h), 0.5, 1e-12) << "h=" << h;
  }
}

TEST(DetailLevel, LambdaEqualsBForHOneHalf) {
  // "for h = 1/2, this becomes lambda_size = b".
  for (double b : {1e-9, 1e-4, 0.01, 0.3, 0.77, 0.999}) {
    EXPECT_NEAR(lambda_size(b, 0.5), b, 1e-12 * b) << "b=" << b;
  }
}

TEST(DetailLevel, NoSimplificationAtOrAboveB0) {
  EXPECT_EQ(lambda_size(1.0, 0.3), 1.0);
  EXPECT_EQ(lambda_size(25.0, 0.3), 1.0);
}

TEST(DetailLevel, MonotoneAndPositiveDownToTinyB) {
  double previous = 1.0;
  for (double b = 0.999; b > 1e-300; b *= 0.37) {
    const double l = lambda_size(b, 0.25);
    EXPECT_GT(l, 0.0);
    EXPECT_LE(l, previous);
    previous = l;
  }
  // h < 1/2 simplifies less aggressively than h = 1/2: lambda stays above b.
  EXPECT_GT(lambda_size(0.1, 0.25), 0.1);
}

TEST(DetailLevel, RejectsInvalidParameters) {
  EXPECT_THROW(lambda_size(0.5, 0.6), std::invalid_argument);  // h > 1/2: "should never"
  EXPECT_THROW(lambda_size(0.5, 0.0), std::invalid_argument);
  EXPECT_THROW(lambda_size(-0.1, 0.5), std::invalid_argument);
  EXPECT_THROW(lambda_size(std::numeric_limits<double>::quiet_NaN(), 0.5), std::invalid_argument);
}

TEST(DetailLevel, BlurUpToOneElementChangesNothingThenFollowsEq2) {
  EXPECT_EQ(lambda_blur(0.0, 0.5), 1.0);
  EXPECT_EQ(lambda_blur(1.0, 0.5), 1.0);
  EXPECT_NEAR(lambda_blur(4.0, 0.5), 0.25, 1e-12);   // 1/blur with h = 1/2
  EXPECT_NEAR(lambda_blur(1.0 / 0.3, 0.3), 0.5, 1e-12);  // half kept at blur = 1/h
}

TEST(DetailLevel, CombinedKeepsAtLeastOneElement) {
  EXPECT_NEAR(combined_lambda(0.5, 0.4, 1000), 0.2, 1e-15);  // Eq 1
  EXPECT_EQ(combined_lambda(1e-9, 1e-9, 1000), 1e-3);
  EXPECT_EQ(combined_lambda(1.0, 1.0, 1000), 1.0);
}

}  // namespace
}  // namespace thicket::stochastic
