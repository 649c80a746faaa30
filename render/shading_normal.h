// internal: smooth shading at a hit on a triangle or quad with vertex normals: the interpolated
// shading normal, and where the secondary rays of that hit start so that a coarse mesh has no
// stair-stepped shadow terminator. Not part of the public API.
//
// The terminator offset is J. Hanika, "Hacking the Shadow Terminator", Ray Tracing Gems II
// (2021), chapter 4: the hit point P = sum b_i A_i is projected onto the tangent plane of each
// corner A_i (the plane through A_i orthogonal to its unit normal n_i), but only where P lies
// below that plane, and the projections are blended with the barycentrics b_i:
//   P' = P + sum b_i * -min(0, (P - A_i).n_i) * n_i.
// P' lies on a smooth surface through the corners, as far out as the true surface would be, so a
// shadow ray from P' clears the neighbouring faces that a shadow ray from the flat face would hit
// where the shading normal still sees the sun. On a flat region every corner's plane contains P
// and P' = P.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "render/vec3.h"
#include "render/vec_math.h"

namespace thicket::render::detail {

// The triangle a hit lies on and its barycentric weights: P = sum w[i] * vertex corner[i].
struct HitCorners {
  uint32_t corner[3];
  float w[3];
};

// Embree's triangle hit (u, v): P = (1 - u - v) v0 + u v1 + v v2.
inline HitCorners triangle_corners(const std::vector<uint32_t>& indices, unsigned prim, float u,
                                   float v) {
  const uint32_t* t = &indices[3 * size_t{prim}];
  return {{t[0], t[1], t[2]}, {1.f - u - v, u, v}};
}

// Embree's quad hit: the quad (v0 v1 v2 v3) is the triangles (v0 v1 v3) and (v2 v3 v1), and (u, v)
// run over the whole quad, u + v <= 1 on the first triangle (P = (1-u-v) v0 + u v1 + v v3) and
// u + v > 1 on the second (P = (u+v-1) v2 + (1-u) v3 + (1-v) v1), so (1, 1) is v2.
inline HitCorners quad_corners(const std::vector<uint32_t>& indices, unsigned prim, float u,
                               float v) {
  const uint32_t* q = &indices[4 * size_t{prim}];
  if (u + v <= 1.f) return {{q[0], q[1], q[3]}, {1.f - u - v, u, v}};
  return {{q[2], q[3], q[1]}, {u + v - 1.f, 1.f - u, 1.f - v}};
}

// Vertex i of a 3-float array, linearly interpolated to frame time t when `end` holds the same
// vertices at time 1 (as Embree interpolates motion vertices); `start` alone when end is empty.
inline Vec3f vertex_at(const std::vector<float>& start, const std::vector<float>& end, uint32_t i,
                       float t) {
  const float* a = &start[3 * size_t{i}];
  if (end.empty() || t == 0.f) return {a[0], a[1], a[2]};
  const float* b = &end[3 * size_t{i}];
  return {(1.f - t) * a[0] + t * b[0], (1.f - t) * a[1] + t * b[1], (1.f - t) * a[2] + t * b[2]};
}

// A hit's triangle with its corners' positions and normals at the hit's frame time, in the
// mesh's own space (or, after transform_corners in shading.h, in world space).
struct Corners {
  Vec3f a[3], n[3];  // positions; normals as stored (need not be unit)
  float w[3];        // barycentric weights of the hit
};

// positions/positions_end and normals/normals_end: 3 floats per vertex, the *_end arrays empty or
// at frame time 1.
inline Corners corners_at(const std::vector<float>& positions,
                          const std::vector<float>& positions_end,
                          const std::vector<float>& normals, const std::vector<float>& normals_end,
                          const HitCorners& h, float time) {
  Corners c;
  for (int i = 0; i < 3; ++i) {
    c.a[i] = vertex_at(positions, positions_end, h.corner[i], time);
    c.n[i] = vertex_at(normals, normals_end, h.corner[i], time);
    c.w[i] = h.w[i];
  }
  return c;
}

// What smooth shading changes at a hit: the shading normal (unit, on the side of the geometric
// normal g facing the ray) and the terminator offset P' - P (world space, see above).
struct SmoothShading {
  Vec3f normal;
  Vec3f offset;
};

// Corners in world space; g: the unit geometric normal facing the ray. The vertex normals are
// oriented as a whole to g's side (the interpolated normal is within 90 degrees of the face's on
// any sane mesh), so neither the winding convention nor a mirroring transform matters.
// Zero-length vertex normals count as absent (no weight, no plane).
inline SmoothShading smooth_shading(const Corners& c, const Vec3f& g) {
  Vec3f n[3];
  for (int i = 0; i < 3; ++i) n[i] = normalize(c.n[i]);
  Vec3f normal = normalize(c.w[0] * n[0] + c.w[1] * n[1] + c.w[2] * n[2]);
  const float side = dot(normal, g) < 0.f ? -1.f : 1.f;
  const Vec3f p = c.w[0] * c.a[0] + c.w[1] * c.a[1] + c.w[2] * c.a[2];
  SmoothShading s;
  s.normal = side * normal;
  s.offset = {0.f, 0.f, 0.f};
  for (int i = 0; i < 3; ++i) {
    const Vec3f ni = side * n[i];
    const float height = dot(p - c.a[i], ni);  // P's signed height over corner i's plane
    s.offset = s.offset + (-c.w[i] * std::min(0.f, height)) * ni;
  }
  return s;
}

}  // namespace thicket::render::detail
