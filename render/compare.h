// Image error metrics for comparing simplified renders against references.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "render/image.h"

namespace thicket::render {

// Statistics of one colour channel over the selected pixels. Standard deviations are population
// (divide by the pixel count).
struct ChannelComparison {
  double mean_a, mean_b, stddev_a, stddev_b, rmse;
};

struct Comparison {
  std::array<ChannelComparison, 3> channels;  // R, G, B
  double rmse;                                // over all three channels of the selected pixels
  double psnr;    // 20 log10(1 / rmse) dB, peak 1.0; +inf when rmse == 0
  size_t pixels;  // pixels selected; 0 means every statistic is 0 (and psnr +inf)
};

// Compares the rgb channels of a and b. mask: optional, one byte per pixel, nonzero = included.
// OIIO 2.4's own PSNR uses the image maximum as the peak, so PSNR is computed here with peak 1.0.
// Throws std::invalid_argument if the sizes differ (images, or mask vs pixel count) or if a
// selected value is not finite.
Comparison compare(const Image& a, const Image& b, const std::vector<uint8_t>* mask = nullptr);

// Side-by-side contact sheet of images with equal heights, left to right, separated by
// `gap_pixels` black, uncovered columns (alpha 0, depth +inf, id kNoObject). Channels an input
// lacks are filled as alpha 1, depth +inf, id kNoObject. Throws std::invalid_argument if heights
// differ or an image is inconsistent; an empty list gives an empty image.
Image side_by_side(const std::vector<const Image*>& images, int gap_pixels = 4);

}  // namespace thicket::render
