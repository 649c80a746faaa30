#include "stochastic/transition.h"

#include <gtest/gtest.h>

#include <cstring>
#include <stdexcept>
#include <utility>
#include <vector>

namespace thicket::stochastic {
namespace {

// Integral of s(x) over [0, 1] by the midpoint rule on n points; s is piecewise linear with two
// kinks, so the rule's error is O(1/n^2) per kink times the slope.
double area_under(const TransitionBand& band, int n) {
  double sum = 0;
  for (int i = 0; i < n; ++i) sum += band.scale_at(TransitionBand::position(i, n));
  return sum / n;
}

TEST(Transition, Figure7b) {
  // lambda = 0.3, band 0.1: the first 20 % at 10/3, past 40 % excluded, linear in between.
  const TransitionBand band(0.3, 0.1);
  EXPECT_DOUBLE_EQ(band.scale_at(0.0), 10.0 / 3.0);
  EXPECT_DOUBLE_EQ(band.scale_at(0.2 - 1e-12), 10.0 / 3.0);
  EXPECT_NEAR(band.scale_at(0.3), 10.0 / 6.0, 1e-12);  // half-way down the ramp
  EXPECT_EQ(band.scale_at(0.4 + 1e-12), 0.0);
  EXPECT_EQ(band.scale_at(0.9), 0.0);
  EXPECT_EQ(band.elements_read(1000), 400u);  // exactly the elements with x < 0.4
}

// scales() is what simplify reads for a whole object: it must give scale_at's bits for every
// element, before, in and past the band, near lambda = 1 (s_min > 0) and without a band.
TEST(Transition, ScalesOfARangeAreScaleAtOfEachPosition) {
  const size_t n = 10007;
  for (const auto& [lambda, trans] : {std::pair{0.3, 0.1}, {0.05, 0.1}, {0.95, 0.1}, {1.0, 0.1},
                                     {0.5, 0.0}, {0.001, 0.1}}) {
    const TransitionBand band(lambda, trans);
    for (const size_t first : {size_t{0}, size_t{1}, size_t{1900}, size_t{3950}, size_t{9000}}) {
      for (const size_t count : {size_t{1}, size_t{64}, size_t{1007}}) {
        std::vector<double> got(count, -1.0);
        band.scales(first, count, n, got.data());
        for (size_t i = 0; i < count; ++i) {
          const double want = band.scale_at(TransitionBand::position(first + i, n));
          ASSERT_EQ(std::memcmp(&got[i], &want, sizeof(double)), 0)
              << "lambda " << lambda << " trans " << trans << " element " << first + i << ": "
              << got[i] << " against " << want;
        }
      }
    }
  }
}

TEST(Transition, TotalAreaPreservedForEveryLambda) {
  for (double lambda = 0.001; lambda <= 1.0; lambda += 0.00731) {
    for (double trans : {0.0, 0.05, 0.1, 0.3}) {
      const TransitionBand band(lambda, trans);
      // 1e6 midpoints: the error bound is ~slope/n^2 = (1/(2 t lambda))/1e12, far below 1e-4.
      EXPECT_NEAR(area_under(band, 1000000), 1.0, 1e-4) << "lambda=" << lambda << " t=" << trans;
    }
  }
  EXPECT_NEAR(area_under(TransitionBand(1.0, 0.1), 1000), 1.0, 1e-12);
}

TEST(Transition, AllOnesAtLambdaOne) {
  const TransitionBand band(1.0, 0.1);
  for (double x : {0.0, 0.5, 0.9999}) EXPECT_DOUBLE_EQ(band.scale_at(x), 1.0);
  EXPECT_EQ(band.elements_read(12345), 12345u);
}

TEST(Transition, ContinuousInLambdaSoNothingPops) {
  // For each element position, s changes by a small amount when lambda changes by a small amount.
  for (double x : {0.01, 0.2, 0.5, 0.85, 0.95, 0.999}) {
    for (double lambda = 0.01; lambda < 0.999; lambda += 0.001) {
      const double a = TransitionBand(lambda, 0.1).scale_at(x);
      const double b = TransitionBand(lambda + 1e-6, 0.1).scale_at(x);
      // The steepest dependence is d s/d lambda ~ 1/(2 t lambda) / lambda ~ 5e3 at lambda = 0.01
      // with t = lambda: a step of 1e-6 changes s by well under 0.05.
      EXPECT_NEAR(a, b, 0.05) << "x=" << x << " lambda=" << lambda;
    }
  }
}

TEST(Transition, ReadsAtLeastOneAndNeverMoreThanN) {
  EXPECT_EQ(TransitionBand(1e-9, 0.1).elements_read(1000), 1u);
  EXPECT_EQ(TransitionBand(0.95, 0.1).elements_read(10), 10u);
  EXPECT_EQ(TransitionBand(0.5, 0.1).elements_read(0), 0u);
  EXPECT_THROW(TransitionBand(0.0, 0.1), std::invalid_argument);
  EXPECT_THROW(TransitionBand(0.5, -0.1), std::invalid_argument);
}

}  // namespace
}  // namespace thicket::stochastic
