// compare() and side_by_side().

#include "render/compare.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace thicket::render {
namespace {

Image random_image(int width, int height, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.f, 0.8f);
  Image image;
  image.width = width;
  image.height = height;
  for (int i = 0; i < 3 * width * height; ++i) image.rgb.push_back(u(rng));
  return image;
}

Image offset(const Image& image, float delta) {
  Image out = image;
  for (float& v : out.rgb) v += delta;
  return out;
}

TEST(Compare, IdenticalImages) {
  const Image a = random_image(20, 10, 1);
  const Comparison c = compare(a, a);
  EXPECT_EQ(c.rmse, 0.0);
  EXPECT_TRUE(std::isinf(c.psnr) && c.psnr > 0);
  EXPECT_EQ(c.pixels, 200u);
  for (const ChannelComparison& ch : c.channels) {
    EXPECT_EQ(ch.mean_a, ch.mean_b);
    EXPECT_EQ(ch.stddev_a, ch.stddev_b);
    EXPECT_EQ(ch.rmse, 0.0);
  }
}

// b = a + 0.1 everywhere: rmse 0.1, psnr 20 log10(1/0.1) = 20 dB. The float sums a + 0.1 carry
// rounding errors of up to ulp(0.9)/2 = 3e-8, hence 1e-6.
TEST(Compare, KnownOffset) {
  const Image a = random_image(20, 10, 2);
  const Image b = offset(a, 0.1f);
  const Comparison c = compare(a, b);
  EXPECT_NEAR(c.rmse, 0.1, 1e-6);
  EXPECT_NEAR(c.psnr, 20.0, 1e-4);  // d psnr / d rmse = 87 dB per unit: 1e-6 -> 1e-4 dB
  for (const ChannelComparison& ch : c.channels) {
    EXPECT_NEAR(ch.rmse, 0.1, 1e-6);
    EXPECT_NEAR(ch.mean_b - ch.mean_a, 0.1, 1e-6);
    EXPECT_NEAR(ch.stddev_a, ch.stddev_b, 1e-6);
  }
  // Only the red channel off by 0.3: rmse over all channels = sqrt(0.09 / 3).
  Image r = a;
  for (size_t i = 0; i < r.rgb.size(); i += 3) r.rgb[i] += 0.3f;
  const Comparison cr = compare(a, r);
  EXPECT_NEAR(cr.rmse, std::sqrt(0.09 / 3), 1e-6);
  EXPECT_NEAR(cr.channels[0].rmse, 0.3, 1e-6);
  EXPECT_EQ(cr.channels[1].rmse, 0.0);
}

// Red alternating 0 and 1: mean 0.5, population stddev 0.5.
TEST(Compare, KnownStatistics) {
  Image a;
  a.width = 4;
  a.height = 1;
  a.rgb = {0, 0.2f, 0, 1, 0.2f, 0, 0, 0.2f, 0, 1, 0.2f, 0};
  const Comparison c = compare(a, a);
  EXPECT_NEAR(c.channels[0].mean_a, 0.5, 1e-12);
  EXPECT_NEAR(c.channels[0].stddev_a, 0.5, 1e-12);
  EXPECT_NEAR(c.channels[1].mean_a, 0.2, 1e-7);
  EXPECT_NEAR(c.channels[1].stddev_a, 0.0, 1e-7);
}

TEST(Compare, MaskSelectsPixels) {
  const Image a = random_image(10, 10, 3);
  Image b = a;
  std::vector<uint8_t> changed(100, 0), unchanged(100, 1);
  for (int p = 0; p < 100; p += 3) {
    for (int c = 0; c < 3; ++c) b.rgb[3 * p + c] += 0.25f;
    changed[p] = 1;
    unchanged[p] = 0;
  }
  const Comparison on_changed = compare(a, b, &changed);
  EXPECT_EQ(on_changed.pixels, 34u);
  EXPECT_NEAR(on_changed.rmse, 0.25, 1e-6);
  const Comparison on_unchanged = compare(a, b, &unchanged);
  EXPECT_EQ(on_unchanged.pixels, 66u);
  EXPECT_EQ(on_unchanged.rmse, 0.0);
  EXPECT_TRUE(std::isinf(on_unchanged.psnr));
  const Comparison all = compare(a, b);
  EXPECT_NEAR(all.rmse, std::sqrt(34 * 0.0625 / 100), 1e-6);

  const std::vector<uint8_t> none(100, 0);
  const Comparison empty = compare(a, b, &none);
  EXPECT_EQ(empty.pixels, 0u);
  EXPECT_EQ(empty.rmse, 0.0);
}

// Two independent implementations of the same statistics: OIIO's (no mask) and the masked loop
// with every pixel selected. Both sum in double, but OIIO forms each difference a - b in float
// (relative rounding 6e-8 per value), so errors agree to ~1e-8 relative and means exactly up to
// summation order.
TEST(Compare, MaskedAndUnmaskedPathsAgree) {
  const Image a = random_image(31, 17, 4);
  const Image b = random_image(31, 17, 5);
  const std::vector<uint8_t> everything(31 * 17, 1);
  const Comparison x = compare(a, b), y = compare(a, b, &everything);
  EXPECT_EQ(x.pixels, y.pixels);
  EXPECT_NEAR(x.rmse, y.rmse, 1e-8 * y.rmse);
  EXPECT_NEAR(x.psnr, y.psnr, 1e-6);  // 8.7 dB per unit of relative rmse error
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(x.channels[c].mean_a, y.channels[c].mean_a, 1e-12);
    EXPECT_NEAR(x.channels[c].mean_b, y.channels[c].mean_b, 1e-12);
    EXPECT_NEAR(x.channels[c].stddev_a, y.channels[c].stddev_a, 1e-9);
    EXPECT_NEAR(x.channels[c].stddev_b, y.channels[c].stddev_b, 1e-9);
    EXPECT_NEAR(x.channels[c].rmse, y.channels[c].rmse, 1e-8 * y.channels[c].rmse);
  }
  EXPECT_GT(x.rmse, 0.1);  // the images really differ
}

TEST(Compare, InvalidInput) {
  const Image a = random_image(4, 4, 6), b = random_image(4, 5, 7);
  EXPECT_THROW(compare(a, b), std::invalid_argument);
  const std::vector<uint8_t> short_mask(15, 1);
  EXPECT_THROW(compare(a, a, &short_mask), std::invalid_argument);
  Image nan = a;
  nan.rgb[5] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(compare(a, nan), std::invalid_argument);
}

TEST(SideBySide, LaysImagesOutLeftToRight) {
  Image a = random_image(3, 2, 8), b = random_image(5, 2, 9);
  a.alpha = {1, 1, 1, 0.5f, 0.5f, 0.5f};
  const Image sheet = side_by_side({&a, &b}, 2);
  EXPECT_EQ(sheet.width, 3 + 2 + 5);
  EXPECT_EQ(sheet.height, 2);
  for (int y = 0; y < 2; ++y) {
    for (int c = 0; c < 3; ++c) {
      EXPECT_EQ(sheet.rgb[3 * (y * 10 + 1) + c], a.rgb[3 * (y * 3 + 1) + c]);
      EXPECT_EQ(sheet.rgb[3 * (y * 10 + 3) + c], 0.f);  // gap
      EXPECT_EQ(sheet.rgb[3 * (y * 10 + 5 + 4) + c], b.rgb[3 * (y * 5 + 4) + c]);
    }
    EXPECT_EQ(sheet.alpha[y * 10 + 3], 0.f);
    EXPECT_EQ(sheet.alpha[y * 10 + 7], 1.f);  // b has no alpha: treated as opaque
  }
  EXPECT_EQ(sheet.alpha[10 + 2], 0.5f);
  EXPECT_THROW(side_by_side({&a, &b}, -1), std::invalid_argument);
  const Image c = random_image(3, 3, 10);
  EXPECT_THROW(side_by_side({&a, &c}), std::invalid_argument);
  EXPECT_EQ(side_by_side({}).width, 0);
}

}  // namespace
}  // namespace thicket::render
