// thicket::meshlod: cleaning a triangle mesh before decimation.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "meshlod/mesh.h"

namespace thicket::meshlod {

// What repair_mesh removed or found. Every count is of input elements.
struct RepairReport {
  size_t degenerate_faces = 0;   // removed: a triangle repeating a vertex index (no area, no edge)
  size_t duplicate_faces = 0;    // removed: the same three vertices as an earlier triangle (either
                                 // orientation); the first one is kept
  size_t reoriented_faces = 0;   // kept, flipped: wound against their neighbours across a
                                 // manifold edge; each connected part keeps the orientation most
                                 // of its faces had
  size_t nonmanifold_faces = 0;  // removed: a third face on an edge, a face against its
                                 // neighbours' orientation, or one making a vertex "complex"
                                 // (OpenMesh's halfedge structure cannot hold them)
  size_t isolated_vertices = 0;  // removed: referenced by no remaining triangle
  size_t zero_area_faces = 0;    // kept: distinct indices but collinear/coincident positions
                                 // (decimation collapses them first, they cost nothing)
  size_t boundary_edges = 0;     // kept: edges with one face (holes and open borders stay open;
                                 // decimation keeps them in place with boundary planes)
  size_t faces_removed() const { return degenerate_faces + duplicate_faces + nonmanifold_faces; }
  // Holes are not filled: a small boundary loop may be a missing triangle or a designed opening
  // (an open box's rim has 4 edges), and the mesh cannot tell which.
};

struct RepairSettings {
  // Removing faces at non-manifold edges/vertices leaves small holes there, which is harmless when
  // few faces are involved; when more than this fraction of the input's faces would go, the mesh
  // is rejected instead (it is probably a triangle soup or an aggregate, not a surface).
  // In [0, 1]; 0.05 by default.
  double max_nonmanifold_fraction = 0.05;
};

struct RepairedMesh {
  Mesh mesh;  // vertex_colors kept iff the input had them
  RepairReport report;
  std::vector<uint32_t> source_vertex;  // for each output vertex, its input vertex
  std::vector<uint32_t> source_face;    // for each output triangle, its input triangle
};

// Reorients faces wound against their neighbours and removes what decimation cannot use (see
// RepairReport), keeping the order of what remains; the output is an oriented 2-manifold (possibly with boundary) that OpenMesh imports whole.
// A clean mesh comes back unchanged. Never crashes on any mesh validate_mesh accepts.
// Throws std::invalid_argument with a message naming the problem if the mesh is malformed
// (validate_mesh), has no usable triangle left, or more than max_nonmanifold_fraction of its faces
// are non-manifold.
RepairedMesh repair_mesh(const Mesh& mesh, const RepairSettings& settings = {});

}  // namespace thicket::meshlod
