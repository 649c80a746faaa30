#include "stochastic/statistics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace thicket::stochastic {

double AggregateStatistics::max_extent() const {
  return std::max({bounds_max[0] - bounds_min[0], bounds_max[1] - bounds_min[1],
                   bounds_max[2] - bounds_min[2], 0.f});
}

AggregateStatistics compute_statistics(const Aggregate& a) {
  validate(a);
  AggregateStatistics st;
  const size_t n = a.element_count();
  st.element_count = n;
  st.groups = group_color_statistics(a.colors, a.groups, a.group_count);
  if (n == 0) return st;

  constexpr float kInf = std::numeric_limits<float>::infinity();
  st.bounds_min = {kInf, kInf, kInf};
  st.bounds_max = {-kInf, -kInf, -kInf};
  for (size_t v = 0; v < a.positions.size() / 3; ++v) {
    for (int c = 0; c < 3; ++c) {
      st.bounds_min[c] = std::min(st.bounds_min[c], a.positions[3 * v + c]);
      st.bounds_max[c] = std::max(st.bounds_max[c], a.positions[3 * v + c]);
    }
  }
  double total_area = 0;
  for (size_t t = 0; t < a.triangle_count(); ++t) {
    const float* p0 = &a.positions[3 * size_t{a.indices[3 * t]}];
    const float* p1 = &a.positions[3 * size_t{a.indices[3 * t + 1]}];
    const float* p2 = &a.positions[3 * size_t{a.indices[3 * t + 2]}];
    const double e1[3] = {double{p1[0]} - p0[0], double{p1[1]} - p0[1], double{p1[2]} - p0[2]};
    const double e2[3] = {double{p2[0]} - p0[0], double{p2[1]} - p0[1], double{p2[2]} - p0[2]};
    const double cx = e1[1] * e2[2] - e1[2] * e2[1];
    const double cy = e1[2] * e2[0] - e1[0] * e2[2];
    const double cz = e1[0] * e2[1] - e1[1] * e2[0];
    total_area += 0.5 * std::sqrt(cx * cx + cy * cy + cz * cz);
  }
  st.mean_element_area = total_area / static_cast<double>(n);
  st.element_size = std::sqrt(st.mean_element_area);

  const double dx = st.bounds_max[0] - st.bounds_min[0];
  const double dy = st.bounds_max[1] - st.bounds_min[1];
  const double dz = st.bounds_max[2] - st.bounds_min[2];
  // A flat aggregate (a lawn seen as a sheet) has a zero side; fall back to the element size so
  // the box never has zero area.
  const double e = std::max(st.element_size, 1e-30);
  const double sx = std::max(dx, e), sy = std::max(dy, e), sz = std::max(dz, e);
  const double box_surface = 2.0 * (sx * sy + sy * sz + sz * sx);
  const double mean_projected_box = box_surface / 4.0;  // Cauchy's formula
  st.r = std::clamp(0.5 * st.mean_element_area / mean_projected_box, 0.0, 1.0);
  st.k1 = std::max(1.0, static_cast<double>(n) * st.mean_element_area / mean_projected_box);
  return st;
}

double coverage_r(const Aggregate& a, int axis, int resolution) {
  if (axis < 0 || axis > 2 || resolution < 1) {
    throw std::invalid_argument("coverage_r: axis must be 0, 1 or 2 and resolution >= 1");
  }
  const AggregateStatistics st = compute_statistics(a);  // validates, gives the bounds
  if (st.element_count == 0) return 0.0;
  const int u = (axis + 1) % 3, v = (axis + 2) % 3;  // the image plane's two axes
  const double u0 = st.bounds_min[u], v0 = st.bounds_min[v];
  const double du = std::max<double>(st.bounds_max[u] - u0, 1e-30) / resolution;
  const double dv = std::max<double>(st.bounds_max[v] - v0, 1e-30) / resolution;
  std::vector<unsigned char> covered(size_t(resolution) * resolution, 0);
  double projected = 0;
  for (size_t t = 0; t < a.triangle_count(); ++t) {
    double p[3][2];
    for (int k = 0; k < 3; ++k) {
      const float* q = &a.positions[3 * size_t{a.indices[3 * t + k]}];
      p[k][0] = (q[u] - u0) / du;  // in sample units: sample (i, j) sits at (i + 0.5, j + 0.5)
      p[k][1] = (q[v] - v0) / dv;
    }
    const double area2 = (p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) -
                         (p[1][1] - p[0][1]) * (p[2][0] - p[0][0]);
    projected += 0.5 * std::abs(area2) * du * dv;
    if (area2 == 0.0) continue;  // edge-on: covers no sample
    const double sign = area2 > 0 ? 1.0 : -1.0;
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
        for (int e = 0; e < 3 && inside; ++e) {
          const double* s0 = p[e];
          const double* s1 = p[(e + 1) % 3];
          // Half-open edges (>= on one side) so that shared edges cover a sample once.
          const double w = sign * ((s1[0] - s0[0]) * (y - s0[1]) - (s1[1] - s0[1]) * (x - s0[0]));
          inside = w > 0 || (w == 0 && (s1[1] > s0[1] || (s1[1] == s0[1] && s1[0] < s0[0])));
        }
        if (inside) covered[size_t(j) * resolution + i] = 1;
      }
    }
  }
  size_t hits = 0;
  for (unsigned char c : covered) hits += c;
  if (hits == 0) return 0.0;
  const double V = static_cast<double>(hits) * du * dv;
  const double mean_projected = projected / static_cast<double>(st.element_count);
  return std::min(1.0, mean_projected / V);  // a/V = D/N
}

}  // namespace thicket::stochastic
