#include "stochastic/statistics.h"

#include <algorithm>
#include <cmath>
#include <limits>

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

}  // namespace thicket::stochastic
