// Every formula swept over the ranges DESIGN.md promises: lambda in [1/N, 1] with N up to 1e9,
// r in [1e-15, 1], b in [1e-9, 1e3], h in (0, 1/2], k up to 1e7, k_max from 1 to 1024. Valid
// input never gives NaN or infinity, results stay within their stated bounds, are continuous,
// and reach the paper's limits exactly; invalid input throws.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <stdexcept>
#include <vector>

#include "stochastic/area.h"
#include "stochastic/blur.h"
#include "stochastic/contrast.h"
#include "stochastic/detail_level.h"
#include "stochastic/transition.h"

namespace thicket::stochastic {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// `per_decade` points per decade from lo to hi inclusive.
std::vector<double> log_sweep(double lo, double hi, int per_decade) {
  std::vector<double> out;
  const double step = 1.0 / per_decade;
  for (double e = std::log10(lo); e < std::log10(hi); e += step) out.push_back(std::pow(10.0, e));
  out.push_back(hi);
  return out;
}

const std::vector<double> kHs = {1e-300, 1e-9, 1e-3, 0.1, 0.25, 0.4, 0.49999999, 0.5};
const std::vector<double> kNs = {1, 10, 1e4, 1e6, 1e9};

TEST(NumericalStress, Eq2LambdaSize) {
  for (double h : kHs) {
    double previous = 0;
    for (double b : log_sweep(1e-9, 1e3, 20)) {
      const double l = lambda_size(b, h);
      ASSERT_TRUE(std::isfinite(l) && l > 0.0 && l <= 1.0) << "b=" << b << " h=" << h;
      ASSERT_GE(l, previous) << "not monotone at b=" << b << " h=" << h;
      previous = l;
      if (b >= 1) {
        ASSERT_EQ(l, 1.0);
      }
    }
    // Exact limits: lambda(h) = 1/2; continuity at b = 1 (the formula reaches 1 from below).
    EXPECT_NEAR(lambda_size(h, h), 0.5, 1e-12) << h;
    EXPECT_NEAR(lambda_size(1.0 - 1e-12, h), 1.0, 1e-9) << h;
    EXPECT_GT(lambda_size(1e-300, h), 0.0);
  }
  for (double b : log_sweep(1e-9, 0.999, 10)) EXPECT_NEAR(lambda_size(b, 0.5), b, 1e-14 * b);
  EXPECT_THROW(lambda_size(0.5, 0.5000001), std::invalid_argument);
  EXPECT_THROW(lambda_size(0.5, kNaN), std::invalid_argument);
  EXPECT_THROW(lambda_size(kNaN, 0.5), std::invalid_argument);
  EXPECT_THROW(lambda_size(-1e-300, 0.5), std::invalid_argument);
}

// Eq 4's visible fraction after n elements of relative area r, in stable form.
double coverage(double r, double n) { return -std::expm1(n * std::log1p(-r)); }

TEST(NumericalStress, Eq6AreaScaleAndEq4EqualsEq5) {
  double worst = 0;
  for (double n : kNs) {
    for (double r : log_sweep(1e-15, 1.0, 4)) {
      double previous = kInf;
      for (double lambda : log_sweep(1.0 / n, 1.0, 8)) {
        const double s = area_scale_eq6(lambda, r);
        // Bounds: 1 <= s <= min(1/lambda, 1/r) (never more than Eq 3, never past full cover).
        // 4 ulp of slack for the rounding of expm1/log1p and the divisions.
        ASSERT_TRUE(std::isfinite(s)) << lambda << " " << r;
        ASSERT_GE(s, 1.0 - 4e-16) << lambda << " " << r;
        ASSERT_LE(s, std::min(1.0 / lambda, 1.0 / r) * (1 + 4e-16)) << lambda << " " << r;
        ASSERT_LE(s, previous * (1 + 4e-16)) << "s must fall as lambda grows";
        previous = s;
        const double hat = depth_correction(lambda, r);
        ASSERT_TRUE(hat > 0.0 && hat <= 1.0) << lambda << " " << r;
        // Eq 4 = Eq 5: N elements cover what lambda N elements scaled by s cover.
        const double eq4 = coverage(r, n), eq5 = coverage(r * s, lambda * n);
        worst = std::max(worst, std::abs(eq5 - eq4) / std::max(eq4, 1e-300));
        // Both sides are expm1/log1p chains of a few correctly rounded steps: the worst over
        // this sweep is 4e-16 relative (recorded below); 1e-14, about 50 ulp, leaves room for
        // another libm's expm1/log1p without hiding a real loss of digits (the naive form of
        // Eq 6 loses all of them at r = 1e-15).
        ASSERT_NEAR(eq5, eq4, 1e-14 * eq4) << "N=" << n << " r=" << r << " lambda=" << lambda;
      }
    }
  }
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", worst);
  RecordProperty("worst_relative_eq4_eq5", text);
  // Exact limits: lambda = 1 gives 1; r -> 0 gives Eq 3; r = 1 gives 1; lambda -> 0 gives 1/r.
  EXPECT_EQ(area_scale_eq6(1.0, 1e-15), 1.0);
  EXPECT_EQ(area_scale_eq6(1.0, 0.7), 1.0);
  EXPECT_NEAR(area_scale_eq6(1e-9, 1e-15), 1e9, 1e9 * 1e-6);  // 1/lambda (1 - O(r/lambda))
  EXPECT_EQ(area_scale_eq6(1e-9, 1.0), 1.0);
  EXPECT_NEAR(area_scale_eq6(1e-9, 1e-3), 1e3, 1e-9);
  // Continuity across r = 0 and r = 1, the two special-cased ends.
  EXPECT_NEAR(area_scale_eq6(0.01, 1e-300), area_scale_eq6(0.01, 0.0), 1e-12);
  EXPECT_NEAR(area_scale_eq6(0.3, 1.0 - 1e-16), area_scale_eq6(0.3, 1.0), 1e-12);
  // Invalid: lambda outside (0, 1], r outside [0, 1], NaN.
  for (double lambda : {0.0, -1e-9, 1.0 + 1e-15, kNaN, kInf}) {
    EXPECT_THROW(area_scale_eq6(lambda, 0.1), std::invalid_argument) << lambda;
  }
  for (double r : {-1e-300, 1.0 + 1e-15, kNaN}) {
    EXPECT_THROW(area_scale_eq6(0.5, r), std::invalid_argument) << r;
  }
}

TEST(NumericalStress, Figure8AcrossN) {
  // Figure 8's example holds for every N with the same D: r = D/N, and at lambda = 100/N
  // (100 elements kept) s_hat depends only on D and lambda N, tending to 0.9517 for D = 10.
  for (double n : {1e5, 1e6, 1e7, 1e8, 1e9}) {
    const double hat = depth_correction(100.0 / n, 10.0 / n);
    // (1 - (1 - 10/N)^(N/100)) * 10 = 10 (1 - e^-0.1) + 5 e^-0.1 / N + O(1/N^2), from
    // log(1 - x) = -x - x^2/2 - ...; the next term is about 29/N^2, so allow 50/N^2.
    const double expected = 10.0 * -std::expm1(-0.1) + 5.0 * std::exp(-0.1) / n;
    EXPECT_NEAR(hat, expected, 50.0 / (n * n) + 1e-14) << n;
  }
}

TEST(NumericalStress, TransitionBand) {
  for (double n : kNs) {
    for (double trans : {0.0, 1e-6, 0.01, 0.1, 0.5, 1.0}) {
      for (double lambda : log_sweep(1.0 / n, 1.0, 8)) {
        const TransitionBand band(lambda, trans);
        ASSERT_TRUE(std::isfinite(band.s_max()) && band.s_max() > 0) << lambda << " " << trans;
        ASSERT_TRUE(band.s_min() >= 0 && band.s_min() <= band.s_max());
        ASSERT_LE(band.s_max(), 1.0 / lambda * (1 + 1e-15));  // never more than Eq 3
        const size_t read = band.elements_read(static_cast<size_t>(n));
        ASSERT_GE(read, 1u);
        ASSERT_LE(read, static_cast<size_t>(n));
        // Everything kept is read: at least floor(lambda N) elements (x < lambda).
        ASSERT_GE(static_cast<double>(read), std::floor(lambda * n * (1 - 1e-12)));
        for (double x : {0.0, lambda * 0.5, lambda, std::min(lambda + 0.5 * trans, 0.999),
                         0.9999999}) {
          const double s = band.scale_at(x);
          ASSERT_TRUE(std::isfinite(s) && s >= 0 && s <= band.s_max()) << x;
        }
      }
    }
  }
  // Continuity of sMax across the switch at lambda + trans = 1 (the two formulas meet).
  const double trans = 0.1;
  const double below = TransitionBand(0.9 - 1e-12, trans).s_max();
  const double above = TransitionBand(0.9 + 1e-12, trans).s_max();
  EXPECT_NEAR(below, above, 1e-9);
  EXPECT_NEAR(TransitionBand(0.9 + 1e-12, trans).s_min(), 0.0, 1e-9);
  // Exact limit: lambda = 1 scales every element by exactly 1.
  EXPECT_EQ(TransitionBand(1.0, trans).s_max(), 1.0);
  EXPECT_EQ(TransitionBand(1.0, trans).s_min(), 1.0);
  EXPECT_THROW(TransitionBand(kNaN, 0.1), std::invalid_argument);
  EXPECT_THROW(TransitionBand(0.5, kNaN), std::invalid_argument);
  EXPECT_THROW(TransitionBand(0.5, kInf), std::invalid_argument);
}

TEST(NumericalStress, Eq23ContrastAlpha) {
  std::vector<double> k_maxes;
  for (int k = 1; k <= 1024; k *= 2) k_maxes.push_back(k);
  k_maxes.push_back(121);  // Figure 10's 11 x 11
  k_maxes.push_back(kInf);  // Eq 22
  for (double k_max : k_maxes) {
    for (double k1 : {1e-3, 1.0, 100.0, 1e7}) {
      for (double b : log_sweep(1e-9, 1e3, 4)) {
        double previous = 0;
        for (double lambda : log_sweep(1e-9, 1.0, 4)) {
          const double alpha = contrast_alpha(lambda, k1, b, k_max);
          // Bounds: sqrt(lambda) <= alpha <= 1 (Eq 23 lies between Eq 22 and no correction).
          ASSERT_TRUE(std::isfinite(alpha)) << lambda << " " << k1 << " " << b << " " << k_max;
          ASSERT_GE(alpha, std::sqrt(lambda) * (1 - 1e-15));
          ASSERT_LE(alpha, 1.0);
          ASSERT_GE(alpha, previous);  // more elements kept, less correction
          previous = alpha;
          // Continuity in b: a relative step of 1e-9 moves alpha by at most about 1e-9.
          const double nudged = contrast_alpha(lambda, k1, b * (1 + 1e-9), k_max);
          ASSERT_NEAR(alpha, nudged, 1e-8) << lambda << " " << k1 << " " << b << " " << k_max;
        }
        if (k_max == kInf) {
          EXPECT_NEAR(contrast_alpha(0.01, k1, b, k_max), 0.1, 1e-15);
        }
      }
    }
  }
  // Underflow of k1/b must not give 0/0: tiny k1 at large b.
  EXPECT_NEAR(contrast_alpha(0.25, 1e-300, 1e10, 16), 0.5, 1e-15);
  EXPECT_EQ(contrast_alpha(0.25, 1e300, 1e-10, 16), 1.0);
  for (double bad : {kNaN, 0.0, -1.0}) {
    EXPECT_THROW(contrast_alpha(0.5, bad, 0.5, 16), std::invalid_argument);
    EXPECT_THROW(contrast_alpha(0.5, 1.0, bad, 16), std::invalid_argument);
    EXPECT_THROW(contrast_alpha(bad, 1.0, 0.5, 16), std::invalid_argument);
  }
  EXPECT_THROW(contrast_alpha(0.5, 1.0, 0.5, kNaN), std::invalid_argument);
  EXPECT_THROW(contrast_alpha(0.5, 1.0, 0.5, 0.999), std::invalid_argument);
}

TEST(NumericalStress, Eq1AndBlur) {
  for (double n : kNs) {
    for (double ls : log_sweep(1e-12, 1.0, 4)) {
      for (double lb : log_sweep(1e-12, 1.0, 4)) {
        const double l = combined_lambda(ls, lb, n);
        ASSERT_GE(l, 1.0 / n);
        ASSERT_LE(l, 1.0);
      }
    }
  }
  for (double h : kHs) {
    for (double blur : log_sweep(1e-9, 1e12, 4)) {
      const double l = lambda_blur(blur, h);
      ASSERT_TRUE(std::isfinite(l) && l > 0.0 && l <= 1.0) << blur << " " << h;
    }
    EXPECT_EQ(lambda_blur(BlurAmounts{1e300, 1e300, 1.0}, h) >= 0.0, true);  // hypot: no inf
  }
  EXPECT_THROW(combined_lambda(kNaN, 1.0, 10), std::invalid_argument);
  EXPECT_THROW(combined_lambda(0.5, 1.5, 10), std::invalid_argument);
  EXPECT_THROW(combined_lambda(0.5, 0.5, -1), std::invalid_argument);
  EXPECT_THROW(lambda_blur(kNaN, 0.5), std::invalid_argument);
}

}  // namespace
}  // namespace thicket::stochastic
