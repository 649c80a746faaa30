// An indexed quad mesh: leaves and blades modelled as one quad each, traced by Embree as quads
// (half the primitives of the same leaves split into triangles).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "render/escape_weights.h"
#include "render/ray_visibility.h"
#include "render/texture.h"
#include "render/vec3.h"

namespace thicket::render {

// Quad q is (indices[4q], ..., indices[4q+3]) in order around its boundary; Embree splits it into
// the triangles (v0 v1 v3) and (v2 v3 v1), so non-planar quads render as those two triangles.
// Lifetime and padding rules as for TriangleMesh (triangle_mesh.h): positions, positions_end and
// indices are shared with Embree until render() returns.
struct QuadMesh {
  std::vector<float> positions;      // 3 floats per vertex (world space), frame time 0
  std::vector<uint32_t> indices;     // 4 per quad, each < vertex count
  std::vector<float> face_colors;    // linear RGB albedo, 3 per quad; or empty
  Vec3f color{0.5f, 0.5f, 0.5f};     // used when face_colors is empty
  uint32_t object_id = 0;            // written to the object-id channel
  float lambda = 1.f;                // detail level, for the lambda channel only
  std::vector<float> positions_end;  // 3 floats per vertex at frame time 1; or empty (static)
  RayVisibility visibility;          // which rays see it (ray_visibility.h); default: all
  // What an escaping secondary ray from this geometry is worth (escape_weights.h): set on a
  // simplified aggregate's kept elements by the visibility calibration; default: 1.
  EscapeWeights escape;
  // Smooth shading, as for TriangleMesh: 3 floats per vertex, or empty (flat); interpolated over
  // each of the quad's two triangles.
  std::vector<float> vertex_normals;
  std::vector<float> vertex_normals_end;  // at frame time 1, with positions_end; or empty
  // Textures, as for TriangleMesh: 2 floats (u, v) per vertex when `texture` is not empty.
  std::vector<float> texcoords;
  SurfaceTexture texture;
  // Textured only, optional: 3 floats per quad added to the albedo, which is then
  // face_offsets + colour * texel per channel (a simplified card's texels pulled toward its
  // group's mean, stochastic/simplify.h); empty: colour * texel.
  std::vector<float> face_offsets;
  size_t quad_count() const { return indices.size() / 4; }
};

}  // namespace thicket::render
