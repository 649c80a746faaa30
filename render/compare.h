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
  double psnr = 0;  // 20 log10(1 / rmse) dB of this channel, peak 1.0; +inf when rmse == 0
  double ssim = 0;  // mean SSIM of this channel (ssim.h); 1 for identical images
};

struct Comparison {
  std::array<ChannelComparison, 3> channels;  // R, G, B
  double rmse;                                // over all three channels of the selected pixels
  double psnr;      // 20 log10(1 / rmse) dB, peak 1.0; +inf when rmse == 0
  size_t pixels;    // pixels selected; 0 means every statistic is 0 (and psnr +inf)
  double ssim = 0;  // mean SSIM of the luminance Y = 0.2126 R + 0.7152 G + 0.0722 B (linear
                    // Rec. 709 weights); 1 for identical images
};

// A half-open pixel rectangle [x0, x1) x [y0, y1) (x right, y down from the top-left corner).
struct Region {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

// True when the region is non-empty and lies inside a width x height image.
bool region_inside(const Region& region, int width, int height);

// The pixels of `region` as an image of their own, every channel the image has.
// Throws std::invalid_argument if the region is empty or not inside the image.
Image crop(const Image& image, const Region& region);

// Compares the rgb channels of a and b. mask: optional, one byte per pixel, nonzero = included.
// OIIO 2.4's own PSNR uses the image maximum as the peak, so PSNR is computed here with peak 1.0.
// SSIM windows are centred on the selected pixels (as mean_ssim, away from the border) and read
// their unselected neighbours too; with a mask that selects no window centre, ssim is NaN.
// Throws std::invalid_argument if the sizes differ (images, or mask vs pixel count) or if a
// selected value is not finite.
Comparison compare(const Image& a, const Image& b, const std::vector<uint8_t>* mask = nullptr);

// Compares the pixels of `region` only, as if both images were cropped to it (SSIM windows stay
// inside the region). Throws std::invalid_argument as compare() does, and if the region is empty
// or not inside the images.
Comparison compare(const Image& a, const Image& b, const Region& region);

// Side-by-side contact sheet of images with equal heights, left to right, separated by
// `gap_pixels` black, uncovered columns (alpha 0, depth +inf, id kNoObject). Channels an input
// lacks are filled as alpha 1, depth +inf, id kNoObject. Throws std::invalid_argument if heights
// differ or an image is inconsistent; an empty list gives an empty image.
Image side_by_side(const std::vector<const Image*>& images, int gap_pixels = 4);

}  // namespace thicket::render
