#include "render/visibility_probe.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "render/embree_device.h"
#include "render/sampling.h"
#include "render/scene_build.h"
#include "render/shading.h"
#include "render/vec_math.h"

namespace thicket::render {
namespace {

using detail::cosine_direction;
using detail::dot;
using detail::EmbreeContext;
using detail::FlushDenormalsScope;
using detail::normalize;
using detail::orthonormal_basis;

// Geometry ids in the probe's scenes: the triangles, then the curves.
constexpr unsigned kTriangleGeometry = 0, kCurveGeometry = 1;

// One Embree scene of the geometry, in buffers of Embree's own (padded as it needs): triangles
// two-sided, curves of the renderer's own type (flat ribbons facing the ray, scene_build.h).
RTCScene build(EmbreeContext& embree, const ProbeGeometry& geometry,
               std::unique_ptr<detail::TextureSampler>& textures) {
  RTCScene scene = rtcNewScene(embree.device());
  const bool curves = geometry.curves && geometry.curves->segment_count() > 0;
  // The own-curve filter below runs through the intersect context, which needs the flag.
  rtcSetSceneFlags(scene, curves ? RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION : RTC_SCENE_FLAG_NONE);
  const size_t triangles = geometry.triangles ? geometry.triangles->triangle_count() : 0;
  if (triangles > 0) {
    const TriangleMesh& mesh = *geometry.triangles;
    const size_t vertices = mesh.positions.size() / 3;
    RTCGeometry g = rtcNewGeometry(embree.device(), RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* p = static_cast<float*>(rtcSetNewGeometryBuffer(
        g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), vertices));
    std::copy(mesh.positions.begin(), mesh.positions.end(), p);
    auto* i = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(
        g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(uint32_t), triangles));
    std::copy(mesh.indices.begin(), mesh.indices.end(), i);
    // An alpha mask's holes are holes for the probe's rays too (cards), as for the renderer's.
    detail::bind_texture(g, textures, mesh.texture, mesh.positions, mesh.texcoords, mesh.indices,
                         false, "the probe's mesh");
    rtcCommitGeometry(g);
    rtcAttachGeometryByID(scene, g, kTriangleGeometry);
    rtcReleaseGeometry(g);
  }
  if (curves) {
    const CurveSet& c = *geometry.curves;
    RTCGeometry cg = rtcNewGeometry(embree.device(), detail::curve_type(c));
    auto* cp = static_cast<float*>(rtcSetNewGeometryBuffer(
        cg, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4, 4 * sizeof(float), c.point_count()));
    std::copy(c.points.begin(), c.points.end(), cp);
    auto* ci = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(
        cg, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT, sizeof(uint32_t), c.segment_count()));
    std::copy(c.indices.begin(), c.indices.end(), ci);
    rtcCommitGeometry(cg);
    rtcAttachGeometryByID(scene, cg, kCurveGeometry);
    rtcReleaseGeometry(cg);
  }
  rtcCommitScene(scene);
  embree.check("building the probe's scene");
  return scene;
}

// A cosine ray from a curve ignores that curve's segment and its chain's neighbours over the
// renderer's skip distance (shading.h kCurveSkipRadii), as the renderer's secondary rays do; other
// curves occlude from the start.
struct OwnCurveContext {
  RTCIntersectContext context;  // first: Embree passes &context to the filter
  const CurveSet* curves = nullptr;
  unsigned prim = 0;
  float distance = 0.f;
};

void ignore_own_curve(const RTCFilterFunctionNArguments* args) {
  const auto* own = reinterpret_cast<const OwnCurveContext*>(args->context);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] != -1) continue;
    if (RTCHitN_geomID(args->hit, args->N, i) != kCurveGeometry) continue;
    if (own->curves->same_or_adjacent(own->prim, RTCHitN_primID(args->hit, args->N, i)) &&
        RTCRayN_tfar(args->ray, args->N, i) < own->distance) {
      args->valid[i] = 0;
    }
  }
}

struct RayOutcome {
  bool hit = false, visible = false;
  int bin = 0;  // of cos(v, w) and cos(up, w)
};

// The largest radius of a curve segment's control points (the renderer's, shading.h).
float segment_radius(const CurveSet& c, unsigned prim) {
  const uint32_t first = c.indices[prim];
  const uint32_t count = c.basis == CurveBasis::kBezier ? 4u : 2u;
  float radius = 0.f;
  for (uint32_t k = 0; k < count; ++k) radius = std::max(radius, c.points[4 * size_t{first + k} + 3]);
  return radius;
}

// Probe ray k: its direction and aim from four hashed numbers, then the cosine ray from two more.
RayOutcome trace(RTCScene seen, RTCScene occluding, const ProbeGeometry& seen_geometry,
                 bool same_curves, const VisibilityProbe& probe, size_t k) {
  const PixelRandom random(probe.seed, static_cast<uint32_t>(k >> 32), static_cast<uint32_t>(k));
  auto u = [&](uint32_t d) { return random.uniform(0, d); };
  const float z = 1.f - 2.f * u(0), phi = 6.2831853f * u(1);
  const float s = std::sqrt(std::max(0.f, 1.f - z * z));
  const bool fixed = dot(probe.view_direction, probe.view_direction) > 0.f;
  const Vec3f d = fixed ? probe.view_direction : Vec3f{s * std::cos(phi), s * std::sin(phi), z};
  Vec3f a, b;
  orthonormal_basis(d, a, b);
  const float r = probe.radius * std::sqrt(u(2)), t = 6.2831853f * u(3);
  const float x = r * std::cos(t), y = r * std::sin(t);
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit h{};
  for (int c = 0; c < 3; ++c) {
    (&h.ray.org_x)[c] = probe.centre[c] + x * a[c] + y * b[c] - 2.f * probe.radius * d[c];
  }
  h.ray.dir_x = d[0], h.ray.dir_y = d[1], h.ray.dir_z = d[2];
  h.ray.tnear = 0.f, h.ray.tfar = 1e30f, h.ray.mask = ~0u;
  h.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(seen, &context, &h);
  if (h.hit.geomID == RTC_INVALID_GEOMETRY_ID) return {};
  Vec3f n = normalize(Vec3f{h.hit.Ng_x, h.hit.Ng_y, h.hit.Ng_z});
  if (dot(n, d) > 0) n = Vec3f{-n[0], -n[1], -n[2]};  // two-sided: facing the probe ray
  const Vec3f w = cosine_direction(n, u(4), u(5));
  // Off the surface by a millionth of the sphere, so a flat element never meets itself.
  const float offset = 1e-6f * probe.radius;
  RTCRay shadow{};
  for (int c = 0; c < 3; ++c) {
    (&shadow.org_x)[c] = (&h.ray.org_x)[c] + h.ray.tfar * d[c] + offset * n[c];
  }
  shadow.dir_x = w[0], shadow.dir_y = w[1], shadow.dir_z = w[2];
  shadow.tnear = 0.f, shadow.tfar = 1e30f, shadow.mask = ~0u;
  OwnCurveContext own;
  rtcInitIntersectContext(&own.context);
  if (h.hit.geomID == kCurveGeometry && same_curves) {
    own.curves = seen_geometry.curves;
    own.prim = h.hit.primID;
    own.distance = detail::kCurveSkipRadii * segment_radius(*own.curves, h.hit.primID);
    own.context.filter = ignore_own_curve;
  }
  rtcOccluded1(occluding, &own.context, &shadow);
  const int bin = cosine_bin(-dot(d, w), probe.view_bins) * probe.elevation_bins +
                  cosine_bin(dot(probe.up, w), probe.elevation_bins);
  // Embree sets tfar to -inf when occluded.
  return {true, shadow.tfar >= 0.f, bin};
}

}  // namespace

ProbeResult probe_visibility(const TriangleMesh& seen, const TriangleMesh& occluding,
                             const VisibilityProbe& probe) {
  return probe_visibility(ProbeGeometry{&seen, nullptr}, ProbeGeometry{&occluding, nullptr}, probe);
}

ProbeResult probe_visibility(const ProbeGeometry& seen, const ProbeGeometry& occluding,
                             const VisibilityProbe& probe) {
  if (probe.view_bins < 1 || probe.elevation_bins < 1) {
    throw std::invalid_argument("probe_visibility: fewer than 1 bin");
  }
  FlushDenormalsScope denormals;
  EmbreeContext embree;
  std::unique_ptr<detail::TextureSampler> textures;  // outlives the scenes that bind it
  // One scene when the probe looks at what it tests against (an aggregate's own visibility):
  // half the build.
  const bool same_geometry =
      seen.triangles == occluding.triangles && seen.curves == occluding.curves;
  RTCScene a = build(embree, seen, textures);
  RTCScene b = same_geometry ? a : build(embree, occluding, textures);
  // The own-curve skip applies where the cosine ray leaves the curves it is tested against.
  const bool same_curves = seen.curves != nullptr && seen.curves == occluding.curves;
  std::vector<RayOutcome> outcomes(probe.rays);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, probe.rays, 4096),
                    [&](const tbb::blocked_range<size_t>& range) {
                      FlushDenormalsScope thread_denormals;
                      for (size_t k = range.begin(); k < range.end(); ++k) {
                        outcomes[k] = trace(a, b, seen, same_curves, probe, k);
                      }
                    });
  rtcReleaseScene(a);
  if (b != a) rtcReleaseScene(b);
  embree.check("probing visibility");
  ProbeResult result;
  const size_t bins = size_t(probe.view_bins) * size_t(probe.elevation_bins);
  result.bin_hits.assign(bins, 0);
  result.bin_lit.assign(bins, 0);
  size_t lit = 0;
  for (const RayOutcome& o : outcomes) {
    if (!o.hit) continue;
    ++result.hits, lit += o.visible;
    ++result.bin_hits[size_t(o.bin)], result.bin_lit[size_t(o.bin)] += o.visible;
  }
  if (result.hits > 0) {
    const double p = double(lit) / double(result.hits);
    result.visibility = p;
    result.standard_error = std::sqrt(p * (1 - p) / double(result.hits));
  }
  return result;
}

}  // namespace thicket::render
