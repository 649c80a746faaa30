// internal: what render() computes at a camera ray's hit: the albedo, the normal facing the ray
// (in world space for an instance), and where secondary rays start; and the cosine-weighted
// directions of the sky rays. Not part of the public API.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <xmmintrin.h>

#include "render/image.h"
#include "render/lighting.h"
#include "render/renderer.h"
#include "render/scene_build.h"
#include "render/shading_normal.h"
#include "render/thin_lens_camera.h"
#include "render/vec3.h"
#include "render/vec_math.h"

namespace thicket::render::detail {

// Cosine-weighted direction about unit n from two uniforms (Malley's method: uniform disk,
// projected up to the hemisphere), pdf = cos(theta) / pi.
Vec3f cosine_direction(const Vec3f& n, float u1, float u2);

// What tracing needs, fixed for one render() call.
struct Tracer {
  RTCScene scene;
  const BuiltScene* built;
  CameraRays camera;
  Vec3f sun_l;  // unit, towards the sun
  Lighting lighting;
  RenderSettings settings;
  bool secondary_rays;  // shadows or sky rays: hits need a secondary-ray origin
  bool secondary_masks;  // some geometry is seen by a share of the secondary rays only
                         // (ray_visibility.h): each secondary ray draws its slot
  bool path_masks;       // some instance is seen by a share of the camera paths only: each
                         // sample draws its path slot, carried by all of its rays
  // A camera sample's width at distance 1 (one pixel over the samples per axis, in radians for
  // small angles): the footprint over which a texture is filtered is this times the hit distance.
  float sample_spread = 0.f;
};

// What a camera sample's hit needs for shading and the extra channels.
struct Shading {
  bool hit = false;
  Vec3f n, rho, origin;  // unit normal facing the camera ray; albedo; secondary-ray origin
  // A curve hit: secondary rays ignore hits on this segment and its neighbours (in the same
  // geometry and instance) nearer than this (see kCurveSkipRadii); 0 for any other hit, whose
  // secondary rays count every hit. (A float, so Shading stays as small as the tile loop needs.)
  float curve_skip = 0.f;
  float distance = std::numeric_limits<float>::infinity();
  uint32_t object_id = kNoObject;
  float lambda = 0.f;
  // The hit geometry's weights for escaping secondary rays (escape_weights.h), or null (1), and
  // the geometry's up axis in world space (an instance's transformed +y; unit).
  const EscapeWeights* escape = nullptr;
  Vec3f up{0.f, 1.f, 0.f};
};

// The shading of a camera ray (origin, direction) that hit Embree geometry geom_id, primitive
// prim_id (inside instance inst_id, or RTC_INVALID_GEOMETRY_ID) at distance tfar, frame time
// `time`, with geometric normal ng and hit coordinates (u, v), all as Embree reports them.
Shading shade_hit(const Tracer& tracer, const Vec3f& origin, const Vec3f& direction, float tfar,
                  float time, const Vec3f& ng, unsigned geom_id, unsigned prim_id, unsigned inst_id,
                  float u, float v);

// Definitions, inline: render()'s tile loop calls them for every sample, and in a translation
// unit of their own (not inlined) they cost 7 % of the primary-ray throughput
// (BM_PrimaryRatio/mesh_1M, 0.81 -> 0.75 of a bare Embree loop).

inline constexpr float kPi = 3.14159265358979323846f;

// Secondary rays start this far (relative to the magnitude of the hit point plus the hit
// distance, which bounds the float error of the hit point) along the normal facing the ray, so a
// surface never shadows itself. 1e-4 is ~1000x the single-precision error of the hit point.
inline constexpr float kRayOffset = 1e-4f;

// A curve is thick: a secondary ray leaving its surface can cross the same ribbon or tube again
// within its width (a flat ribbon turns to face every ray, so the new ray meets it at once).
// Secondary rays from a curve hit ignore that curve (its segment and the neighbouring ones) for
// this many radii; other curves occlude from the start. (Skipping a distance instead skipped
// the neighbours too, and a simplified hair, 1/lambda times wider, skipped 1/lambda times more
// of them: simplified fur came out brighter, bench/fidelity-causes.md.)
inline constexpr float kCurveSkipRadii = 4.f;

// An orthonormal basis around unit n (Duff et al. 2017, "Building an Orthonormal Basis,
// Revisited"): branch-free and continuous except at n.z = 0 sign flips.
inline void orthonormal_basis(const Vec3f& n, Vec3f& t, Vec3f& b) {
  const float sign = std::copysign(1.f, n[2]);
  const float a = -1.f / (sign + n[2]);
  const float c = n[0] * n[1] * a;
  t = {1.f + sign * n[0] * n[0] * a, sign * c, -sign * n[0]};
  b = {c, sign + n[1] * n[1] * a, -n[1]};
}

inline Vec3f triangle_albedo(const TriangleMesh& mesh, unsigned prim, float u, float v) {
  if (!mesh.face_colors.empty()) {
    const float* c = &mesh.face_colors[3 * size_t{prim}];
    return {c[0], c[1], c[2]};
  }
  if (!mesh.vertex_colors.empty()) {
    const uint32_t* tri = &mesh.indices[3 * size_t{prim}];
    const float w0 = 1.f - u - v;
    Vec3f c;
    for (int k = 0; k < 3; ++k) {
      c[k] = w0 * mesh.vertex_colors[3 * size_t{tri[0]} + k] +
             u * mesh.vertex_colors[3 * size_t{tri[1]} + k] +
             v * mesh.vertex_colors[3 * size_t{tri[2]} + k];
    }
    return c;
  }
  return mesh.color;
}

inline Vec3f face_albedo(const std::vector<float>& colors, const Vec3f& fallback, unsigned prim) {
  if (colors.empty()) return fallback;
  const float* c = &colors[3 * size_t{prim}];
  return {c[0], c[1], c[2]};
}

// The instance transform at frame time t, as Embree interpolates it (linearly, entry by entry).
inline Transform3x4 transform_at(const Instance& inst, float t) {
  if (!inst.transform_end || t == 0.f) return inst.transform;
  Transform3x4 m;
  for (int i = 0; i < 12; ++i) m[i] = (1.f - t) * inst.transform[i] + t * (*inst.transform_end)[i];
  return m;
}

// An object-space normal (Embree reports instance hits' Ng in the prototype's space) to world
// space: the cofactor matrix of the linear part, det(M) M^-T, which needs no division and keeps
// the direction (up to sign, which two-sided shading ignores). With rows r0, r1, r2 of M, the
// rows of det(M) M^-T are r1 x r2, r2 x r0 and r0 x r1.
inline Vec3f transform_normal(const Transform3x4& m, const Vec3f& n) {
  const Vec3f r0{m[0], m[1], m[2]}, r1{m[4], m[5], m[6]}, r2{m[8], m[9], m[10]};
  return {dot(cross(r1, r2), n), dot(cross(r2, r0), n), dot(cross(r0, r1), n)};
}

// A prototype hit's corners to world space: positions by the transform, normals like ng above.
inline void transform_corners(const Transform3x4& m, Corners& c) {
  for (int i = 0; i < 3; ++i) {
    const auto a = transform_point(m, c.a[i].data());
    c.a[i] = {a[0], a[1], a[2]};
    c.n[i] = transform_normal(m, c.n[i]);
  }
}

// The corners of a hit on a mesh with vertex normals (smooth shading); false for flat meshes
// (no vertex normals) and for curves.
inline bool smooth_corners(const GeometryRef& ref, unsigned prim, float u, float v, float time,
                           Corners& c) {
  if (ref.kind == GeometryRef::Kind::kTriangles && !ref.triangles->vertex_normals.empty()) {
    const TriangleMesh& m = *ref.triangles;
    c = corners_at(m.positions, m.positions_end, m.vertex_normals, m.vertex_normals_end,
                   triangle_corners(m.indices, prim, u, v), time);
    return true;
  }
  if (ref.kind == GeometryRef::Kind::kQuads && !ref.quads->vertex_normals.empty()) {
    const QuadMesh& m = *ref.quads;
    c = corners_at(m.positions, m.positions_end, m.vertex_normals, m.vertex_normals_end,
                   quad_corners(m.indices, prim, u, v), time);
    return true;
  }
  return false;
}

// How much the transform scales a curve's radius: the largest stretch of a unit axis (the largest
// column norm of M), exact for rotations with uniform scale, an estimate for shears.
inline float max_scale(const Transform3x4& m) {
  float s = 0.f;
  for (int c = 0; c < 3; ++c) {
    s = std::max(s, std::sqrt(m[c] * m[c] + m[4 + c] * m[4 + c] + m[8 + c] * m[8 + c]));
  }
  return s;
}

inline Vec3f cosine_direction(const Vec3f& n, float u1, float u2) {
  const float r = std::sqrt(u1);
  const float phi = 2.f * kPi * u2;
  const float z = std::sqrt(std::max(0.f, 1.f - u1));
  Vec3f t, b;
  orthonormal_basis(n, t, b);
  return r * std::cos(phi) * t + r * std::sin(phi) * b + z * n;
}

inline Shading shade_hit(const Tracer& tracer, const Vec3f& origin, const Vec3f& direction,
                         float tfar, float time, const Vec3f& ng, unsigned geom_id,
                         unsigned prim_id, unsigned inst_id, float u, float v) {
  Shading s;
  const Instance* inst = nullptr;
  const GeometryRef* ref;
  if (inst_id != RTC_INVALID_GEOMETRY_ID) {
    inst = tracer.built->top[inst_id].instance;
    ref = &tracer.built->prototypes[inst->prototype][geom_id];
  } else {
    ref = &tracer.built->top[geom_id];
  }
  Vec3f n = ng;
  float radius = 0.f;
  uint32_t object_id = 0;
  switch (ref->kind) {
    case GeometryRef::Kind::kTriangles:
      s.rho = triangle_albedo(*ref->triangles, prim_id, u, v);
      object_id = ref->triangles->object_id;
      s.lambda = ref->triangles->lambda;
      if (ref->triangles->escape.active) s.escape = &ref->triangles->escape;
      break;
    case GeometryRef::Kind::kQuads:
      s.rho = face_albedo(ref->quads->face_colors, ref->quads->color, prim_id);
      object_id = ref->quads->object_id;
      s.lambda = ref->quads->lambda;
      if (ref->quads->escape.active) s.escape = &ref->quads->escape;
      break;
    case GeometryRef::Kind::kCurves: {
      const CurveSet& c = *ref->curves;
      s.rho = face_albedo(c.segment_colors, c.color, prim_id);
      object_id = c.object_id;
      s.lambda = c.lambda;
      if (c.escape.active) s.escape = &c.escape;
      const uint32_t first = c.indices[prim_id];
      const uint32_t count = c.basis == CurveBasis::kBezier ? 4u : 2u;
      for (uint32_t k = 0; k < count; ++k)
        radius = std::max(radius, c.points[4 * size_t{first + k} + 3]);
      break;
    }
    case GeometryRef::Kind::kInstance:
    case GeometryRef::Kind::kNone:
      break;  // Embree never reports these as the hit geometry
  }
  Corners corners;
  const bool smooth = smooth_corners(*ref, prim_id, u, v, time, corners);
  float footprint_scale = 1.f;  // world to the geometry's own space, for the texture footprint
  if (inst) {
    const Transform3x4 m = transform_at(*inst, time);
    const float scale = max_scale(m);
    footprint_scale = scale > 0.f ? 1.f / scale : 1.f;
    n = transform_normal(m, n);
    if (smooth) transform_corners(m, corners);
    radius *= scale;
    if (inst->object_id != kNoObject) object_id = inst->object_id;
    if (s.escape) {  // M (0, 1, 0), the second column; a degenerate transform keeps world +y
      const Vec3f up{m[1], m[5], m[9]};
      if (dot(up, up) > 0.f) s.up = normalize(up);
    }
  }
  if (ref->texture) {  // textured (masked-out texels never get here: the filter skipped them)
    const Vec3f t = texture_albedo(*ref->texture, prim_id, u, v,
                                   tfar * tracer.sample_spread * footprint_scale);
    s.rho = {s.rho[0] * t[0], s.rho[1] * t[1], s.rho[2] * t[2]};
    const std::vector<float>& offsets = ref->kind == GeometryRef::Kind::kTriangles
                                            ? ref->triangles->face_offsets
                                            : ref->quads->face_offsets;
    if (!offsets.empty()) {
      const float* o = &offsets[3 * size_t{prim_id}];
      s.rho = {s.rho[0] + o[0], s.rho[1] + o[1], s.rho[2] + o[2]};
    }
  }
  s.hit = true;
  s.distance = tfar;
  s.object_id = object_id;
  // Two-sided: the normal faces the incoming ray.
  n = normalize(n);
  if (dot(n, direction) > 0.f) n = -1.f * n;
  s.n = n;
  SmoothShading shading{n, {0.f, 0.f, 0.f}};
  if (smooth) {
    shading = smooth_shading(corners, n);
    if (dot(shading.normal, shading.normal) > 0.f) s.n = shading.normal;
  }
  if (tracer.secondary_rays) {  // primary-only renders skip this
    const Vec3f p = origin + tfar * direction;
    const float scale = std::max({std::fabs(p[0]), std::fabs(p[1]), std::fabs(p[2])}) + tfar;
    // The offset along the geometric normal (not the shading normal) keeps the ray off the face
    // it starts on; a smooth mesh's secondary rays start at Hanika's P' (shading_normal.h).
    s.origin = p + (kRayOffset * scale) * n;
    const bool offset = ref->kind != GeometryRef::Kind::kTriangles || ref->triangles->terminator_offset;
    if (smooth && offset) s.origin = s.origin + shading.offset;
    if (ref->kind == GeometryRef::Kind::kCurves) {
      s.curve_skip = kCurveSkipRadii * radius;
    }
  }
  return s;
}

// A render without secondary rays needs of a camera hit only its albedo, its normal's side and
// the extra channels; on geometry without vertex colours, vertex normals or textures, at the top
// level or under an instance that does not move, those come from the geometry's constants, the
// face colours and the instance's normal transform alone. PrimaryGeometry holds them, resolved
// once for a run of hits on the same geometry, and shade_primary() shades such a hit as
// shade_hit() does, bit for bit, without its per-hit lookups, branches and transform arithmetic
// (on a 1M-triangle mesh, 0.87 -> 0.97-0.99 of a bare Embree loop's primary-ray rate,
// BM_PrimaryRatio in tests/render/render_bench.cpp, bench/render.md).
struct PrimaryGeometry {
  unsigned geom_id = RTC_INVALID_GEOMETRY_ID, inst_id = RTC_INVALID_GEOMETRY_ID;
  bool simple = false;                 // false: shade with shade_hit()
  const float* face_colors = nullptr;  // 3 per primitive, or null for `color`
  Vec3f color{0.f, 0.f, 0.f};
  uint32_t object_id = 0;
  float lambda = 0.f;
  // Under an instance: the rows of transform_normal()'s cofactor matrix, r1 x r2, r2 x r0 and
  // r0 x r1 of the instance's (fixed) transform.
  bool transformed = false;
  Vec3f cofactor[3] = {};
};

inline PrimaryGeometry primary_geometry(const Tracer& tracer, unsigned geom_id,
                                        unsigned inst_id) {
  PrimaryGeometry g;
  g.geom_id = geom_id;
  g.inst_id = inst_id;
  const Instance* inst = nullptr;
  const GeometryRef* found = &tracer.built->top[geom_id];
  if (inst_id != RTC_INVALID_GEOMETRY_ID) {
    inst = tracer.built->top[inst_id].instance;
    // A moving instance's transform depends on the hit's time: shade_hit().
    if (inst->transform_end) return g;
    found = &tracer.built->prototypes[inst->prototype][geom_id];
    const Transform3x4& m = inst->transform;
    const Vec3f r0{m[0], m[1], m[2]}, r1{m[4], m[5], m[6]}, r2{m[8], m[9], m[10]};
    g.transformed = true;
    g.cofactor[0] = cross(r1, r2);
    g.cofactor[1] = cross(r2, r0);
    g.cofactor[2] = cross(r0, r1);
  }
  const GeometryRef& ref = *found;
  const auto set = [&](const std::vector<float>& face_colors, const Vec3f& color,
                       uint32_t object_id, float lambda) {
    g.simple = true;
    g.face_colors = face_colors.empty() ? nullptr : face_colors.data();
    g.color = color;
    g.object_id = object_id;
    g.lambda = lambda;
  };
  switch (ref.kind) {
    case GeometryRef::Kind::kTriangles: {
      const TriangleMesh& m = *ref.triangles;
      // triangle_albedo(): face colours first, then vertex colours (interpolated: shade_hit()).
      if (ref.texture || !m.vertex_normals.empty() ||
          (m.face_colors.empty() && !m.vertex_colors.empty())) {
        break;
      }
      set(m.face_colors, m.color, m.object_id, m.lambda);
      break;
    }
    case GeometryRef::Kind::kQuads:
      if (ref.texture || !ref.quads->vertex_normals.empty()) break;
      set(ref.quads->face_colors, ref.quads->color, ref.quads->object_id, ref.quads->lambda);
      break;
    case GeometryRef::Kind::kCurves:  // the radius matters to secondary rays only
      set(ref.curves->segment_colors, ref.curves->color, ref.curves->object_id,
          ref.curves->lambda);
      break;
    case GeometryRef::Kind::kInstance:
    case GeometryRef::Kind::kNone:
      break;
  }
  if (inst && inst->object_id != kNoObject) g.object_id = inst->object_id;
  return g;
}

// shade_hit()'s albedo and normal for a hit on simple geometry g (g.simple), without secondary
// rays: the rest of its Shading is g's constants and the distance.
inline void shade_primary(const PrimaryGeometry& g, const Vec3f& direction, const Vec3f& ng,
                          unsigned prim_id, Vec3f& rho, Vec3f& n) {
  if (g.face_colors) {
    const float* c = g.face_colors + 3 * size_t{prim_id};
    rho = {c[0], c[1], c[2]};
  } else {
    rho = g.color;
  }
  n = g.transformed ? normalize(Vec3f{dot(g.cofactor[0], ng), dot(g.cofactor[1], ng),
                                      dot(g.cofactor[2], ng)})
                    : normalize(ng);
  // Turned to face the ray as shade_hit() turns it. (Without a branch, by the sign bit in an
  // SSE register, it cost the mesh more than it gained the leaves, BM_PrimaryRatio.)
  if (dot(n, direction) > 0.f) n = -1.f * n;
}

// max(0, x), 0 for a NaN, as `x > 0 ? x : 0` gives it, without a branch (maxss returns its second
// operand when the comparison fails): the sun's cosine on loose leaves is positive or not at
// random, and the branch's mispredictions cost 0.93 -> 0.95 of the bare loop's rate
// (BM_PrimaryRatio/leaves_1M).
inline float positive_part(float x) {
  return _mm_cvtss_f32(_mm_max_ss(_mm_set_ss(x), _mm_setzero_ps()));
}

}  // namespace thicket::render::detail
