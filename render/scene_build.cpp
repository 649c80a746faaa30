// Building render()'s Embree scenes (see scene_build.h).
#include "render/scene_build.h"

#include <cstdint>
#include <cstring>
#include <string>

namespace thicket::render::detail {
namespace {

// Shares a float3 vertex array with Embree, or copies it when it has no spare capacity for
// Embree's 16-byte read of the last vertex (see triangle_mesh.h).
void set_vertices(RTCGeometry geometry, unsigned slot, const std::vector<float>& positions,
                  BuildResult& result) {
  const size_t vertices = positions.size() / 3;
  const size_t bytes = positions.size() * sizeof(float);
  if (positions.capacity() > positions.size()) {
    rtcSetSharedGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, slot, RTC_FORMAT_FLOAT3,
                               positions.data(), 0, 3 * sizeof(float), vertices);
  } else {
    void* copy = rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, slot, RTC_FORMAT_FLOAT3,
                                         3 * sizeof(float), vertices);
    if (copy) std::memcpy(copy, positions.data(), bytes);
    result.copied_bytes += bytes;
  }
  result.geometry_bytes += bytes;
}

void set_motion_vertices(RTCGeometry geometry, const std::vector<float>& positions,
                         const std::vector<float>& positions_end, BuildResult& result) {
  if (!positions_end.empty()) rtcSetGeometryTimeStepCount(geometry, 2);
  set_vertices(geometry, 0, positions, result);
  if (!positions_end.empty()) set_vertices(geometry, 1, positions_end, result);
}

// A piece of geometry's Embree mask, noting in `result` when only some rays see it.
uint32_t seen_by(const RayVisibility& visibility, BuildResult& result) {
  result.partial_visibility |= !visibility.everything();
  return embree_geometry_mask(visibility);
}

RTCBuildQuality embree_quality(BvhQuality quality) {
  switch (quality) {
    case BvhQuality::kLow: return RTC_BUILD_QUALITY_LOW;
    case BvhQuality::kHigh: return RTC_BUILD_QUALITY_HIGH;
    default: return RTC_BUILD_QUALITY_MEDIUM;
  }
}

// Attaches the geometry with Embree mask `mask` (every ray by default; ray_visibility.h).
void attach(EmbreeContext& embree, RTCScene scene, RTCGeometry geometry, unsigned id,
            const std::string& name, BvhQuality quality, uint32_t mask = 0xFFFFFFFFu) {
  rtcSetGeometryMask(geometry, mask);
  rtcSetGeometryBuildQuality(geometry, embree_quality(quality));
  rtcCommitGeometry(geometry);
  rtcAttachGeometryByID(scene, geometry, id);
  rtcReleaseGeometry(geometry);  // the scene holds the reference now
  embree.check("creating the geometry of " + name);
}

RTCGeometry new_geometry(EmbreeContext& embree, RTCGeometryType type) {
  RTCGeometry geometry = rtcNewGeometry(embree.device(), type);
  embree.check("rtcNewGeometry");
  return geometry;
}

const TextureBinding* add_triangles(EmbreeContext& embree, RTCScene scene, const TriangleMesh& mesh,
                                    unsigned id, BvhQuality quality, BuildResult& result,
                                    std::unique_ptr<TextureSampler>& textures) {
  RTCGeometry geometry = new_geometry(embree, RTC_GEOMETRY_TYPE_TRIANGLE);
  const TextureBinding* binding =
      bind_texture(geometry, textures, mesh.texture, mesh.positions, mesh.texcoords, mesh.indices,
                   false, "mesh at geometry id " + std::to_string(id));
  set_motion_vertices(geometry, mesh.positions, mesh.positions_end, result);
  rtcSetSharedGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                             mesh.indices.data(), 0, 3 * sizeof(uint32_t), mesh.triangle_count());
  attach(embree, scene, geometry, id, "mesh " + std::to_string(id), quality,
         seen_by(mesh.visibility, result));
  result.geometry_bytes += mesh.indices.size() * sizeof(uint32_t);
  result.triangles += mesh.triangle_count();
  return binding;
}

const TextureBinding* add_quads(EmbreeContext& embree, RTCScene scene, const QuadMesh& mesh,
                                unsigned id, BvhQuality quality, BuildResult& result,
                                std::unique_ptr<TextureSampler>& textures) {
  RTCGeometry geometry = new_geometry(embree, RTC_GEOMETRY_TYPE_QUAD);
  const TextureBinding* binding =
      bind_texture(geometry, textures, mesh.texture, mesh.positions, mesh.texcoords, mesh.indices,
                   true, "quad mesh at geometry id " + std::to_string(id));
  set_motion_vertices(geometry, mesh.positions, mesh.positions_end, result);
  rtcSetSharedGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT4,
                             mesh.indices.data(), 0, 4 * sizeof(uint32_t), mesh.quad_count());
  attach(embree, scene, geometry, id, "quad mesh at geometry id " + std::to_string(id), quality,
         seen_by(mesh.visibility, result));
  result.geometry_bytes += mesh.indices.size() * sizeof(uint32_t);
  result.quads += mesh.quad_count();
  return binding;
}


void add_curves(EmbreeContext& embree, RTCScene scene, const CurveSet& curves, unsigned id,
                BvhQuality quality, BuildResult& result) {
  RTCGeometry geometry = new_geometry(embree, curve_type(curves));
  const size_t points = curves.point_count();
  const int steps = curves.points_end.empty() ? 1 : 2;
  if (steps == 2) rtcSetGeometryTimeStepCount(geometry, 2);
  for (int step = 0; step < steps; ++step) {
    // Already (x, y, z, radius) per control point, 16 bytes each: shared, not copied.
    const std::vector<float>& p = step == 0 ? curves.points : curves.points_end;
    rtcSetSharedGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, static_cast<unsigned>(step),
                               RTC_FORMAT_FLOAT4, p.data(), 0, 4 * sizeof(float), points);
    result.geometry_bytes += 4 * sizeof(float) * points;
  }
  rtcSetSharedGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT,
                             curves.indices.data(), 0, sizeof(uint32_t), curves.segment_count());
  attach(embree, scene, geometry, id, "curve set at geometry id " + std::to_string(id), quality,
         seen_by(curves.visibility, result));
  result.geometry_bytes += curves.indices.size() * sizeof(uint32_t);
  result.curve_segments += curves.segment_count();
}

// with_curves: the frame holds curves anywhere (top level or a prototype), whose secondary rays
// ignore their own curve through the context filter (renderer.cpp). Embree wants the flag on
// every scene a filtered ray traverses, so it is all of the frame's scenes or none: frames
// without curves do not pay for the filter's check.
RTCScene new_scene(EmbreeContext& embree, bool with_curves, BvhQuality quality) {
  RTCScene scene = rtcNewScene(embree.device());
  embree.check("rtcNewScene");
  // Robust: watertight traversal, so meshes that tile the view leave no cracks on shared edges.
  rtcSetSceneFlags(scene, with_curves
                              ? RTC_SCENE_FLAG_ROBUST | RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION
                              : RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(scene, embree_quality(quality));
  return scene;
}

// Adds meshes, quads and curves with consecutive geometry ids from 0; returns the next free id.
template <class Source>
unsigned add_geometry(EmbreeContext& embree, RTCScene scene, const Source& source,
                      BvhQuality quality, GeometryTable& table, BuildResult& result,
                      std::unique_ptr<TextureSampler>& textures) {
  unsigned id = 0;
  for (const TriangleMesh& m : source.meshes) {
    GeometryRef ref;
    if (m.triangle_count() > 0) {
      ref.texture = add_triangles(embree, scene, m, id, quality, result, textures);
      ref.kind = GeometryRef::Kind::kTriangles;
      ref.triangles = &m;
    }
    table.push_back(ref);
    ++id;
  }
  for (const QuadMesh& q : source.quads) {
    GeometryRef ref;
    if (q.quad_count() > 0) {
      ref.texture = add_quads(embree, scene, q, id, quality, result, textures);
      ref.kind = GeometryRef::Kind::kQuads;
      ref.quads = &q;
    }
    table.push_back(ref);
    ++id;
  }
  for (const CurveSet& c : source.curves) {
    GeometryRef ref;
    if (c.segment_count() > 0) {
      add_curves(embree, scene, c, id, quality, result);
      ref.kind = GeometryRef::Kind::kCurves;
      ref.curves = &c;
    }
    table.push_back(ref);
    ++id;
  }
  return id;
}

}  // namespace

// Binds a mesh's textures (a sampler for the frame on the first one) and, for an alpha mask only,
// installs the filter that makes its masked texels holes: geometry without a mask has no filter
// and traces exactly as before.
const TextureBinding* bind_texture(RTCGeometry geometry, std::unique_ptr<TextureSampler>& textures,
                                   const SurfaceTexture& texture,
                                   const std::vector<float>& positions,
                                   const std::vector<float>& texcoords,
                                   const std::vector<uint32_t>& indices, bool quads,
                                   const std::string& name) {
  if (texture.empty()) return nullptr;
  if (!textures) textures = std::make_unique<TextureSampler>();
  const TextureBinding* binding = nullptr;
  try {
    binding = textures->bind(texture, positions, texcoords, indices, quads, name);
  } catch (...) {
    // A texture that cannot be read: the geometry is not attached yet, so nothing else holds it.
    rtcReleaseGeometry(geometry);
    throw;
  }
  if (binding->alpha) {
    rtcSetGeometryUserData(geometry, const_cast<TextureBinding*>(binding));
    rtcSetGeometryIntersectFilterFunction(geometry, alpha_filter);
    rtcSetGeometryOccludedFilterFunction(geometry, alpha_filter);
  }
  return binding;
}

RTCGeometryType curve_type(const CurveSet& c) {
  const bool flat = c.shape == CurveShape::kFlat;
  if (c.basis == CurveBasis::kLinear) {
    // Round linear curves are cones joined by spheres, so a polyline has no gaps at its joints.
    return flat ? RTC_GEOMETRY_TYPE_FLAT_LINEAR_CURVE : RTC_GEOMETRY_TYPE_ROUND_LINEAR_CURVE;
  }
  return flat ? RTC_GEOMETRY_TYPE_FLAT_BEZIER_CURVE : RTC_GEOMETRY_TYPE_ROUND_BEZIER_CURVE;
}

namespace {

// Prototypes first, and only those an instance uses: a scene never pays for an unused asset.
std::vector<bool> used_prototypes(const Scene& scene) {
  std::vector<bool> used(scene.prototypes.size(), false);
  for (const Instance& inst : scene.instances) used[inst.prototype] = true;
  return used;
}

// Connected or loose (bvh_quality.h): more than two faces a vertex on average, or at most two.
void count(size_t faces, size_t corners, size_t vertices, BvhPrimitives& n) {
  (corners > 2 * vertices ? n.connected : n.loose) += faces;
}

template <class Source>
void count_primitives(const Source& source, BvhPrimitives& n) {
  for (const TriangleMesh& m : source.meshes) {
    count(m.triangle_count(), m.indices.size(), m.positions.size() / 3, n);
  }
  for (const QuadMesh& q : source.quads) {
    count(q.quad_count(), q.indices.size(), q.positions.size() / 3, n);
  }
}

}  // namespace

BvhPrimitives bvh_primitives(const Scene& scene) {
  const std::vector<bool> used = used_prototypes(scene);
  BvhPrimitives n;
  count_primitives(scene, n);
  n.connected += scene.instances.size();
  for (size_t p = 0; p < scene.prototypes.size(); ++p) {
    if (used[p]) count_primitives(scene.prototypes[p], n);
  }
  return n;
}

BuiltScene build_scene(EmbreeContext& embree, const Scene& scene, BvhQuality quality) {
  BuiltScene built;
  BuildResult& result = built.result;
  const std::vector<bool> used = used_prototypes(scene);
  bool with_curves = !scene.curves.empty();
  for (size_t p = 0; p < scene.prototypes.size(); ++p) {
    with_curves |= used[p] && !scene.prototypes[p].curves.empty();
  }
  embree.prototypes().assign(scene.prototypes.size(), nullptr);
  built.prototypes.resize(scene.prototypes.size());
  for (size_t p = 0; p < scene.prototypes.size(); ++p) {
    if (!used[p]) continue;
    RTCScene proto = new_scene(embree, with_curves, quality);
    embree.prototypes()[p] = proto;
    add_geometry(embree, proto, scene.prototypes[p], quality, built.prototypes[p], result,
                 built.textures);
    rtcCommitScene(proto);
    embree.check("building prototype " + std::to_string(p));
  }

  embree.scene() = new_scene(embree, with_curves, quality);
  RTCScene top = embree.scene();
  unsigned id = add_geometry(embree, top, scene, quality, built.top, result, built.textures);
  for (const Instance& inst : scene.instances) {
    RTCGeometry geometry = new_geometry(embree, RTC_GEOMETRY_TYPE_INSTANCE);
    rtcSetGeometryInstancedScene(geometry, embree.prototypes()[inst.prototype]);
    if (inst.transform_end) {
      rtcSetGeometryTimeStepCount(geometry, 2);
      rtcSetGeometryTransform(geometry, 1, RTC_FORMAT_FLOAT3X4_ROW_MAJOR,
                              inst.transform_end->data());
    }
    rtcSetGeometryTransform(geometry, 0, RTC_FORMAT_FLOAT3X4_ROW_MAJOR, inst.transform.data());
    // An instance's mask holds path bits only, so the test Embree makes before entering it sees
    // only which paths it belongs to.
    attach(embree, top, geometry, id, "instance at geometry id " + std::to_string(id), quality,
           embree_instance_mask(inst.paths));
    result.path_shares |= !inst.paths.everything();
    GeometryRef ref;
    ref.kind = GeometryRef::Kind::kInstance;
    ref.instance = &inst;
    built.top.push_back(ref);
    ++id;
    ++result.instances;
  }
  rtcCommitScene(top);
  embree.check("rtcCommitScene");
  // A texture lookup that fails while the frame is traced is thrown by the frame's check.
  if (built.textures) built.textures->report_failures_to(embree.failures());
  return built;
}

}  // namespace thicket::render::detail
