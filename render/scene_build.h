// internal: render()'s Embree scenes: one for the top level and one per prototype an instance uses
// (two-level instancing), with the table from Embree's geometry ids back to thicket's geometry.
// Not part of the public API.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "render/bvh_quality.h"
#include "render/embree_device.h"
#include "render/mesh.h"
#include "render/texture_sampler.h"

namespace thicket::render::detail {

// What a hit needs to know about the geometry it hit.
struct GeometryRef {
  enum class Kind { kNone, kTriangles, kQuads, kCurves, kInstance } kind = Kind::kNone;
  const TriangleMesh* triangles = nullptr;
  const QuadMesh* quads = nullptr;
  const CurveSet* curves = nullptr;
  const Instance* instance = nullptr;
  const TextureBinding* texture = nullptr;  // a textured triangle or quad mesh; else null
};

// Geometry of one Embree scene, indexed by geometry id.
using GeometryTable = std::vector<GeometryRef>;

struct BuildResult {
  size_t geometry_bytes = 0, copied_bytes = 0, triangles = 0, quads = 0, curve_segments = 0,
         instances = 0;
  // Some geometry is seen by only some rays (ray_visibility.h): secondary rays then carry
  // their slot in the ray mask. Without it every ray's mask is all ones, as it always was.
  bool partial_visibility = false;
  // Some instance is seen by a share of the camera paths only: every ray then carries its
  // sample's path slot too.
  bool path_shares = false;
};

struct BuiltScene {
  // Created only when some geometry is textured; the bindings and Embree's filter user data
  // point into it. Declared first so that it outlives the tables.
  std::unique_ptr<TextureSampler> textures;
  GeometryTable top;
  std::vector<GeometryTable> prototypes;  // empty table = prototype not used
  BuildResult result;
};

// Binds a mesh's textures in `textures` (created on the first) and, for an alpha mask, installs
// the filter that makes its masked texels holes for every ray. Returns the binding, or null for
// an untextured mesh. On an error (an image that cannot be read) releases `geometry`, not yet
// attached, and throws.
const TextureBinding* bind_texture(RTCGeometry geometry, std::unique_ptr<TextureSampler>& textures,
                                   const SurfaceTexture& texture,
                                   const std::vector<float>& positions,
                                   const std::vector<float>& texcoords,
                                   const std::vector<uint32_t>& indices, bool quads,
                                   const std::string& name);

// The Embree geometry type of a curve set: its basis and shape (flat ribbons or round tubes).
RTCGeometryType curve_type(const CurveSet& curves);

// The primitives build_scene() hands Embree whose BVH the quality changes (bvh_quality.h):
// triangles and quads of the top level and of each prototype an instance uses (once), and one
// per instance.
BvhPrimitives bvh_primitives(const Scene& scene);

// Builds the scene's Embree scenes in `embree` (its scene() and prototypes()) at `quality`
// (kAuto builds MEDIUM: the renderer resolves kAuto, bvh_quality.h). The tables point into
// `scene`, which must outlive the result; vertex buffers are shared with Embree when they have
// spare capacity (see triangle_mesh.h).
BuiltScene build_scene(EmbreeContext& embree, const Scene& scene,
                       BvhQuality quality = BvhQuality::kMedium);

}  // namespace thicket::render::detail
