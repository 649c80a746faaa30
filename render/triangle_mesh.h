// An indexed triangle mesh: the connected meshes (element detail) and loose leaf triangles.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "render/escape_weights.h"
#include "render/ray_visibility.h"
#include "render/texture.h"
#include "render/vec3.h"

namespace thicket::render {

// An indexed triangle mesh in world space. Colours are linear RGB albedo in [0, 1].
//
// Lifetime: render() shares `positions`, `positions_end` and `indices` with Embree
// (rtcSetSharedGeometryBuffer), so the mesh must stay alive and unchanged until render() returns.
//
// Padding: Embree reads each vertex with a 16-byte load, so the last vertex needs one readable
// float after it. When positions.capacity() > positions.size() the buffer is shared as is;
// otherwise render() copies the positions into a padded Embree buffer (reported in
// RenderStats::copied_geometry_bytes). Producers that care: positions.reserve(3 * n + 1).
//
// Motion: `positions_end`, when not empty, holds the same vertices at frame time 1 (positions is
// frame time 0); Embree interpolates linearly between the two (two time steps). This deformation
// blur roughly halves ray speed; rigid motion is cheaper through an Instance's transform_end.
struct TriangleMesh {
  std::vector<float> positions;      // 3 floats per vertex (world space), frame time 0
  std::vector<uint32_t> indices;     // 3 per triangle, each < vertex count
  std::vector<float> face_colors;    // linear RGB albedo, 3 per triangle; or empty
  std::vector<float> vertex_colors;  // linear RGB albedo, 3 per vertex (interpolated); or empty
  Vec3f color{0.5f, 0.5f, 0.5f};     // used when both colour arrays are empty
  uint32_t object_id = 0;            // written to the object-id channel (0xFFFFFFFF = "none")
  float lambda = 1.f;  // the stochastic detail level this mesh was rendered at (1 = everything);
                       // only read for the lambda channel (Image::lambda), never for shading
  std::vector<float> positions_end;  // 3 floats per vertex at frame time 1; or empty (static)
  RayVisibility visibility;          // which rays see it (ray_visibility.h); default: all
  // What an escaping secondary ray from this geometry is worth (escape_weights.h): set on a
  // simplified aggregate's kept elements by the visibility calibration; default: 1.
  EscapeWeights escape;
  // Smooth shading (see renderer.h): 3 floats per vertex, need not be unit, pointing to the front
  // side; interpolated over each triangle for shading. Empty: flat, every hit shaded with its
  // face's geometric normal. Read in place, never copied, under the lifetime rule above.
  std::vector<float> vertex_normals;
  // The normals at frame time 1, with positions_end; or empty (vertex_normals at every time).
  std::vector<float> vertex_normals_end;
  // Whether secondary rays from a smooth hit start at Hanika's P' (shading_normal.h) rather than
  // on the face. Off for a surface that other geometry grows from (a furball's skin under its
  // hair roots): P' lies up to the facets' deviation from the smooth surface above the face, so
  // on a coarse level it starts shadow rays past the roots and the skin shows through its own
  // coat's shadow (measured: the furball 4 % brighter decimated, smooth against flat).
  bool terminator_offset = true;
  // Textures (texture.h): 2 floats (u, v) per vertex, required when `texture` is not empty;
  // otherwise ignored. Read in place under the lifetime rule above.
  std::vector<float> texcoords;
  SurfaceTexture texture;
  // Textured only, optional: 3 floats per triangle added to the albedo, which is then
  // face_offsets + colour * texel per channel (a simplified card's texels pulled toward its
  // group's mean, stochastic/simplify.h); empty: colour * texel.
  std::vector<float> face_offsets;
  size_t triangle_count() const { return indices.size() / 3; }
};

}  // namespace thicket::render
