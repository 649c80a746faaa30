#include "stochastic/silhouette.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace thicket::stochastic {

SilhouetteGeometry SilhouetteGeometry::of(const Aggregate& a) {
  SilhouetteGeometry g{a.positions.data(),
                       a.indices.data(),
                       a.triangle_count(),
                       a.curve_basis,
                       a.curve_points.data(),
                       a.curve_indices.data(),
                       a.has_curves() ? a.curve_segment_count() : 0};
  if (!a.texcoords.empty()) g.texcoords = a.texcoords.data();
  return g;
}

SilhouetteGeometry SilhouetteGeometry::of(const SimplifiedAggregate& s) {
  SilhouetteGeometry g{s.positions.data(),    s.indices.data(),      s.indices.size() / 3,
                       s.curve_basis,         s.curve_points.data(), s.curve_indices.data(),
                       s.curve_indices.size()};
  if (!s.texcoords.empty()) g.texcoords = s.texcoords.data();
  return g;
}

AxisCoverage rasterise_silhouette(const SilhouetteGeometry& g, const std::array<float, 3>& lo,
                                  const std::array<float, 3>& hi, int axis, int resolution) {
  const int u = (axis + 1) % 3, v = (axis + 2) % 3;  // the image plane's two axes
  const double u0 = lo[u], v0 = lo[v];
  const double du = std::max<double>(hi[u] - u0, 1e-30) / resolution;
  const double dv = std::max<double>(hi[v] - v0, 1e-30) / resolution;
  std::vector<unsigned char> covered(size_t(resolution) * resolution, 0);
  double projected = 0;
  // Marks the samples inside the triangle q (image-plane coordinates, scene units) that the
  // mask keeps at the texture coordinates uv (its corners', or null: no mask) and adds its area
  // to `projected`.
  auto rasterise = [&](const double(&q)[3][2], const float* const* uv) {
    double p[3][2];
    for (int k = 0; k < 3; ++k) {
      p[k][0] = (q[k][0] - u0) / du;  // in sample units: sample (i, j) sits at (i + 0.5, j + 0.5)
      p[k][1] = (q[k][1] - v0) / dv;
    }
    const double area2 =
        (p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) - (p[1][1] - p[0][1]) * (p[2][0] - p[0][0]);
    projected += 0.5 * std::abs(area2) * du * dv;
    if (area2 == 0.0) return;  // edge-on: covers no sample
    const double sign = area2 > 0 ? 1.0 : -1.0;
    const double inverse_area2 = 1.0 / std::abs(area2);  // barycentrics for the mask
    const int i0 = std::max(0, static_cast<int>(std::floor(std::min({p[0][0], p[1][0], p[2][0]}))));
    const int i1 = std::min(resolution - 1,
                            static_cast<int>(std::floor(std::max({p[0][0], p[1][0], p[2][0]}))));
    const int j0 = std::max(0, static_cast<int>(std::floor(std::min({p[0][1], p[1][1], p[2][1]}))));
    const int j1 = std::min(resolution - 1,
                            static_cast<int>(std::floor(std::max({p[0][1], p[1][1], p[2][1]}))));
    for (int j = j0; j <= j1; ++j) {
      for (int i = i0; i <= i1; ++i) {
        const double x = i + 0.5, y = j + 0.5;
        bool inside = true;
        double w[3];  // w[e] / |area2|: the barycentric of the corner opposite edge e
        for (int e = 0; e < 3 && inside; ++e) {
          const double* s0 = p[e];
          const double* s1 = p[(e + 1) % 3];
          // Half-open edges (>= on one side) so that shared edges cover a sample once.
          w[e] = sign * ((s1[0] - s0[0]) * (y - s0[1]) - (s1[1] - s0[1]) * (x - s0[0]));
          inside = w[e] > 0 || (w[e] == 0 && (s1[1] > s0[1] || (s1[1] == s0[1] && s1[0] < s0[0])));
        }
        if (inside && uv) {
          // Corner k's barycentric is the weight of the edge opposite it, (k + 1, k + 2).
          const double b[3] = {w[1] * inverse_area2, w[2] * inverse_area2, w[0] * inverse_area2};
          const float s = static_cast<float>(b[0] * uv[0][0] + b[1] * uv[1][0] + b[2] * uv[2][0]);
          const float t = static_cast<float>(b[0] * uv[0][1] + b[1] * uv[1][1] + b[2] * uv[2][1]);
          inside = g.mask->keeps(s, t);
        }
        if (inside) covered[size_t(j) * resolution + i] = 1;
      }
    }
  };
  const bool masked = g.texcoords && g.mask;
  for (size_t t = 0; t < g.triangles; ++t) {
    double q[3][2];
    const float* uv[3];
    for (int k = 0; k < 3; ++k) {
      const uint32_t vertex = g.indices[3 * t + k];
      const float* p = &g.positions[3 * size_t{vertex}];
      q[k][0] = p[u];
      q[k][1] = p[v];
      if (masked) uv[k] = &g.texcoords[2 * size_t{vertex}];
    }
    rasterise(q, masked ? uv : nullptr);
  }
  // A curve's silhouette along the axis, chord by chord (the chords of measure_curve): each
  // chord a quad as wide as twice the radius at its ends, across its projected direction. A
  // chord seen end-on has no direction and is left out (a tube's end cap, pi r^2, is ignored).
  const int chords = g.curve_basis == CurveBasis::linear ? 1 : kChordsPerCubicSegment;
  for (size_t s = 0; s < g.curve_segments; ++s) {
    const float* c = &g.curve_points[4 * size_t{g.curve_indices[s]}];
    std::array<double, 4> from = evaluate_segment(g.curve_basis, c, 0.0);
    for (int j = 1; j <= chords; ++j) {
      const std::array<double, 4> to = evaluate_segment(g.curve_basis, c, double(j) / chords);
      const double dx = to[u] - from[u], dy = to[v] - from[v];
      const double length = std::sqrt(dx * dx + dy * dy);
      if (length > 0) {
        const double nx = -dy / length, ny = dx / length;
        const double a0[2] = {from[u] + from[3] * nx, from[v] + from[3] * ny};
        const double a1[2] = {from[u] - from[3] * nx, from[v] - from[3] * ny};
        const double b0[2] = {to[u] + to[3] * nx, to[v] + to[3] * ny};
        const double b1[2] = {to[u] - to[3] * nx, to[v] - to[3] * ny};
        rasterise({{a0[0], a0[1]}, {a1[0], a1[1]}, {b1[0], b1[1]}}, nullptr);
        rasterise({{a0[0], a0[1]}, {b1[0], b1[1]}, {b0[0], b0[1]}}, nullptr);
      }
      from = to;
    }
  }
  size_t hits = 0;
  for (unsigned char c : covered) hits += c;
  return AxisCoverage{static_cast<double>(hits) * du * dv, projected};
}

}  // namespace thicket::stochastic
