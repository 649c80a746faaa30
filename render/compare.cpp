// Image comparison. The unmasked case uses OpenImageIO's ImageBufAlgo (sub + computePixelStats,
// whose double-precision sums give means, variances and squared errors per channel); a mask has no
// equivalent there (an ROI is a rectangle), so masked statistics are accumulated by hand with the
// same definitions. A test checks that the two paths agree for an all-ones mask.

#include "render/compare.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "render/ssim.h"

namespace thicket::render {
namespace {

size_t pixel_count(const Image& image) {
  return static_cast<size_t>(std::max(image.width, 0)) *
         static_cast<size_t>(std::max(image.height, 0));
}

void require(bool ok, const char* message) {
  if (!ok) throw std::invalid_argument(std::string("compare: ") + message);
}

// Per-channel sums over the selected pixels, in double.
struct Sums {
  double n = 0;
  double a[3] = {0, 0, 0}, a2[3] = {0, 0, 0}, b[3] = {0, 0, 0}, b2[3] = {0, 0, 0};
  double d2[3] = {0, 0, 0};  // squared differences
};

Sums sums_with_oiio(const Image& a, const Image& b) {
  const OIIO::ImageSpec spec(a.width, a.height, 3, OIIO::TypeDesc::FLOAT);
  // ImageBuf wraps the caller's memory without copying; none of the calls below write to it.
  const OIIO::ImageBuf buf_a(spec, const_cast<float*>(a.rgb.data()));
  const OIIO::ImageBuf buf_b(spec, const_cast<float*>(b.rgb.data()));
  const OIIO::ImageBuf diff = OIIO::ImageBufAlgo::sub(buf_a, buf_b);
  const OIIO::ImageBufAlgo::PixelStats sa = OIIO::ImageBufAlgo::computePixelStats(buf_a);
  const OIIO::ImageBufAlgo::PixelStats sb = OIIO::ImageBufAlgo::computePixelStats(buf_b);
  const OIIO::ImageBufAlgo::PixelStats sd = OIIO::ImageBufAlgo::computePixelStats(diff);
  if (diff.has_error() || sa.sum.size() != 3 || sb.sum.size() != 3 || sd.sum2.size() != 3) {
    throw std::runtime_error("compare: OpenImageIO failed: " + diff.geterror() + OIIO::geterror());
  }
  Sums s;
  s.n = static_cast<double>(pixel_count(a));
  for (int c = 0; c < 3; ++c) {
    s.a[c] = sa.sum[c];
    s.a2[c] = sa.sum2[c];
    s.b[c] = sb.sum[c];
    s.b2[c] = sb.sum2[c];
    s.d2[c] = sd.sum2[c];
  }
  return s;
}

Sums sums_by_hand(const Image& a, const Image& b, const std::vector<uint8_t>& mask) {
  Sums s;
  for (size_t p = 0; p < mask.size(); ++p) {
    if (!mask[p]) continue;
    s.n += 1;
    for (int c = 0; c < 3; ++c) {
      const double va = a.rgb[3 * p + c], vb = b.rgb[3 * p + c];
      s.a[c] += va;
      s.a2[c] += va * va;
      s.b[c] += vb;
      s.b2[c] += vb * vb;
      s.d2[c] += (va - vb) * (va - vb);
    }
  }
  return s;
}

// One plane of the image: channel 0-2, or 3 for the Rec. 709 luminance.
std::vector<float> plane(const Image& image, int channel) {
  const size_t pixels = image.rgb.size() / 3;
  std::vector<float> out(pixels);
  for (size_t p = 0; p < pixels; ++p) {
    const float* c = &image.rgb[3 * p];
    out[p] = channel < 3 ? c[channel] : 0.2126f * c[0] + 0.7152f * c[1] + 0.0722f * c[2];
  }
  return out;
}

// mean_ssim, restricted to window centres the mask selects.
double masked_ssim(const std::vector<float>& a, const std::vector<float>& b, int width, int height,
                   const std::vector<uint8_t>& mask) {
  const std::vector<double> map = ssim_map(a, b, width, height);
  const int margin = width >= 11 && height >= 11 ? 5 : 0;  // as mean_ssim
  double sum = 0;
  size_t count = 0;
  for (int y = margin; y < height - margin; ++y) {
    for (int x = margin; x < width - margin; ++x) {
      const size_t p = static_cast<size_t>(y) * width + x;
      if (!mask[p]) continue;
      sum += map[p];
      ++count;
    }
  }
  return count > 0 ? sum / static_cast<double>(count) : std::numeric_limits<double>::quiet_NaN();
}

double psnr_of(double rmse) {
  return rmse > 0 ? 20.0 * std::log10(1.0 / rmse) : std::numeric_limits<double>::infinity();
}

double population_stddev(double sum, double sum2, double n) {
  const double mean = sum / n;
  return std::sqrt(std::max(0.0, sum2 / n - mean * mean));  // clamp: rounding can go below 0
}

}  // namespace

Comparison compare(const Image& a, const Image& b, const std::vector<uint8_t>* mask) {
  require(a.width == b.width && a.height == b.height, "image sizes differ");
  const size_t pixels = pixel_count(a);
  require(a.rgb.size() == 3 * pixels && b.rgb.size() == 3 * pixels,
          "rgb must hold 3 floats per pixel");
  require(!mask || mask->size() == pixels, "mask must hold one byte per pixel");
  for (size_t p = 0; p < pixels; ++p) {
    if (mask && !(*mask)[p]) continue;
    for (int c = 0; c < 3; ++c) {
      require(std::isfinite(a.rgb[3 * p + c]) && std::isfinite(b.rgb[3 * p + c]),
              "selected pixels must be finite");
    }
  }

  Comparison result{};
  const Sums s = pixels == 0 ? Sums{} : mask ? sums_by_hand(a, b, *mask) : sums_with_oiio(a, b);
  result.pixels = static_cast<size_t>(s.n);
  if (result.pixels == 0) {
    result.psnr = std::numeric_limits<double>::infinity();
    for (ChannelComparison& ch : result.channels) ch.psnr = result.psnr;
    return result;
  }
  double total_d2 = 0;
  for (int c = 0; c < 3; ++c) {
    ChannelComparison& ch = result.channels[c];
    ch.mean_a = s.a[c] / s.n;
    ch.mean_b = s.b[c] / s.n;
    ch.stddev_a = population_stddev(s.a[c], s.a2[c], s.n);
    ch.stddev_b = population_stddev(s.b[c], s.b2[c], s.n);
    ch.rmse = std::sqrt(s.d2[c] / s.n);
    ch.psnr = psnr_of(ch.rmse);
    total_d2 += s.d2[c];
  }
  result.rmse = std::sqrt(total_d2 / (3 * s.n));
  result.psnr = psnr_of(result.rmse);
  for (int c = 0; c < 4; ++c) {
    const std::vector<float> pa = plane(a, c), pb = plane(b, c);
    const double value =
        mask ? masked_ssim(pa, pb, a.width, a.height, *mask) : mean_ssim(pa, pb, a.width, a.height);
    (c < 3 ? result.channels[c].ssim : result.ssim) = value;
  }
  return result;
}

bool region_inside(const Region& r, int width, int height) {
  return r.x0 >= 0 && r.y0 >= 0 && r.x0 < r.x1 && r.y0 < r.y1 && r.x1 <= width && r.y1 <= height;
}

Image crop(const Image& image, const Region& r) {
  require(region_inside(r, image.width, image.height),
          "the region is empty or not inside the image");
  const size_t pixels = pixel_count(image);
  require(image.rgb.size() == 3 * pixels, "rgb must hold 3 floats per pixel");
  Image out;
  out.width = r.x1 - r.x0;
  out.height = r.y1 - r.y0;
  auto copy_rows = [&](const auto& in, auto& dst, size_t per_pixel) {
    if (in.size() != per_pixel * pixels) return;  // an absent (or inconsistent) channel stays empty
    for (int y = r.y0; y < r.y1; ++y) {
      const auto first =
          in.begin() +
          static_cast<ptrdiff_t>(per_pixel * (static_cast<size_t>(y) * image.width + r.x0));
      dst.insert(dst.end(), first, first + static_cast<ptrdiff_t>(per_pixel * out.width));
    }
  };
  copy_rows(image.rgb, out.rgb, 3);
  copy_rows(image.alpha, out.alpha, 1);
  copy_rows(image.depth, out.depth, 1);
  copy_rows(image.object_id, out.object_id, 1);
  copy_rows(image.lambda, out.lambda, 1);
  return out;
}

Comparison compare(const Image& a, const Image& b, const Region& region) {
  require(a.width == b.width && a.height == b.height, "image sizes differ");
  return compare(crop(a, region), crop(b, region));
}

Image side_by_side(const std::vector<const Image*>& images, int gap_pixels) {
  if (images.empty()) return Image{};
  if (gap_pixels < 0) throw std::invalid_argument("side_by_side: gap_pixels must be >= 0");
  const int height = images.front()->height;
  int width = 0;
  for (const Image* image : images) {
    if (!image) throw std::invalid_argument("side_by_side: null image");
    if (image->height != height) throw std::invalid_argument("side_by_side: heights differ");
    const size_t pixels = pixel_count(*image);
    if (image->rgb.size() != 3 * pixels ||
        (!image->alpha.empty() && image->alpha.size() != pixels) ||
        (!image->depth.empty() && image->depth.size() != pixels) ||
        (!image->object_id.empty() && image->object_id.size() != pixels)) {
      throw std::invalid_argument("side_by_side: inconsistent channel sizes");
    }
    width += image->width;
  }
  width += gap_pixels * static_cast<int>(images.size() - 1);

  Image sheet;
  sheet.width = width;
  sheet.height = height;
  const size_t pixels = static_cast<size_t>(width) * static_cast<size_t>(std::max(height, 0));
  sheet.rgb.assign(3 * pixels, 0.f);
  sheet.alpha.assign(pixels, 0.f);
  sheet.depth.assign(pixels, std::numeric_limits<float>::infinity());
  sheet.object_id.assign(pixels, kNoObject);
  int x0 = 0;
  for (const Image* image : images) {
    for (int y = 0; y < height; ++y) {
      for (int x = 0; x < image->width; ++x) {
        const size_t src = static_cast<size_t>(y) * image->width + x;
        const size_t dst = static_cast<size_t>(y) * width + x0 + x;
        std::copy_n(&image->rgb[3 * src], 3, &sheet.rgb[3 * dst]);
        sheet.alpha[dst] = image->alpha.empty() ? 1.f : image->alpha[src];
        if (!image->depth.empty()) sheet.depth[dst] = image->depth[src];
        if (!image->object_id.empty()) sheet.object_id[dst] = image->object_id[src];
      }
    }
    x0 += image->width + gap_pixels;
  }
  return sheet;
}

}  // namespace thicket::render
