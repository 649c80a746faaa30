// thicket::meshlod: plain triangle-mesh data shared by decimation and error measurement.
// No OpenMesh or CGAL type appears in this module's public headers.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace thicket::meshlod {

// An indexed triangle mesh. Vertex i is positions[3i..3i+2]; triangle t is indices[3t..3t+2]
// (counter-clockwise seen from outside = front). Units are the caller's.
struct Mesh {
  std::vector<float> positions;   // 3 per vertex
  std::vector<uint32_t> indices;  // 3 per triangle
  std::vector<float>
      vertex_colors;  // optional: 3 per vertex (linear RGB), carried through decimation
  size_t vertex_count() const { return positions.size() / 3; }
  size_t face_count() const { return indices.size() / 3; }
};

// Throws std::invalid_argument, naming `what` and the first problem found, if `mesh` is malformed:
// positions or indices not a multiple of 3, an index >= vertex_count(), vertex_colors neither empty
// nor 3 per vertex, a non-finite coordinate, or more vertices than a 32-bit signed index can hold.
// Degenerate or non-manifold triangles are *not* errors here (see DecimationResult).
void validate_mesh(const Mesh& mesh, const char* what = "mesh");

}  // namespace thicket::meshlod
