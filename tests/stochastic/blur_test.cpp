#include "stochastic/blur.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "stochastic/detail_level.h"

namespace thicket::stochastic {
namespace {

TEST(Blur, WidthsAddInQuadratureRelativeToTheElement) {
  EXPECT_DOUBLE_EQ(relative_blur({3.0, 4.0, 2.5}), 2.0);  // hypot(3, 4) = 5 pixels over 2.5
  EXPECT_DOUBLE_EQ(relative_blur({0.0, 0.0, 1.0}), 0.0);
  EXPECT_DOUBLE_EQ(relative_blur({6.0, 0.0, 2.0}), 3.0);
}

TEST(Blur, LambdaBlurFollowsEq2Form) {
  // Up to one element of blur nothing changes; with h_blur = 1/2 lambda_blur = 1/blur.
  EXPECT_EQ(lambda_blur(BlurAmounts{0.5, 0.5, 1.0}, 0.5), 1.0);
  EXPECT_NEAR(lambda_blur(BlurAmounts{8.0, 0.0, 2.0}, 0.5), 0.25, 1e-15);
  // Half of the elements kept when the blur is 1/h_blur element sizes wide.
  EXPECT_NEAR(lambda_blur(BlurAmounts{0.0, 10.0 / 3.0, 1.0}, 0.3), 0.5, 1e-12);
  // Eq 1 with the paper's out-of-focus rat: lambda_size 0.14 and lambda_blur 0.17 keep 2.4 %,
  // i.e. 97 % of the hairs excluded.
  EXPECT_NEAR(1.0 - combined_lambda(0.14, 0.17, 1e8), 0.976, 1e-3);
}

TEST(Blur, CircleOfConfusion) {
  // f = 50 mm, focused at 2 m, aperture 25 mm (f/2), 100 px per mm of sensor.
  EXPECT_DOUBLE_EQ(circle_of_confusion(25, 50, 2000, 2000, 100), 0.0);  // in focus
  // At 4 m: 25 * (50/1950) * (2000/4000) * 100 = 32.05 px.
  EXPECT_NEAR(circle_of_confusion(25, 50, 2000, 4000, 100), 25.0 * 50 / 1950 * 0.5 * 100, 1e-9);
  // Far away the blur tends to A f/(focus - f) per unit: 64.1 px.
  EXPECT_NEAR(circle_of_confusion(25, 50, 2000, 1e30, 100), 25.0 * 50 / 1950 * 100, 1e-9);
  EXPECT_THROW(circle_of_confusion(25, 50, 40, 100, 100), std::invalid_argument);  // focus < f
  EXPECT_THROW(circle_of_confusion(25, 50, 2000, 0, 100), std::invalid_argument);
}

TEST(Blur, RejectsInvalidAmounts) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(relative_blur({-1.0, 0.0, 1.0}), std::invalid_argument);
  EXPECT_THROW(relative_blur({0.0, nan, 1.0}), std::invalid_argument);
  EXPECT_THROW(relative_blur({1.0, 0.0, 0.0}), std::invalid_argument);
  EXPECT_THROW(lambda_blur(BlurAmounts{1.0, 0.0, 1.0}, 0.7), std::invalid_argument);  // h > 1/2
}

}  // namespace
}  // namespace thicket::stochastic
