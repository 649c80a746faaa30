#include "stochastic/curves.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace thicket::stochastic {

uint32_t points_per_segment(CurveBasis basis) {
  switch (basis) {
    case CurveBasis::linear:
      return 2;
    case CurveBasis::bezier:
    case CurveBasis::bspline:
      return 4;
  }
  throw std::invalid_argument("unknown curve basis " +
                              std::to_string(static_cast<uint32_t>(basis)));
}

std::vector<uint32_t> chain_segments(CurveBasis basis, size_t n) {
  const uint32_t k = points_per_segment(basis);
  if (n < k || n > UINT32_MAX) {
    throw std::invalid_argument("curve chain: " + std::to_string(n) + " control points make no " +
                                "segment (a segment needs " + std::to_string(k) + ")");
  }
  std::vector<uint32_t> first;
  if (basis == CurveBasis::bezier) {
    if ((n - 1) % 3 != 0) {
      throw std::invalid_argument("curve chain: a Bezier chain has 3k + 1 control points, got " +
                                  std::to_string(n));
    }
    for (uint32_t i = 0; i + 3 < n; i += 3) first.push_back(i);
  } else {
    for (uint32_t i = 0; i + k <= n; ++i) first.push_back(i);
  }
  return first;
}

std::array<double, 4> evaluate_segment(CurveBasis basis, const float* p, double u) {
  double w[4] = {0, 0, 0, 0};
  const double v = 1.0 - u;
  switch (basis) {
    case CurveBasis::linear:
      w[0] = v, w[1] = u;
      break;
    case CurveBasis::bezier:
      w[0] = v * v * v, w[1] = 3 * u * v * v, w[2] = 3 * u * u * v, w[3] = u * u * u;
      break;
    case CurveBasis::bspline:  // uniform cubic B-spline basis functions
      w[0] = v * v * v / 6;
      w[1] = (3 * u * u * u - 6 * u * u + 4) / 6;
      w[2] = (-3 * u * u * u + 3 * u * u + 3 * u + 1) / 6;
      w[3] = u * u * u / 6;
      break;
  }
  const uint32_t k = basis == CurveBasis::linear ? 2 : 4;
  std::array<double, 4> out{0, 0, 0, 0};
  for (uint32_t i = 0; i < k; ++i) {
    for (int c = 0; c < 4; ++c) out[c] += w[i] * p[4 * i + c];
  }
  return out;
}

CurveMeasure measure_curve(CurveBasis basis, const float* points, const uint32_t* first,
                           size_t segment_count) {
  CurveMeasure m;
  const int chords = basis == CurveBasis::linear ? 1 : kChordsPerCubicSegment;
  for (size_t s = 0; s < segment_count; ++s) {
    const float* p = &points[4 * size_t{first[s]}];
    std::array<double, 4> a = evaluate_segment(basis, p, 0.0);
    for (int j = 1; j <= chords; ++j) {
      const std::array<double, 4> b = evaluate_segment(basis, p, double(j) / chords);
      const double dx = b[0] - a[0], dy = b[1] - a[1], dz = b[2] - a[2];
      const double length = std::sqrt(dx * dx + dy * dy + dz * dz);
      m.length += length;
      m.area += length * (a[3] + b[3]);  // 2 x the chord's mean radius
      a = b;
    }
  }
  return m;
}

void scale_curve(const float* in, size_t point_count, double s, float* out) {
  for (size_t i = 0; i < point_count; ++i) {
    out[4 * i] = in[4 * i];
    out[4 * i + 1] = in[4 * i + 1];
    out[4 * i + 2] = in[4 * i + 2];
    out[4 * i + 3] = static_cast<float>(s * in[4 * i + 3]);
  }
}

}  // namespace thicket::stochastic
