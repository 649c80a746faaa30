#include "stochastic/area.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace thicket::stochastic {
namespace {

// Expected visible fraction after n random elements of relative area r (Eq 4).
double coverage(double r, double n) { return -std::expm1(n * std::log1p(-r)); }

TEST(Area, Eq3IsOneOverLambda) {
  EXPECT_DOUBLE_EQ(area_scale_eq3(0.25), 4.0);
  EXPECT_DOUBLE_EQ(area_scale_eq3(1.0), 1.0);
  EXPECT_THROW(area_scale_eq3(0.0), std::invalid_argument);
}

TEST(Area, Figure8Example) {
  // N = 100,000, D = 10, so r = 1e-4; at lambda = 1e-3 the paper gives s = 951.67, i.e. Eq 3's
  // s = 1000 is about 5 % too large. The printed value has two decimals: tolerance 0.01.
  const double s = area_scale_eq6(1e-3, 1e-4);
  EXPECT_NEAR(s, 951.67, 0.01);
  EXPECT_NEAR(depth_correction(1e-3, 1e-4), 0.9517, 1e-4);
  EXPECT_GT(area_scale_eq3(1e-3) / s, 1.04);
}

TEST(Area, Eq6MakesEq5EqualEq4) {
  // Eq 4 (all n elements) = Eq 5 (lambda*n elements scaled by s) for every lambda, including
  // lambda = 1/N, and r from nearly 0 to nearly 1.
  const double n = 1e5;
  for (double r : {1e-12, 1e-7, 1e-4, 1e-2, 0.3, 0.9}) {
    for (double lambda : {1.0 / n, 1e-3, 0.01, 0.1, 0.5, 1.0}) {
      const double s = area_scale_eq6(lambda, r);
      if (r * s > 1.0) continue;  // coverage saturated: Eq 5 is undefined past one element
      const double eq4 = coverage(r, n);
      const double eq5 = coverage(r * s, lambda * n);
      // Both are computed in double from stable forms; 1e-9 relative covers the rounding of
      // log1p/expm1 chains over 1e5 factors.
      EXPECT_NEAR(eq5, eq4, 1e-9 * eq4) << "r=" << r << " lambda=" << lambda;
    }
  }
}

TEST(Area, StableLimits) {
  // r -> 0 tends to Eq 3 without cancellation (a naive (1-(1-r)^(1/l))/r loses every digit).
  EXPECT_NEAR(area_scale_eq6(0.01, 1e-15), 100.0, 1e-9);
  EXPECT_DOUBLE_EQ(area_scale_eq6(0.01, 0.0), 100.0);
  // lambda -> 0 tends to 1/r: one element cannot cover more than everything.
  EXPECT_NEAR(area_scale_eq6(1e-12, 1e-3), 1e3, 1e-6);
  EXPECT_DOUBLE_EQ(area_scale_eq6(0.2, 1.0), 1.0);
  EXPECT_DOUBLE_EQ(area_scale_eq6(1.0, 0.3), 1.0);  // nothing removed, nothing scaled
  EXPECT_THROW(area_scale_eq6(0.5, 1.5), std::invalid_argument);
  EXPECT_THROW(area_scale_eq6(0.5, -1e-3), std::invalid_argument);
}

}  // namespace
}  // namespace thicket::stochastic
