#include "stochastic/priority_order.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <utility>

#include "stochastic/random.h"

namespace thicket::stochastic {

std::vector<uint32_t> random_priority_order(size_t n, uint64_t seed) {
  if (n > UINT32_MAX) throw std::invalid_argument("random_priority_order: more than 2^32 elements");
  std::vector<uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  Random random(seed);
  for (size_t i = n; i > 1; --i) {
    std::swap(order[i - 1], order[random.below(i)]);
  }
  return order;
}

namespace {

// Position decides first: 16 bits per axis interleaved (48 bits) as the key's high part, so
// the coarse levels of the bisection, the ones that short prefixes see, split space. Normal and
// colour (5 bits each, interleaved, 15 bits) order the elements within the finest cells, which
// is where elements at the same place differ. 63 bits in all.
constexpr int kPositionBits = 16;
constexpr int kAttributeBits = 5;

uint32_t quantize(float x, int bits) {
  const float clamped = std::isfinite(x) ? std::clamp(x, 0.0f, 1.0f) : 0.0f;
  return std::min<uint32_t>(static_cast<uint32_t>(clamped * static_cast<float>(1u << bits)),
                            (1u << bits) - 1);
}

uint64_t morton_key(const StratificationFeatures& f) {
  uint64_t key = 0;
  uint32_t q[6];
  for (int d = 0; d < 3; ++d) q[d] = quantize(f[d], kPositionBits);
  for (int d = 3; d < 6; ++d) q[d] = quantize(f[d], kAttributeBits);
  for (int b = kPositionBits - 1; b >= 0; --b) {
    for (int d = 0; d < 3; ++d) key = (key << 1) | ((q[d] >> b) & 1u);
  }
  for (int b = kAttributeBits - 1; b >= 0; --b) {
    for (int d = 3; d < 6; ++d) key = (key << 1) | ((q[d] >> b) & 1u);
  }
  return key;
}

// Assigns priority keys to sorted[lo, hi): bit `level` of the key says which half of the range
// an element is in, flipped by the node's random bit, so that sorting by key (least significant
// bit = top level) alternates between the halves at every level: a scrambled bit reversal.
void bisect(const std::vector<uint32_t>& sorted, size_t lo, size_t hi, int level, uint64_t key,
            uint64_t node, std::vector<uint64_t>& keys) {
  if (hi - lo == 1) {
    keys[sorted[lo]] = key;
    return;
  }
  uint64_t state = node;
  const uint64_t flip = splitmix64(state) & 1u;
  const size_t mid = lo + (hi - lo) / 2;
  bisect(sorted, lo, mid, level + 1, key | (flip << level), 2 * node + 1, keys);
  bisect(sorted, mid, hi, level + 1, key | ((flip ^ 1u) << level), 2 * node + 2, keys);
}

}  // namespace

std::vector<uint32_t> stratified_priority_order(const std::vector<StratificationFeatures>& f,
                                                uint64_t seed) {
  const size_t n = f.size();
  if (n > UINT32_MAX) {
    throw std::invalid_argument("stratified_priority_order: more than 2^32 elements");
  }
  std::vector<uint64_t> morton(n);
  for (size_t i = 0; i < n; ++i) morton[i] = morton_key(f[i]);
  std::vector<uint32_t> sorted(n);
  std::iota(sorted.begin(), sorted.end(), 0u);
  std::sort(sorted.begin(), sorted.end(), [&](uint32_t a, uint32_t b) {
    return morton[a] != morton[b] ? morton[a] < morton[b] : a < b;
  });
  if (n == 0) return sorted;
  // Depth <= 32 levels for n <= 2^32, so the keys fit in 64 bits; distinct leaves differ in
  // the bit of the level where their paths split, so the keys are distinct.
  std::vector<uint64_t> keys(n);
  uint64_t root = seed;
  bisect(sorted, 0, n, 0, 0, splitmix64(root), keys);
  std::vector<uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return keys[a] < keys[b]; });
  return order;
}

std::vector<StratificationFeatures> stratification_features(const Aggregate& a) {
  const size_t n = a.element_count();
  std::vector<StratificationFeatures> out(n);
  constexpr float kInf = std::numeric_limits<float>::infinity();
  float lo[3] = {kInf, kInf, kInf}, hi[3] = {-kInf, -kInf, -kInf};
  float lum_lo = kInf, lum_hi = -kInf;
  std::vector<float> luminance(n);
  for (size_t e = 0; e < n; ++e) {
    const bool curve = a.is_curve(e);
    // The centroid: of the vertices, or of a curve's control points.
    const uint32_t v0 = curve ? a.curve_point_offsets[e] : a.vertex_offsets[e];
    const uint32_t v1 = curve ? a.curve_point_offsets[e + 1] : a.vertex_offsets[e + 1];
    const float* points = curve ? a.curve_points.data() : a.positions.data();
    const size_t stride = curve ? 4 : 3;
    double c[3] = {0, 0, 0};
    for (uint32_t v = v0; v < v1; ++v) {
      for (int k = 0; k < 3; ++k) c[k] += points[stride * v + k];
    }
    for (int k = 0; k < 3; ++k) {
      out[e][k] = static_cast<float>(c[k] / std::max<double>(1, v1 - v0));
      lo[k] = std::min(lo[k], out[e][k]);
      hi[k] = std::max(hi[k], out[e][k]);
    }
    double normal[3] = {0, 1, 0};
    if (curve) {
      // A curve has no normal; its direction (first to last control point) plays the part,
      // folded the same way: a hair's orientation is what makes two hairs at one place alike.
      const float* p0 = &a.curve_points[4 * size_t{v0}];
      const float* p1 = &a.curve_points[4 * (size_t{v1} - 1)];
      const double d[3] = {double{p1[0]} - p0[0], double{p1[1]} - p0[1], double{p1[2]} - p0[2]};
      const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      if (len > 0) {
        const double sign = d[1] < 0 ? -1.0 : 1.0;
        for (int k = 0; k < 3; ++k) normal[k] = sign * d[k] / len;
      }
    } else if (a.triangle_offsets[e + 1] > a.triangle_offsets[e]) {
      const uint32_t* t = &a.indices[3 * size_t{a.triangle_offsets[e]}];
      const float* p0 = &a.positions[3 * size_t{t[0]}];
      const float* p1 = &a.positions[3 * size_t{t[1]}];
      const float* p2 = &a.positions[3 * size_t{t[2]}];
      const double u[3] = {double{p1[0]} - p0[0], double{p1[1]} - p0[1], double{p1[2]} - p0[2]};
      const double w[3] = {double{p2[0]} - p0[0], double{p2[1]} - p0[1], double{p2[2]} - p0[2]};
      const double cr[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2],
                            u[0] * w[1] - u[1] * w[0]};
      const double len = std::sqrt(cr[0] * cr[0] + cr[1] * cr[1] + cr[2] * cr[2]);
      if (len > 0) {
        const double sign = cr[1] < 0 ? -1.0 : 1.0;  // two-sided: fold onto n_y >= 0
        for (int k = 0; k < 3; ++k) normal[k] = sign * cr[k] / len;
      }
    }
    out[e][3] = static_cast<float>(0.5 * (normal[0] + 1.0));
    out[e][4] = static_cast<float>(0.5 * (normal[2] + 1.0));
    const Color& col = a.colors[e];
    luminance[e] = 0.2126f * col[0] + 0.7152f * col[1] + 0.0722f * col[2];
    lum_lo = std::min(lum_lo, luminance[e]);
    lum_hi = std::max(lum_hi, luminance[e]);
  }
  for (size_t e = 0; e < n; ++e) {
    for (int k = 0; k < 3; ++k) {
      out[e][k] = hi[k] > lo[k] ? (out[e][k] - lo[k]) / (hi[k] - lo[k]) : 0.5f;
    }
    out[e][5] = lum_hi > lum_lo ? (luminance[e] - lum_lo) / (lum_hi - lum_lo) : 0.5f;
  }
  return out;
}

std::vector<uint32_t> stratified_priority_order(const Aggregate& a, uint64_t seed) {
  return stratified_priority_order(stratification_features(a), seed);
}

}  // namespace thicket::stochastic
