// Contrast preservation (section 3.4): averaging fewer, larger elements per pixel raises the
// pixel variance (Eq 10), so kept elements' colours are pulled toward their group's mean.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace thicket::stochastic {

using Color = std::array<float, 3>;

// The range of a colour read from any input (a mesh's, a material's, an element file's): linear
// RGB albedo, finite and in [0, kMaxColor]. Above 1 is not physical but renders as given; the
// bound keeps Eq 13's sums and the renderer's products far from float overflow (a colour of
// 1e300 in a file would otherwise reach the image as infinity or NaN).
constexpr float kMaxColor = 1e6f;
inline bool valid_color_component(float c) { return c >= 0.f && c <= kMaxColor; }

// Eq 23: alpha = sqrt( min(lambda*k1/b, k_max) / min(k1/b, k_max) ).
//   k1: elements per pixel at b = 1 (unsimplified); b = B/B0; k_max: the most visible elements a
//   pixel can average (the renderer's samples per pixel). With k_max = +inf this is Eq 22,
//   alpha = sqrt(lambda). Returns 1 for b >= 1 (no simplification there). Throws
//   std::invalid_argument for lambda outside (0, 1], k1 <= 0, b <= 0 or k_max < 1.
double contrast_alpha(double lambda, double k1, double b, double k_max);

// Eq 13: c' = c_mean + alpha * (c - c_mean), which scales the element colour variance by alpha^2.
inline Color correct_contrast(const Color& c, const Color& c_mean, double alpha) {
  const float a = static_cast<float>(alpha);
  return {c_mean[0] + a * (c[0] - c_mean[0]), c_mean[1] + a * (c[1] - c_mean[1]),
          c_mean[2] + a * (c[2] - c_mean[2])};
}

// Per-group colour statistics over all of an object's elements (not just the kept ones: the
// mean the kept elements are pulled toward must be the unsimplified object's mean).
struct GroupColorStatistics {
  size_t count = 0;
  Color mean{0, 0, 0};
  Color variance{0, 0, 0};  // population variance per channel
};

// groups[i] is element i's group id (0 .. group_count-1); colors has one entry per element.
// Uses Welford's update, stable for millions of elements in single-precision colours.
std::vector<GroupColorStatistics> group_color_statistics(const std::vector<Color>& colors,
                                                         const std::vector<uint32_t>& groups,
                                                         size_t group_count);

}  // namespace thicket::stochastic
