// SSIM by separable filtering: the five local moments (mu_a, mu_b, E[a^2], E[b^2], E[ab]) are
// Gaussian-filtered rows then columns, in double precision (sigma_a^2 = E[a^2] - mu_a^2 cancels
// badly in float on flat regions).

#include "render/ssim.h"

#include <array>
#include <cmath>
#include <stdexcept>

namespace thicket::render {
namespace {

constexpr int kRadius = 5;  // 11 x 11 window
constexpr double kSigma = 1.5;
constexpr double kC1 = 0.01 * 0.01;  // (K1 L)^2, L = 1
constexpr double kC2 = 0.03 * 0.03;  // (K2 L)^2

std::array<double, 2 * kRadius + 1> gaussian() {
  std::array<double, 2 * kRadius + 1> w{};
  double sum = 0;
  for (int k = -kRadius; k <= kRadius; ++k) {
    w[k + kRadius] = std::exp(-(k * k) / (2 * kSigma * kSigma));
    sum += w[k + kRadius];
  }
  for (double& v : w) v /= sum;
  return w;
}

// Filters `in` (width x height) along x (dx = 1) or y, clipping the window at the border and
// renormalising by the weights that remain.
std::vector<double> filter(const std::vector<double>& in, int width, int height, bool along_x) {
  static const auto w = gaussian();
  std::vector<double> out(in.size());
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      double sum = 0, weight = 0;
      for (int k = -kRadius; k <= kRadius; ++k) {
        const int xx = along_x ? x + k : x, yy = along_x ? y : y + k;
        if (xx < 0 || xx >= width || yy < 0 || yy >= height) continue;
        sum += w[k + kRadius] * in[static_cast<size_t>(yy) * width + xx];
        weight += w[k + kRadius];
      }
      out[static_cast<size_t>(y) * width + x] = sum / weight;
    }
  }
  return out;
}

std::vector<double> blur(const std::vector<double>& in, int width, int height) {
  return filter(filter(in, width, height, true), width, height, false);
}

}  // namespace

std::vector<double> ssim_map(const std::vector<float>& a, const std::vector<float>& b, int width,
                             int height) {
  if (width < 0 || height < 0 || a.size() != static_cast<size_t>(width) * height ||
      b.size() != a.size()) {
    throw std::invalid_argument("ssim: planes must both hold width x height values");
  }
  const size_t n = a.size();
  std::vector<double> va(n), vb(n), aa(n), bb(n), ab(n);
  for (size_t i = 0; i < n; ++i) {
    va[i] = a[i];
    vb[i] = b[i];
    aa[i] = va[i] * va[i];
    bb[i] = vb[i] * vb[i];
    ab[i] = va[i] * vb[i];
  }
  const std::vector<double> mu_a = blur(va, width, height), mu_b = blur(vb, width, height);
  const std::vector<double> e_aa = blur(aa, width, height), e_bb = blur(bb, width, height),
                            e_ab = blur(ab, width, height);
  std::vector<double> map(n);
  for (size_t i = 0; i < n; ++i) {
    const double var_a = e_aa[i] - mu_a[i] * mu_a[i];
    const double var_b = e_bb[i] - mu_b[i] * mu_b[i];
    const double cov = e_ab[i] - mu_a[i] * mu_b[i];
    map[i] = ((2 * mu_a[i] * mu_b[i] + kC1) * (2 * cov + kC2)) /
             ((mu_a[i] * mu_a[i] + mu_b[i] * mu_b[i] + kC1) * (var_a + var_b + kC2));
  }
  return map;
}

double mean_ssim(const std::vector<float>& a, const std::vector<float>& b, int width, int height) {
  const std::vector<double> map = ssim_map(a, b, width, height);
  if (map.empty()) return 1.0;
  const bool valid = width >= 2 * kRadius + 1 && height >= 2 * kRadius + 1;
  const int margin = valid ? kRadius : 0;
  double sum = 0;
  size_t count = 0;
  for (int y = margin; y < height - margin; ++y) {
    for (int x = margin; x < width - margin; ++x) {
      sum += map[static_cast<size_t>(y) * width + x];
      ++count;
    }
  }
  return sum / static_cast<double>(count);
}

}  // namespace thicket::render
