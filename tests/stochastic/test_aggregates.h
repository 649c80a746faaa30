// Small hand-made aggregates for the stochastic tests and benchmarks.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "stochastic/aggregate.h"
#include "stochastic/random.h"

namespace thicket::stochastic::testing {

// The area of a simplified output's triangles when they lie in z = const planes (the square
// leaves below).
inline double total_area_in_z_planes(const std::vector<float>& positions,
                                     const std::vector<uint32_t>& indices) {
  double area = 0;
  for (size_t t = 0; t < indices.size(); t += 3) {
    const float* p0 = &positions[3 * size_t{indices[t]}];
    const float* p1 = &positions[3 * size_t{indices[t + 1]}];
    const float* p2 = &positions[3 * size_t{indices[t + 2]}];
    const double ux = p1[0] - p0[0], uy = p1[1] - p0[1], vx = p2[0] - p0[0], vy = p2[1] - p0[1];
    area += 0.5 * std::abs(ux * vy - uy * vx);
  }
  return area;
}

// n square leaves of side `side` (two triangles each, in z = const planes) with centres
// uniform in [0, extent]^3, alternating two groups (yellow-ish 0, green-ish 1), each leaf with
// its own shade in [0.8, 1.2] of its group's colour.
inline Aggregate make_square_leaves(size_t n, uint64_t seed, float extent = 100.0f,
                                    float side = 1.0f) {
  Aggregate a;
  a.group_count = 2;
  a.positions.reserve(12 * n);
  a.indices.reserve(6 * n);
  a.vertex_offsets.reserve(n + 1);
  a.triangle_offsets.reserve(n + 1);
  a.colors.reserve(n);
  a.groups.reserve(n);
  Random random(seed);
  const float h = 0.5f * side;
  for (size_t e = 0; e < n; ++e) {
    const float cx = static_cast<float>(random.uniform(0, extent));
    const float cy = static_cast<float>(random.uniform(0, extent));
    const float cz = static_cast<float>(random.uniform(0, extent));
    const uint32_t base = static_cast<uint32_t>(a.positions.size() / 3);
    for (auto [dx, dy] : {std::pair{-h, -h}, {h, -h}, {h, h}, {-h, h}}) {
      a.positions.insert(a.positions.end(), {cx + dx, cy + dy, cz});
    }
    a.indices.insert(a.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
    a.vertex_offsets.push_back(base + 4);
    a.triangle_offsets.push_back(static_cast<uint32_t>(a.indices.size() / 3));
    const float shade = static_cast<float>(random.uniform(0.8, 1.2));
    a.groups.push_back(static_cast<uint32_t>(e % 2));
    a.colors.push_back(e % 2 ? Color{0.2f * shade, 0.6f * shade, 0.1f * shade}
                             : Color{0.9f * shade, 0.8f * shade, 0.2f * shade});
  }
  return a;
}

// n hairs (curve elements in `basis`, which also becomes the aggregate's) with roots uniform in
// [0, extent]^3, each pointing in a random direction, of a random length in
// [0.5, 1.5] * length, curling a little, tapering from `radius` at the root to radius / 2 at the
// tip. A linear hair has 4 control points (3 segments), a Bezier hair 7 (2 segments), a B-spline
// hair 5 (2 segments). Alternating groups, brown 0 and blond 1, each hair with its own shade.
inline Aggregate make_hairs(size_t n, uint64_t seed, CurveBasis basis = CurveBasis::bezier,
                            float extent = 100.0f, float length = 2.0f, float radius = 0.05f) {
  Aggregate a;
  a.group_count = 2;
  a.curve_basis = basis;
  const size_t points = basis == CurveBasis::linear ? 4 : basis == CurveBasis::bezier ? 7 : 5;
  a.curve_points.reserve(4 * points * n);
  Random random(seed);
  std::vector<float> p(4 * points);
  for (size_t e = 0; e < n; ++e) {
    const double root[3] = {random.uniform(0, extent), random.uniform(0, extent),
                            random.uniform(0, extent)};
    const double z = random.uniform(-1, 1), phi = random.uniform(0, 6.283185307179586);
    const double d[3] = {std::sqrt(1 - z * z) * std::cos(phi), std::sqrt(1 - z * z) * std::sin(phi),
                         z};
    const double l = length * random.uniform(0.5, 1.5);
    const double curl = random.uniform(-0.2, 0.2) * l;  // a sideways bow, along an axis
    for (size_t i = 0; i < points; ++i) {
      const double u = static_cast<double>(i) / static_cast<double>(points - 1);
      const double bow = curl * 4 * u * (1 - u);
      p[4 * i] = static_cast<float>(root[0] + u * l * d[0] + bow * d[1]);
      p[4 * i + 1] = static_cast<float>(root[1] + u * l * d[1] - bow * d[0]);
      p[4 * i + 2] = static_cast<float>(root[2] + u * l * d[2]);
      p[4 * i + 3] = static_cast<float>(radius * (1 - 0.5 * u));
    }
    const float shade = static_cast<float>(random.uniform(0.8, 1.2));
    append_curve_element(a, p.data(), points,
                         e % 2 ? Color{0.8f * shade, 0.7f * shade, 0.4f * shade}
                               : Color{0.3f * shade, 0.2f * shade, 0.1f * shade},
                         static_cast<uint32_t>(e % 2));
  }
  return a;
}

// Square leaves (make_square_leaves) and hairs (make_hairs) interleaved: element e is a hair when
// e % 3 == 2. Leaves in groups 0 and 1, hairs in groups 0 and 1 too (a group may mix kinds).
inline Aggregate make_mixed(size_t n, uint64_t seed, CurveBasis basis = CurveBasis::bezier) {
  const Aggregate leaves = make_square_leaves(n, seed);
  const Aggregate hairs = make_hairs(n, seed + 1, basis);
  Aggregate a;
  a.group_count = 2;
  a.curve_basis = basis;
  for (size_t e = 0; e < n; ++e) {
    if (e % 3 == 2) {
      const uint32_t p0 = hairs.curve_point_offsets[e], p1 = hairs.curve_point_offsets[e + 1];
      append_curve_element(a, &hairs.curve_points[4 * size_t{p0}], p1 - p0, hairs.colors[e],
                           hairs.groups[e]);
    } else {
      const uint32_t v0 = leaves.vertex_offsets[e], t0 = leaves.triangle_offsets[e];
      std::vector<uint32_t> local;
      for (size_t i = 3 * size_t{t0}; i < 3 * size_t{leaves.triangle_offsets[e + 1]}; ++i) {
        local.push_back(leaves.indices[i] - v0);
      }
      append_triangle_element(a, &leaves.positions[3 * size_t{v0}],
                              leaves.vertex_offsets[e + 1] - v0, local.data(), local.size() / 3,
                              leaves.colors[e], leaves.groups[e]);
    }
  }
  return a;
}

// Sum of the curve areas (curves.h measure_curve) of a simplified aggregate's curves.
inline double curve_area(CurveBasis basis, const std::vector<float>& points,
                         const std::vector<uint32_t>& first) {
  return measure_curve(basis, points.data(), first.data(), first.size()).area;
}

}  // namespace thicket::stochastic::testing
