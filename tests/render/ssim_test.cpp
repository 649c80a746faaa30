// SSIM (Wang et al. 2004) against values computed by hand from the paper's definitions, and the
// region and per-channel comparison built on it.

#include "render/ssim.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "render/compare.h"

namespace thicket::render {
namespace {

constexpr double kC1 = 1e-4, kC2 = 9e-4;  // (0.01 L)^2, (0.03 L)^2 with L = 1

// Sum over the 11 x 11 window of w(x, y) (-1)^(x + y), w the normalised Gaussian (sigma 1.5):
// separable, so it is the square of the 1-D alternating sum. This is what a window's mean sees of
// a +-1 checkerboard (with the sign of the centre pixel); about 2e-10, so the local means are
// almost exactly the checkerboard's midpoint.
double checker_leak() {
  double sum = 0, alternating = 0;
  for (int k = -5; k <= 5; ++k) {
    const double w = std::exp(-k * k / (2 * 1.5 * 1.5));
    sum += w;
    alternating += (k % 2 == 0 ? 1 : -1) * w;
  }
  return (alternating / sum) * (alternating / sum);
}

// a = m + d s, b = m + k d s, s = (-1)^(x + y): the hand-computed SSIM at a pixel whose window
// sees the checkerboard with leak g (signed). With sum(w s) = g and s^2 = 1:
//   mu_a = m + d g, mu_b = m + k d g, sigma_a^2 = d^2 (1 - g^2), sigma_b^2 = k^2 d^2 (1 - g^2),
//   sigma_ab = k d^2 (1 - g^2).
double checker_ssim(double m, double d, double k, double g) {
  const double mu_a = m + d * g, mu_b = m + k * d * g, v = d * d * (1 - g * g);
  return ((2 * mu_a * mu_b + kC1) * (2 * k * v + kC2)) /
         ((mu_a * mu_a + mu_b * mu_b + kC1) * (v + k * k * v + kC2));
}

std::vector<float> checker(int w, int h, float m, float d) {
  std::vector<float> p(static_cast<size_t>(w) * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) p[y * w + x] = m + ((x + y) % 2 == 0 ? d : -d);
  return p;
}

// The mean over the 'valid' window centres of a 32 x 24 image: the centres alternate between
// leak +g and -g, equally often (22 x 14 centres, an even count).
double expected_mean(double m, double d, double k) {
  const double g = checker_leak();
  return 0.5 * (checker_ssim(m, d, k, g) + checker_ssim(m, d, k, -g));
}

TEST(Ssim, IdenticalImagesGiveExactlyOne) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(0.f, 1.f);
  std::vector<float> a(40 * 30);
  for (float& v : a) v = u(rng);
  EXPECT_EQ(mean_ssim(a, a, 40, 30), 1.0);
  EXPECT_EQ(mean_ssim(std::vector<float>(5 * 4, 0.3f), std::vector<float>(5 * 4, 0.3f), 5, 4),
            1.0);  // smaller than the window: clipped windows, still exactly 1
}

TEST(Ssim, ConstantImagesCompareOnlyLuminance) {
  // No variance: the contrast-structure term is (0 + C2) / (0 + C2) = 1 and SSIM is the
  // luminance term (2 mu_a mu_b + C1) / (mu_a^2 + mu_b^2 + C1) = 0.6001 / 0.6101.
  const std::vector<float> a(32 * 24, 0.5f), b(32 * 24, 0.6f);
  // The values as stored (0.6f is 0.6 to 1.6e-8); then 1e-12: E[a^2] - mu^2 of a constant cancels
  // to ~1e-17, against C2 = 9e-4.
  const double mu_a = 0.5f, mu_b = 0.6f;
  const double hand = (2 * mu_a * mu_b + kC1) / (mu_a * mu_a + mu_b * mu_b + kC1);
  EXPECT_NEAR(hand, 0.6001 / 0.6101, 1e-7);
  EXPECT_NEAR(mean_ssim(a, b, 32, 24), hand, 1e-12);
}

TEST(Ssim, InvertedCheckerboardMatchesHandValue) {
  // b = m - d s: perfectly anti-correlated structure. (C2 - 2 d^2) / (C2 + 2 d^2) = -0.9139 to
  // within the leak's effect (~1e-10).
  const std::vector<float> a = checker(32, 24, 0.5f, 0.1f), b = checker(32, 24, 0.5f, -0.1f);
  const double hand = expected_mean(0.5, 0.1, -1.0);
  EXPECT_NEAR(hand, (9e-4 - 0.02) / (9e-4 + 0.02), 1e-8);
  // 1e-6: the images are floats (0.6f, 0.4f), whose rounding (~1e-8 relative) moves the value by
  // about 1e-7.
  EXPECT_NEAR(mean_ssim(a, b, 32, 24), hand, 1e-6);
}

TEST(Ssim, ContrastChangeMatchesHandValue) {
  // b = m + k d s with k = 0.5: (2 k d^2 + C2) / ((1 + k^2) d^2 + C2) = 0.01090 / 0.01340.
  const std::vector<float> a = checker(32, 24, 0.4f, 0.1f), b = checker(32, 24, 0.4f, 0.05f);
  const double hand = expected_mean(0.4, 0.1, 0.5);
  EXPECT_NEAR(hand, 0.0109 / 0.0134, 1e-8);
  EXPECT_NEAR(mean_ssim(a, b, 32, 24), hand, 1e-6);
}

Image rgb_from(const std::vector<float>& r, float g, float b, int w, int h) {
  Image image;
  image.width = w;
  image.height = h;
  for (float v : r) image.rgb.insert(image.rgb.end(), {v, g, b});
  return image;
}

TEST(Ssim, CompareReportsPerChannelAndLuminance) {
  const Image a = rgb_from(checker(32, 24, 0.5f, 0.1f), 0.3f, 0.7f, 32, 24);
  const Image b = rgb_from(checker(32, 24, 0.5f, -0.1f), 0.3f, 0.7f, 32, 24);
  const Comparison c = compare(a, b);
  EXPECT_NEAR(c.channels[0].ssim, expected_mean(0.5, 0.1, -1.0), 1e-6);
  EXPECT_EQ(c.channels[1].ssim, 1.0);
  EXPECT_EQ(c.channels[2].ssim, 1.0);
  // Luminance: midpoint 0.2126 * 0.5 + 0.7152 * 0.3 + 0.0722 * 0.7, amplitude 0.2126 * 0.1.
  const double m = 0.2126 * 0.5 + 0.7152 * 0.3 + 0.0722 * 0.7;
  EXPECT_NEAR(c.ssim, expected_mean(m, 0.2126 * 0.1, -1.0), 1e-6);
  // Per-channel PSNR: R differs by 0.2 everywhere (RMSE 0.2, 13.98 dB), G and B not at all.
  EXPECT_NEAR(c.channels[0].psnr, 20 * std::log10(1 / 0.2), 1e-5);
  EXPECT_TRUE(std::isinf(c.channels[1].psnr));
  // An all-ones mask selects every window centre: the same SSIM as no mask.
  const std::vector<uint8_t> all(32 * 24, 1);
  EXPECT_NEAR(compare(a, b, &all).ssim, c.ssim, 1e-12);
}

TEST(Ssim, RegionComparesTheCrop) {
  std::mt19937 rng(8);
  std::uniform_real_distribution<float> u(0.f, 1.f);
  Image a, b;
  a.width = b.width = 30;
  a.height = b.height = 20;
  for (int i = 0; i < 3 * 600; ++i) {
    a.rgb.push_back(u(rng));
    b.rgb.push_back(a.rgb.back() + 0.1f * u(rng));
  }
  const Region r{4, 3, 25, 19};
  const Comparison in_region = compare(a, b, r);
  const Comparison cropped = compare(crop(a, r), crop(b, r));
  EXPECT_EQ(in_region.pixels, 21u * 16u);
  EXPECT_EQ(in_region.rmse, cropped.rmse);
  EXPECT_EQ(in_region.ssim, cropped.ssim);
  EXPECT_EQ(in_region.channels[2].mean_b, cropped.channels[2].mean_b);
  // The region changes the answer (the crop leaves out pixels with their own errors).
  EXPECT_NE(in_region.rmse, compare(a, b).rmse);
  EXPECT_THROW(compare(a, b, Region{0, 0, 31, 5}), std::invalid_argument);
  EXPECT_THROW(compare(a, b, Region{5, 5, 5, 9}), std::invalid_argument);  // empty
  EXPECT_THROW(compare(a, b, Region{-1, 0, 3, 3}), std::invalid_argument);
}

}  // namespace
}  // namespace thicket::render
