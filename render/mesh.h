// Plain-data geometry handed to the renderer. The renderer never owns or copies these arrays where
// it can avoid it: Embree reads the vectors in place for the duration of one render() call.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace thicket::render {

using Vec3f = std::array<float, 3>;

// An indexed triangle mesh in world space. Colours are linear RGB albedo in [0, 1].
//
// Lifetime: render() shares `positions` and `indices` with Embree (rtcSetSharedGeometryBuffer), so
// the mesh must stay alive and unchanged until render() returns.
//
// Padding: Embree reads each vertex with a 16-byte load, so the last vertex needs one readable
// float after it. When positions.capacity() > positions.size() the buffer is shared as is;
// otherwise render() copies the positions into a padded Embree buffer (reported in
// RenderStats::copied_geometry_bytes). Producers that care: positions.reserve(3 * n + 1).
struct TriangleMesh {
  std::vector<float> positions;      // 3 floats per vertex (world space)
  std::vector<uint32_t> indices;     // 3 per triangle, each < vertex count
  std::vector<float> face_colors;    // linear RGB albedo, 3 per triangle; or empty
  std::vector<float> vertex_colors;  // linear RGB albedo, 3 per vertex (interpolated); or empty
  Vec3f color{0.5f, 0.5f, 0.5f};     // used when both colour arrays are empty
  uint32_t object_id = 0;            // written to the object-id channel (0xFFFFFFFF = "none")
  size_t triangle_count() const { return indices.size() / 3; }
};

// Everything render() traces. Mesh i keeps its index as its Embree geometry id.
struct Scene {
  std::vector<TriangleMesh> meshes;
};

}  // namespace thicket::render
