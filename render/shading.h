// internal: what render() computes at a camera ray's hit: the albedo, the normal facing the ray
// (in world space for an instance), and where secondary rays start; and the cosine-weighted
// directions of the sky rays. Not part of the public API.
#pragma once

#include <cstdint>
#include <limits>

#include "render/image.h"
#include "render/lighting.h"
#include "render/renderer.h"
#include "render/scene_build.h"
#include "render/thin_lens_camera.h"
#include "render/vec3.h"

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
};

// What a camera sample's hit needs for shading and the extra channels.
struct Shading {
  bool hit = false;
  Vec3f n, rho, origin;  // unit normal facing the camera ray; albedo; secondary-ray origin
  // A curve hit: secondary rays ignore hits on this segment and its neighbours in the same
  // geometry and instance nearer than `distance` (see kCurveSkipRadii); geom is
  // RTC_INVALID_GEOMETRY_ID for any other hit, whose secondary rays count every hit.
  struct OwnCurve {
    unsigned geom = RTC_INVALID_GEOMETRY_ID, prim = 0, inst = RTC_INVALID_GEOMETRY_ID;
    float distance = 0.f;
  } own_curve;
  float distance = std::numeric_limits<float>::infinity();
  uint32_t object_id = kNoObject;
  float lambda = 0.f;
};

// The shading of a camera ray (origin, direction) that hit Embree geometry geom_id, primitive
// prim_id (inside instance inst_id, or RTC_INVALID_GEOMETRY_ID) at distance tfar, frame time
// `time`, with geometric normal ng and hit coordinates (u, v), all as Embree reports them.
Shading shade_hit(const Tracer& tracer, const Vec3f& origin, const Vec3f& direction, float tfar,
                  float time, const Vec3f& ng, unsigned geom_id, unsigned prim_id, unsigned inst_id,
                  float u, float v);

}  // namespace thicket::render::detail
