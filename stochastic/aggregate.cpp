#include "stochastic/aggregate.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace thicket::stochastic {
namespace {
[[noreturn]] void fail(const std::string& what) {
  throw std::invalid_argument("aggregate: " + what);
}
}  // namespace

void validate(const Aggregate& a) {
  const size_t n = a.element_count();
  if (a.groups.size() != n) fail("group ids for " + std::to_string(a.groups.size()) +
                                 " elements, colours for " + std::to_string(n));
  if (a.vertex_offsets.size() != n + 1 || a.triangle_offsets.size() != n + 1) {
    fail("offset arrays must have element count + 1 entries");
  }
  if (a.positions.size() % 3 || a.indices.size() % 3) fail("array size not a multiple of 3");
  if (a.vertex_offsets.front() != 0 || a.triangle_offsets.front() != 0 ||
      a.vertex_offsets.back() != a.positions.size() / 3 ||
      a.triangle_offsets.back() != a.indices.size() / 3) {
    fail("offsets do not span the vertex and triangle arrays");
  }
  if (!a.scaling.empty() && a.scaling.size() != n) {
    fail("scaling kinds for " + std::to_string(a.scaling.size()) + " elements, colours for " +
         std::to_string(n));
  }
  for (ElementScaling s : a.scaling) {
    if (s != ElementScaling::area && s != ElementScaling::width) fail("unknown scaling kind");
  }
  for (float p : a.positions) {
    if (!std::isfinite(p)) fail("non-finite vertex coordinate");
  }
  if (!a.texcoords.empty() && a.texcoords.size() != 2 * (a.positions.size() / 3)) {
    fail("texcoords must be empty or 2 per vertex");
  }
  for (float t : a.texcoords) {
    if (!std::isfinite(t)) fail("non-finite texture coordinate");
  }
  if (!a.coverage.empty() && a.coverage.size() != n) {
    fail("coverage must be empty or 1 per element");
  }
  for (float c : a.coverage) {
    if (!(c > 0.f && c <= 1.f)) fail("element coverage " + std::to_string(c) + " outside (0, 1]");
  }
  if (!a.texture_means.empty() && a.texture_means.size() != n) {
    fail("texture_means must be empty or 1 per element");
  }
  // Curves: both offset arrays, or neither (and then no curve data at all).
  const bool curves = a.has_curves() || !a.curve_segment_offsets.empty();
  if (curves) {
    if (a.curve_point_offsets.size() != n + 1 || a.curve_segment_offsets.size() != n + 1) {
      fail("curve offset arrays must both be empty or have element count + 1 entries (" +
           std::to_string(a.curve_point_offsets.size()) + " and " +
           std::to_string(a.curve_segment_offsets.size()) + " for " + std::to_string(n) +
           " elements)");
    }
    if (a.curve_basis != CurveBasis::linear && a.curve_basis != CurveBasis::bezier &&
        a.curve_basis != CurveBasis::bspline) {
      fail("unknown curve basis " + std::to_string(static_cast<uint32_t>(a.curve_basis)));
    }
    if (a.curve_points.size() % 4) fail("curve points array size not a multiple of 4");
    if (a.curve_point_offsets.front() != 0 || a.curve_segment_offsets.front() != 0 ||
        a.curve_point_offsets.back() != a.curve_point_count() ||
        a.curve_segment_offsets.back() != a.curve_segment_count()) {
      fail("curve offsets do not span the control point and segment arrays");
    }
    for (size_t i = 0; i < a.curve_point_count(); ++i) {
      for (int c = 0; c < 3; ++c) {
        if (!std::isfinite(a.curve_points[4 * i + c])) fail("non-finite curve control point");
      }
      const float radius = a.curve_points[4 * i + 3];
      if (!(radius >= 0.0f && std::isfinite(radius))) {
        fail("curve control point " + std::to_string(i) + " has radius " + std::to_string(radius) +
             " (radii must be finite and >= 0)");
      }
    }
  } else if (!a.curve_points.empty() || !a.curve_indices.empty()) {
    fail("curve points or segments but no curve offsets");
  }
  const uint32_t k = curves ? points_per_segment(a.curve_basis) : 0;
  for (size_t e = 0; e < n; ++e) {
    if (a.groups[e] >= a.group_count) {
      fail("element " + std::to_string(e) + " has group " + std::to_string(a.groups[e]) +
           " but there are " + std::to_string(a.group_count) + " groups");
    }
    const uint32_t v0 = a.vertex_offsets[e], v1 = a.vertex_offsets[e + 1];
    const uint32_t t0 = a.triangle_offsets[e], t1 = a.triangle_offsets[e + 1];
    if (v1 < v0 || t1 < t0) fail("offsets decrease at element " + std::to_string(e));
    for (size_t i = 3 * size_t{t0}; i < 3 * size_t{t1}; ++i) {
      if (a.indices[i] < v0 || a.indices[i] >= v1) {
        fail("triangle " + std::to_string(i / 3) + " of element " + std::to_string(e) +
             " uses vertex " + std::to_string(a.indices[i]) + " outside the element");
      }
    }
    if (!curves) continue;
    const uint32_t p0 = a.curve_point_offsets[e], p1 = a.curve_point_offsets[e + 1];
    const uint32_t s0 = a.curve_segment_offsets[e], s1 = a.curve_segment_offsets[e + 1];
    if (p1 < p0 || s1 < s0) fail("curve offsets decrease at element " + std::to_string(e));
    if (p1 == p0 && s1 == s0) continue;  // a triangle element
    if (v1 > v0 || t1 > t0) {
      fail("element " + std::to_string(e) + " has both triangles and a curve");
    }
    if (s1 == s0) fail("curve element " + std::to_string(e) + " has control points but no segment");
    for (size_t s = s0; s < s1; ++s) {
      const uint32_t first = a.curve_indices[s];
      if (first < p0 || size_t{first} + k > p1) {
        fail("segment " + std::to_string(s) + " of curve element " + std::to_string(e) +
             " reads control points " + std::to_string(first) + "-" +
             std::to_string(size_t{first} + k - 1) + ", the element owns " + std::to_string(p0) +
             "-" + std::to_string(size_t{p1} - 1));
      }
    }
    if (!a.scaling.empty() && a.scaling[e] != ElementScaling::width) {
      fail("curve element " + std::to_string(e) +
           " has scaling kind area (curves scale their width)");
    }
  }
}

void append_triangle_element(Aggregate& a, const float* positions, size_t vertex_count,
                             const uint32_t* local_indices, size_t triangle_count,
                             const Color& color, uint32_t group, ElementScaling kind) {
  const uint32_t base = static_cast<uint32_t>(a.positions.size() / 3);
  a.positions.insert(a.positions.end(), positions, positions + 3 * vertex_count);
  for (size_t i = 0; i < 3 * triangle_count; ++i) a.indices.push_back(base + local_indices[i]);
  a.vertex_offsets.push_back(static_cast<uint32_t>(a.positions.size() / 3));
  a.triangle_offsets.push_back(static_cast<uint32_t>(a.indices.size() / 3));
  if (a.has_curves()) {
    a.curve_point_offsets.push_back(a.curve_point_offsets.back());
    a.curve_segment_offsets.push_back(a.curve_segment_offsets.back());
  }
  if (!a.scaling.empty()) a.scaling.push_back(kind);
  a.colors.push_back(color);
  a.groups.push_back(group);
}

void append_curve_element(Aggregate& a, const float* points, size_t point_count, const Color& color,
                          uint32_t group) {
  const std::vector<uint32_t> first = chain_segments(a.curve_basis, point_count);  // may throw
  if (!a.has_curves()) {
    a.curve_point_offsets.assign(a.element_count() + 1, 0);
    a.curve_segment_offsets.assign(a.element_count() + 1, 0);
  }
  const uint32_t base = static_cast<uint32_t>(a.curve_points.size() / 4);
  a.curve_points.insert(a.curve_points.end(), points, points + 4 * point_count);
  for (uint32_t f : first) a.curve_indices.push_back(base + f);
  a.curve_point_offsets.push_back(static_cast<uint32_t>(a.curve_points.size() / 4));
  a.curve_segment_offsets.push_back(static_cast<uint32_t>(a.curve_indices.size()));
  a.vertex_offsets.push_back(a.vertex_offsets.back());
  a.triangle_offsets.push_back(a.triangle_offsets.back());
  if (!a.scaling.empty()) a.scaling.push_back(ElementScaling::width);
  a.colors.push_back(color);
  a.groups.push_back(group);
}

Aggregate reorder(const Aggregate& in, const std::vector<uint32_t>& order) {
  const size_t n = in.element_count();
  if (order.size() != n) fail("order has " + std::to_string(order.size()) + " entries for " +
                              std::to_string(n) + " elements");
  std::vector<bool> seen(n, false);
  Aggregate out;
  out.group_count = in.group_count;
  out.curve_basis = in.curve_basis;
  const bool curves = in.has_curves();
  if (curves) {
    out.curve_points.reserve(in.curve_points.size());
    out.curve_indices.reserve(in.curve_indices.size());
    out.curve_point_offsets.reserve(n + 1);
    out.curve_point_offsets.push_back(0);
    out.curve_segment_offsets.reserve(n + 1);
    out.curve_segment_offsets.push_back(0);
  }
  out.positions.reserve(in.positions.size());
  out.indices.reserve(in.indices.size());
  out.vertex_offsets.reserve(n + 1);
  out.triangle_offsets.reserve(n + 1);
  out.colors.reserve(n);
  out.groups.reserve(n);
  if (!in.scaling.empty()) out.scaling.reserve(n);
  for (uint32_t e : order) {
    if (e >= n || seen[e]) fail("order is not a permutation");
    seen[e] = true;
    const uint32_t v0 = in.vertex_offsets[e], v1 = in.vertex_offsets[e + 1];
    const uint32_t base = static_cast<uint32_t>(out.positions.size() / 3);
    out.positions.insert(out.positions.end(), in.positions.begin() + 3 * size_t{v0},
                         in.positions.begin() + 3 * size_t{v1});
    for (size_t i = 3 * size_t{in.triangle_offsets[e]}; i < 3 * size_t{in.triangle_offsets[e + 1]};
         ++i) {
      out.indices.push_back(in.indices[i] - v0 + base);
    }
    out.vertex_offsets.push_back(static_cast<uint32_t>(out.positions.size() / 3));
    out.triangle_offsets.push_back(static_cast<uint32_t>(out.indices.size() / 3));
    if (curves) {
      const uint32_t p0 = in.curve_point_offsets[e], p1 = in.curve_point_offsets[e + 1];
      const uint32_t curve_base = static_cast<uint32_t>(out.curve_points.size() / 4);
      out.curve_points.insert(out.curve_points.end(), in.curve_points.begin() + 4 * size_t{p0},
                              in.curve_points.begin() + 4 * size_t{p1});
      for (size_t s = in.curve_segment_offsets[e]; s < in.curve_segment_offsets[e + 1]; ++s) {
        out.curve_indices.push_back(in.curve_indices[s] - p0 + curve_base);
      }
      out.curve_point_offsets.push_back(static_cast<uint32_t>(out.curve_points.size() / 4));
      out.curve_segment_offsets.push_back(static_cast<uint32_t>(out.curve_indices.size()));
    }
    out.colors.push_back(in.colors[e]);
    out.groups.push_back(in.groups[e]);
    if (!in.scaling.empty()) out.scaling.push_back(in.scaling[e]);
    if (!in.texcoords.empty()) {
      out.texcoords.insert(out.texcoords.end(), in.texcoords.begin() + 2 * size_t{v0},
                           in.texcoords.begin() + 2 * size_t{v1});
    }
    if (!in.coverage.empty()) out.coverage.push_back(in.coverage[e]);
    if (!in.texture_means.empty()) out.texture_means.push_back(in.texture_means[e]);
  }
  return out;
}

AggregateView view_of(const Aggregate& a) {
  AggregateView v;
  v.total_elements = a.element_count();
  v.available = a.element_count();
  v.group_count = a.group_count;
  v.positions = a.positions.data();
  v.indices = a.indices.data();
  v.vertex_offsets = a.vertex_offsets.data();
  v.triangle_offsets = a.triangle_offsets.data();
  v.colors = a.colors.data();
  v.groups = a.groups.data();
  v.scaling = a.scaling.empty() ? nullptr : a.scaling.data();
  v.texcoords = a.texcoords.empty() ? nullptr : a.texcoords.data();
  v.coverage = a.coverage.empty() ? nullptr : a.coverage.data();
  v.texture_means = a.texture_means.empty() ? nullptr : a.texture_means.data();
  v.curve_basis = a.curve_basis;
  if (a.has_curves()) {
    v.curve_points = a.curve_points.data();
    v.curve_indices = a.curve_indices.data();
    v.curve_point_offsets = a.curve_point_offsets.data();
    v.curve_segment_offsets = a.curve_segment_offsets.data();
  }
  return v;
}

}  // namespace thicket::stochastic
