#include "stochastic/element_scaling.h"

#include <algorithm>
#include <cmath>

#include "stochastic/aggregate.h"

namespace thicket::stochastic {
namespace {
double distance2(const float* p, const float* q) {
  const double dx = double{p[0]} - q[0], dy = double{p[1]} - q[1], dz = double{p[2]} - q[2];
  return dx * dx + dy * dy + dz * dz;
}

size_t farthest_from(const float* positions, size_t vertex_count, const float* from) {
  size_t best = 0;
  double best_d2 = -1;
  for (size_t v = 0; v < vertex_count; ++v) {
    const double d2 = distance2(&positions[3 * v], from);
    if (d2 > best_d2) best_d2 = d2, best = v;
  }
  return best;
}
}  // namespace

double element_length_axis(const float* positions, size_t vertex_count, double axis[3]) {
  axis[0] = axis[1] = axis[2] = 0.0;
  if (vertex_count < 2) return 0.0;
  const size_t a = farthest_from(positions, vertex_count, positions);
  const size_t b = farthest_from(positions, vertex_count, &positions[3 * a]);
  const double length = std::sqrt(distance2(&positions[3 * a], &positions[3 * b]));
  if (!(length > 0.0)) return 0.0;
  for (int c = 0; c < 3; ++c) {
    axis[c] = (double{positions[3 * b + c]} - positions[3 * a + c]) / length;
  }
  return length;
}

ElementScaling choose_scaling(const float* positions, size_t vertex_count, double area,
                              double min_elongation) {
  double axis[3];
  const double length = element_length_axis(positions, vertex_count, axis);
  if (!(length > 0.0) || !(area > 0.0)) return ElementScaling::area;
  const double width = area / length;
  return length >= min_elongation * width ? ElementScaling::width : ElementScaling::area;
}

std::vector<ElementScaling> choose_scaling(const Aggregate& a, double min_elongation) {
  std::vector<ElementScaling> out(a.element_count());
  for (size_t e = 0; e < a.element_count(); ++e) {
    if (a.is_curve(e)) {
      out[e] = ElementScaling::width;  // a curve is enlarged by its radius only
      continue;
    }
    double area = 0;
    for (size_t t = a.triangle_offsets[e]; t < a.triangle_offsets[e + 1]; ++t) {
      const float* p0 = &a.positions[3 * size_t{a.indices[3 * t]}];
      const float* p1 = &a.positions[3 * size_t{a.indices[3 * t + 1]}];
      const float* p2 = &a.positions[3 * size_t{a.indices[3 * t + 2]}];
      const double u[3] = {double{p1[0]} - p0[0], double{p1[1]} - p0[1], double{p1[2]} - p0[2]};
      const double v[3] = {double{p2[0]} - p0[0], double{p2[1]} - p0[1], double{p2[2]} - p0[2]};
      const double cx = u[1] * v[2] - u[2] * v[1], cy = u[2] * v[0] - u[0] * v[2],
                   cz = u[0] * v[1] - u[1] * v[0];
      area += 0.5 * std::sqrt(cx * cx + cy * cy + cz * cz);
    }
    const size_t v0 = a.vertex_offsets[e];
    out[e] = choose_scaling(&a.positions[3 * v0], a.vertex_offsets[e + 1] - v0, area,
                            min_elongation);
  }
  return out;
}

void scale_element(const float* in, size_t vertex_count, double s, ElementScaling kind,
                   float* out) {
  double centroid[3] = {0, 0, 0};
  for (size_t v = 0; v < vertex_count; ++v) {
    for (int c = 0; c < 3; ++c) centroid[c] += in[3 * v + c];
  }
  const double count = static_cast<double>(std::max<size_t>(vertex_count, 1));
  for (double& c : centroid) c /= count;
  double axis[3] = {0, 0, 0};
  const bool width = kind == ElementScaling::width;
  const double length = width ? element_length_axis(in, vertex_count, axis) : 0.0;
  // Width: the component along the axis is kept, the rest (across, in the element's plane)
  // is multiplied by s, an affine map of in-plane determinant s. Area: sqrt(s) both ways.
  // A degenerate axis (all vertices equal) leaves nothing to scale either way.
  double along_scale = 1.0, across = width ? s : std::sqrt(s);
  if (width && length > 0.0) {
    // Never wider than long: past the factor s_w that makes the element's widest extent
    // across its axis equal its length, the rest of s goes both ways, sqrt(s / s_w) each
    // (the area is still multiplied by s: sqrt(s / s_w) * s_w * sqrt(s / s_w) = s).
    double half_width2 = 0;  // squared: one square root per element, not per vertex
    for (size_t v = 0; v < vertex_count; ++v) {
      double d[3], along = 0;
      for (int c = 0; c < 3; ++c) d[c] = in[3 * v + c] - centroid[c], along += d[c] * axis[c];
      double across2 = 0;
      for (int c = 0; c < 3; ++c) across2 += (d[c] - along * axis[c]) * (d[c] - along * axis[c]);
      half_width2 = std::max(half_width2, across2);
    }
    const double s_w = half_width2 > 0 ? length / (2 * std::sqrt(half_width2)) : s;
    if (s > s_w) along_scale = std::sqrt(s / s_w), across = s_w * along_scale;
  }
  for (size_t v = 0; v < vertex_count; ++v) {
    double d[3];
    for (int c = 0; c < 3; ++c) d[c] = in[3 * v + c] - centroid[c];
    const double along = width ? d[0] * axis[0] + d[1] * axis[1] + d[2] * axis[2] : 0.0;
    for (int c = 0; c < 3; ++c) {
      const double kept = along * axis[c];
      out[3 * v + c] = static_cast<float>(centroid[c] + along_scale * kept + across * (d[c] - kept));
    }
  }
}

}  // namespace thicket::stochastic
