#include "stochastic/statistics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "stochastic/silhouette.h"

namespace thicket::stochastic {
namespace {
constexpr double kPi = 3.14159265358979323846;
}  // namespace

double AggregateStatistics::max_extent() const {
  return std::max({bounds_max[0] - bounds_min[0], bounds_max[1] - bounds_min[1],
                   bounds_max[2] - bounds_min[2], 0.f});
}

namespace {

// The bounds of the triangle vertices and of the curve control points widened by their radii:
// linear, Bezier and B-spline curves lie in the convex hull of their control points, and their
// radius is the same convex combination of the control radii, so they bound the tubes.
void aggregate_bounds(const Aggregate& a, std::array<float, 3>& lo, std::array<float, 3>& hi) {
  constexpr float kInf = std::numeric_limits<float>::infinity();
  lo = {kInf, kInf, kInf};
  hi = {-kInf, -kInf, -kInf};
  for (size_t v = 0; v < a.positions.size() / 3; ++v) {
    for (int c = 0; c < 3; ++c) {
      lo[c] = std::min(lo[c], a.positions[3 * v + c]);
      hi[c] = std::max(hi[c], a.positions[3 * v + c]);
    }
  }
  for (size_t i = 0; i < a.curve_point_count(); ++i) {
    const float* p = &a.curve_points[4 * i];
    for (int c = 0; c < 3; ++c) {
      lo[c] = std::min(lo[c], p[c] - p[3]);
      hi[c] = std::max(hi[c], p[c] + p[3]);
    }
  }
}

// An element's length: a triangle element's diameter (the farthest pair of its vertices; past
// kExactDiameterVertices, where pairs get costly, its bounding box's diagonal, which is at most
// sqrt(3) times more), a curve's arc length.
constexpr size_t kExactDiameterVertices = 32;
double element_length(const Aggregate& a, size_t e) {
  if (a.is_curve(e)) {
    const uint32_t s0 = a.curve_segment_offsets[e], s1 = a.curve_segment_offsets[e + 1];
    return measure_curve(a.curve_basis, a.curve_points.data(), a.curve_indices.data() + s0, s1 - s0)
        .length;
  }
  const size_t v0 = a.vertex_offsets[e], v1 = a.vertex_offsets[e + 1];
  const float* p = a.positions.data();
  double d2 = 0;
  if (v1 - v0 <= kExactDiameterVertices) {
    for (size_t i = v0; i < v1; ++i) {
      for (size_t j = i + 1; j < v1; ++j) {
        double s = 0;
        for (int c = 0; c < 3; ++c) s += std::pow(double{p[3 * i + c]} - p[3 * j + c], 2);
        d2 = std::max(d2, s);
      }
    }
    return std::sqrt(d2);
  }
  for (int c = 0; c < 3; ++c) {
    float lo = p[3 * v0 + c], hi = lo;
    for (size_t i = v0; i < v1; ++i)
      lo = std::min(lo, p[3 * i + c]), hi = std::max(hi, p[3 * i + c]);
    d2 += std::pow(double{hi} - lo, 2);
  }
  return std::sqrt(d2);
}

// r by rasterising along the three axes, the elements' length, and k1 from both (statistics.h).
// The axes along which nothing covers a sample (elements edge-on) are left out; with none left,
// r and the covered area are the geometric estimate's.
void measure_footprint(const Aggregate& a, AggregateStatistics& st) {
  const size_t n = st.element_count;
  double length = 0, long_count = 0;
  for (size_t e = 0; e < n; ++e) {
    const double l = element_length(a, e);
    length += l;
    long_count += std::max(1.0, l / std::max(st.element_size, 1e-300));
  }
  st.element_length = length / static_cast<double>(n);
  double r = 0, covered_over_area = 0;
  int axes = 0;
  // Cards (Aggregate::coverage) are rasterised as what their masks keep, approximately: each
  // shrunk about its vertex centroid to its covered area (by sqrt(coverage) in both directions),
  // so that r and k1 see leaves, not the rectangles that carry them.
  Aggregate shrunk;
  if (!a.coverage.empty()) {
    shrunk = a;
    for (size_t e = 0; e < n; ++e) {
      const uint32_t v0 = a.vertex_offsets[e], v1 = a.vertex_offsets[e + 1];
      if (v1 == v0) continue;
      double centre[3] = {0, 0, 0};
      for (uint32_t v = v0; v < v1; ++v) {
        for (int c = 0; c < 3; ++c) centre[c] += a.positions[3 * size_t{v} + c];
      }
      const double k = std::sqrt(double{a.coverage[e]});
      for (uint32_t v = v0; v < v1; ++v) {
        for (int c = 0; c < 3; ++c) {
          const double m = centre[c] / (v1 - v0);
          shrunk.positions[3 * size_t{v} + c] =
              static_cast<float>(m + k * (a.positions[3 * size_t{v} + c] - m));
        }
      }
    }
  }
  const Aggregate& shape = a.coverage.empty() ? a : shrunk;
  for (int axis = 0; axis < 3; ++axis) {
    const AxisCoverage c = rasterise_silhouette(SilhouetteGeometry::of(shape), st.bounds_min,
                                                st.bounds_max, axis, kCoverageResolution);
    if (c.covered == 0.0) continue;
    r += std::min(1.0, c.projected / static_cast<double>(n) / c.covered);
    covered_over_area += c.covered / std::max(st.mean_element_area, 1e-300);
    ++axes;
  }
  if (axes > 0) {
    st.r = r / axes;
    covered_over_area /= axes;
  } else {
    st.r = st.r_estimate;
    covered_over_area = st.r > 0 ? 0.5 / st.r : 1.0;  // a flat element's mean projection, a/2
  }
  st.k1 = std::max(1.0, long_count / std::max(covered_over_area, 1e-300));
}

}  // namespace

AggregateStatistics compute_statistics(const Aggregate& a) {
  validate(a);
  AggregateStatistics st;
  const size_t n = a.element_count();
  st.element_count = n;
  st.groups = group_color_statistics(a.colors, a.groups, a.group_count);
  if (n == 0) return st;

  aggregate_bounds(a, st.bounds_min, st.bounds_max);
  double total_area = 0;
  // A card's area is the part its alpha mask keeps (Aggregate::coverage).
  std::vector<float> triangle_coverage;
  if (!a.coverage.empty()) {
    triangle_coverage.resize(a.triangle_count());
    for (size_t e = 0; e < n; ++e) {
      for (uint32_t t = a.triangle_offsets[e]; t < a.triangle_offsets[e + 1]; ++t) {
        triangle_coverage[t] = a.coverage[e];
      }
    }
  }
  for (size_t t = 0; t < a.triangle_count(); ++t) {
    const float* p0 = &a.positions[3 * size_t{a.indices[3 * t]}];
    const float* p1 = &a.positions[3 * size_t{a.indices[3 * t + 1]}];
    const float* p2 = &a.positions[3 * size_t{a.indices[3 * t + 2]}];
    const double e1[3] = {double{p1[0]} - p0[0], double{p1[1]} - p0[1], double{p1[2]} - p0[2]};
    const double e2[3] = {double{p2[0]} - p0[0], double{p2[1]} - p0[1], double{p2[2]} - p0[2]};
    const double cx = e1[1] * e2[2] - e1[2] * e2[1];
    const double cy = e1[2] * e2[0] - e1[0] * e2[2];
    const double cz = e1[0] * e2[1] - e1[1] * e2[0];
    total_area += 0.5 * std::sqrt(cx * cx + cy * cy + cz * cz) *
                  (triangle_coverage.empty() ? 1.0 : double{triangle_coverage[t]});
  }
  // A flat element of area a shows a |cos| of it from a random direction, a/2 on average; a
  // curve of side-on area a = 2 r L (curves.h) shows a |sin| of it, pi/4 a on average.
  const double curve_area = a.has_curves()
                                ? measure_curve(a.curve_basis, a.curve_points.data(),
                                                a.curve_indices.data(), a.curve_segment_count())
                                      .area
                                : 0.0;
  st.mean_element_area = (total_area + curve_area) / static_cast<double>(n);
  st.element_size = std::sqrt(st.mean_element_area);
  const double mean_projected =
      curve_area > 0 ? (0.5 * total_area + 0.25 * kPi * curve_area) / static_cast<double>(n)
                     : 0.5 * st.mean_element_area;

  const double dx = st.bounds_max[0] - st.bounds_min[0];
  const double dy = st.bounds_max[1] - st.bounds_min[1];
  const double dz = st.bounds_max[2] - st.bounds_min[2];
  // A flat aggregate (a lawn seen as a sheet) has a zero side; fall back to the element size so
  // the box never has zero area.
  const double e = std::max(st.element_size, 1e-30);
  const double sx = std::max(dx, e), sy = std::max(dy, e), sz = std::max(dz, e);
  const double box_surface = 2.0 * (sx * sy + sy * sz + sz * sx);
  const double mean_projected_box = box_surface / 4.0;  // Cauchy's formula
  st.r_estimate = std::clamp(mean_projected / mean_projected_box, 0.0, 1.0);
  measure_footprint(a, st);
  return st;
}

double coverage_r(const Aggregate& a, int axis, int resolution) {
  if (axis < 0 || axis > 2 || resolution < 1) {
    throw std::invalid_argument("coverage_r: axis must be 0, 1 or 2 and resolution >= 1");
  }
  validate(a);
  const size_t n = a.element_count();
  if (n == 0) return 0.0;
  std::array<float, 3> lo, hi;
  aggregate_bounds(a, lo, hi);
  const AxisCoverage c = rasterise_silhouette(SilhouetteGeometry::of(a), lo, hi, axis, resolution);
  if (c.covered == 0.0) return 0.0;
  return std::min(1.0, c.projected / static_cast<double>(n) / c.covered);  // a/V = D/N
}

}  // namespace thicket::stochastic
