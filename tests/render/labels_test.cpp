// labelled_side_by_side(): the images untouched under a band that carries each label over its own
// image.
#include "render/labels.h"

#include <gtest/gtest.h>

#include <stdexcept>

#include "render/compare.h"

namespace thicket::render {
namespace {

Image flat_image(int w, int h, float value) {
  Image im;
  im.width = w;
  im.height = h;
  im.rgb.assign(3 * static_cast<size_t>(w) * h, value);
  im.alpha.assign(static_cast<size_t>(w) * h, 1.f);
  return im;
}

// Bright pixels (text) in the band's columns [x0, x1).
int text_pixels(const Image& sheet, int band, int x0, int x1) {
  int n = 0;
  for (int y = 0; y < band; ++y) {
    for (int x = x0; x < x1; ++x)
      n += sheet.rgb[3 * (static_cast<size_t>(y) * sheet.width + x)] > 0.5f;
  }
  return n;
}

TEST(Labels, EachLabelIsWrittenOverItsImage) {
  const Image a = flat_image(120, 30, 0.3f), b = flat_image(100, 30, 0.6f);
  const int band = 20, gap = 4;
  const Image sheet = labelled_side_by_side({&a, &b}, {"full", "simplified 0.0123"}, gap, band);
  const Image plain = side_by_side({&a, &b}, gap);
  ASSERT_EQ(sheet.width, plain.width);
  ASSERT_EQ(sheet.height, plain.height + band);
  // Below the band, the sheet is side_by_side's, value for value.
  const size_t top = static_cast<size_t>(band) * sheet.width;
  EXPECT_TRUE(std::equal(plain.rgb.begin(), plain.rgb.end(), sheet.rgb.begin() + 3 * top));
  EXPECT_TRUE(std::equal(plain.alpha.begin(), plain.alpha.end(), sheet.alpha.begin() + top));
  // Text in both columns: "full" at 13 px covers some tens of pixels, the longer label more;
  // a band without text has none brighter than its background (0.02).
  const int left = text_pixels(sheet, band, 0, a.width);
  const int right = text_pixels(sheet, band, a.width + gap, sheet.width);
  EXPECT_GT(left, 20);
  EXPECT_GT(right, left);
  EXPECT_EQ(text_pixels(labelled_side_by_side({&a}, {""}, gap, band), band, 0, a.width), 0);
}

TEST(Labels, TextStopsAtItsImagesEdge) {
  const Image a = flat_image(30, 20, 0.f), b = flat_image(60, 20, 0.f);
  const Image sheet =
      labelled_side_by_side({&a, &b}, {"a label far longer than its image", ""}, 4, 20);
  EXPECT_GT(text_pixels(sheet, 20, 0, 30), 0);
  EXPECT_EQ(text_pixels(sheet, 20, 30, sheet.width), 0);
}

TEST(Labels, InvalidArguments) {
  const Image a = flat_image(10, 10, 0.f);
  EXPECT_THROW(labelled_side_by_side({&a}, {}), std::invalid_argument);
  EXPECT_THROW(labelled_side_by_side({&a}, {"x"}, 4, 4), std::invalid_argument);
}

}  // namespace
}  // namespace thicket::render
