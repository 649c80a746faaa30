#include "render/heat_map.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace thicket::render {
namespace {

float srgb_to_linear(float v) {
  return v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f);
}

Image blank(int width, int height) {
  Image out;
  out.width = width;
  out.height = height;
  out.rgb.assign(3 * static_cast<size_t>(width) * static_cast<size_t>(height), 0.f);
  return out;
}

}  // namespace

Vec3f heat_color(float t) {
  // sRGB control points sampled from inferno at 0, 1/4, 1/2, 3/4, 1.
  static constexpr std::array<Vec3f, 5> kRamp{{{0.001f, 0.000f, 0.014f},
                                               {0.341f, 0.062f, 0.429f},
                                               {0.735f, 0.216f, 0.330f},
                                               {0.978f, 0.557f, 0.035f},
                                               {0.988f, 1.000f, 0.645f}}};
  if (std::isnan(t)) t = 0.f;
  t = std::clamp(t, 0.f, 1.f) * 4.f;
  const int i = std::min(3, static_cast<int>(t));
  const float f = t - static_cast<float>(i);
  Vec3f c;
  for (int k = 0; k < 3; ++k) {
    c[k] = srgb_to_linear((1.f - f) * kRamp[i][k] + f * kRamp[i + 1][k]);
  }
  return c;
}

Image lambda_heat_map(const Image& image) {
  const size_t pixels = static_cast<size_t>(image.width) * static_cast<size_t>(image.height);
  if (image.lambda.size() != pixels) {
    throw std::invalid_argument("lambda_heat_map: the image has no lambda channel");
  }
  Image out = blank(image.width, image.height);
  for (size_t p = 0; p < pixels; ++p) {
    const float coverage = image.alpha.size() == pixels ? image.alpha[p] : 1.f;
    const Vec3f c = heat_color(image.lambda[p]);
    for (int k = 0; k < 3; ++k) out.rgb[3 * p + k] = coverage * c[k];
  }
  return out;
}

namespace {

// Per-pixel RMS difference over R, G, B.
std::vector<float> pixel_errors(const Image& a, const Image& b) {
  const size_t pixels = static_cast<size_t>(a.width) * static_cast<size_t>(a.height);
  if (a.width != b.width || a.height != b.height || a.rgb.size() != 3 * pixels ||
      b.rgb.size() != 3 * pixels) {
    throw std::invalid_argument("error_heat_map: image sizes differ");
  }
  std::vector<float> error(pixels);
  for (size_t p = 0; p < pixels; ++p) {
    double d2 = 0;
    for (int k = 0; k < 3; ++k) {
      const double d = static_cast<double>(a.rgb[3 * p + k]) - b.rgb[3 * p + k];
      d2 += d * d;
    }
    error[p] = static_cast<float>(std::sqrt(d2 / 3));
  }
  return error;
}

float largest_finite(const std::vector<float>& values) {
  float largest = 0.f;
  for (float v : values) {
    if (std::isfinite(v)) largest = std::max(largest, v);
  }
  return largest;
}

}  // namespace

float largest_pixel_error(const Image& a, const Image& b) {
  return largest_finite(pixel_errors(a, b));
}

Image error_heat_map(const Image& a, const Image& b, float max_error) {
  const std::vector<float> error = pixel_errors(a, b);
  const float scale = max_error > 0.f ? max_error : largest_finite(error);
  Image out = blank(a.width, a.height);
  for (size_t p = 0; p < error.size(); ++p) {
    const Vec3f c = heat_color(scale > 0.f ? error[p] / scale : 0.f);
    for (int k = 0; k < 3; ++k) out.rgb[3 * p + k] = c[k];
  }
  return out;
}

}  // namespace thicket::render
