#include "stochastic/contrast.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "stochastic/detail_level.h"
#include "stochastic/random.h"

namespace thicket::stochastic {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

TEST(Contrast, Eq22WithoutARendererLimit) {
  for (double lambda : {1e-6, 0.01, 0.3, 1.0}) {
    EXPECT_NEAR(contrast_alpha(lambda, 1.0, 0.2, kInfinity), std::sqrt(lambda), 1e-15);
  }
}

TEST(Contrast, LargestChangeAtBEqualsK1OverKmax) {
  // Figure 10's parameters: k1 = 1, k_max = 121; lambda from Eq 2. For h < 1/2, alpha is 1 near
  // (no simplification) and far (more than k_max elements per pixel either way), and smallest
  // at b = k1/k_max.
  const double k1 = 1.0, k_max = 121.0;
  for (double h : {0.1, 0.25, 0.4}) {
    double best_b = 0, best_alpha = 2;
    for (double log_b = -6; log_b <= 0; log_b += 0.001) {
      const double b = std::pow(10.0, log_b);
      const double alpha = contrast_alpha(lambda_size(b, h), k1, b, k_max);
      if (alpha < best_alpha) best_alpha = alpha, best_b = b;
    }
    // The grid step is 0.001 decades, so the argmin is within a factor 10^0.001 of k1/k_max.
    EXPECT_NEAR(std::log10(best_b), std::log10(k1 / k_max), 0.0011) << "h=" << h;
    // Far enough that even the simplified object has k_max elements per pixel: with
    // lambda = b^p, p = log_h(1/2) < 1, that is b^(p-1) k1 >= k_max. There alpha is exactly 1.
    const double p = std::log(0.5) / std::log(h);
    const double b_far = 0.5 * std::pow(k_max / k1, 1.0 / (p - 1.0));
    EXPECT_NEAR(contrast_alpha(lambda_size(b_far, h), k1, b_far, k_max), 1.0, 1e-12);
    EXPECT_EQ(contrast_alpha(lambda_size(1.0, h), k1, 1.0, k_max), 1.0);
  }
}

TEST(Contrast, CorrectionMovesTowardTheMean) {
  const Color c{1.0f, 0.0f, 0.5f}, mean{0.5f, 0.5f, 0.5f};
  const Color out = correct_contrast(c, mean, 0.5);  // Eq 13
  EXPECT_FLOAT_EQ(out[0], 0.75f);
  EXPECT_FLOAT_EQ(out[1], 0.25f);
  EXPECT_FLOAT_EQ(out[2], 0.5f);
}

TEST(Contrast, PixelVarianceMatchesAfterCorrection) {
  // Eq 10-22 by Monte Carlo: a pixel that averages k random elements of colour variance
  // sigma^2 has variance sigma^2/k (Eq 10). Keeping lambda*k of them raises it to
  // sigma^2/(lambda k); pulling their colours toward the mean by alpha = sqrt(lambda) (Eq 22,
  // Eq 13) brings it back to sigma^2/k.
  const int k = 64, pixels = 40000;
  const double lambda = 0.125;  // 8 elements per pixel kept
  const int kept = static_cast<int>(lambda * k);
  const double alpha = contrast_alpha(lambda, k, 1.0 - 1e-12, kInfinity);
  const Color mean{0.5f, 0.5f, 0.5f};
  Random random(7);
  auto pixel_variance = [&](int count, double a) {
    double sum = 0, sum2 = 0;
    for (int p = 0; p < pixels; ++p) {
      double value = 0;
      for (int e = 0; e < count; ++e) {
        const float c = static_cast<float>(random.uniform());  // variance 1/12
        value += correct_contrast({c, c, c}, mean, a)[0];
      }
      value /= count;
      sum += value, sum2 += value * value;
    }
    const double m = sum / pixels;
    return sum2 / pixels - m * m;
  };
  const double sigma2 = 1.0 / 12.0;
  const double unsimplified = pixel_variance(k, 1.0);
  const double uncorrected = pixel_variance(kept, 1.0);
  const double corrected = pixel_variance(kept, alpha);
  // A sample variance over 40,000 pixels has relative standard error sqrt(2/40000) = 0.7 %;
  // 4 % is more than five standard errors.
  EXPECT_NEAR(unsimplified, sigma2 / k, 0.04 * sigma2 / k);
  EXPECT_NEAR(uncorrected, sigma2 / kept, 0.04 * sigma2 / kept);
  EXPECT_NEAR(corrected, unsimplified, 0.06 * sigma2 / k);
}

TEST(Contrast, GroupStatisticsAreIndependentPerGroup) {
  std::vector<Color> colors;
  std::vector<uint32_t> groups;
  for (int i = 0; i < 1000; ++i) {
    colors.push_back(i % 2 ? Color{0.1f, 0.6f, 0.1f} : Color{0.9f, 0.8f, 0.1f});
    groups.push_back(i % 2);
  }
  colors[1] = {0.3f, 0.6f, 0.1f};  // one green element differs: variance in green's red only
  const auto st = group_color_statistics(colors, groups, 2);
  EXPECT_EQ(st[0].count, 500u);
  EXPECT_FLOAT_EQ(st[0].mean[0], 0.9f);
  EXPECT_FLOAT_EQ(st[0].variance[0], 0.0f);
  EXPECT_NEAR(st[1].mean[0], 0.1 + 0.2 / 500, 1e-6);
  EXPECT_NEAR(st[1].variance[0], 0.04 * (1.0 / 500) * (499.0 / 500), 1e-7);
  EXPECT_THROW(group_color_statistics(colors, groups, 1), std::invalid_argument);
}

TEST(Contrast, RejectsInvalidParameters) {
  EXPECT_THROW(contrast_alpha(0.0, 1, 0.5, 16), std::invalid_argument);
  EXPECT_THROW(contrast_alpha(0.5, 0, 0.5, 16), std::invalid_argument);
  EXPECT_THROW(contrast_alpha(0.5, 1, 0.5, 0.5), std::invalid_argument);
  EXPECT_DOUBLE_EQ(contrast_alpha(0.5, 1, 0.5, 1), 1.0);  // k_max = 1: one element per pixel
}

}  // namespace
}  // namespace thicket::stochastic
