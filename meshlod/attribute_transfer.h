// internal: vertex attributes as the collapse engine carries them: interleaved per vertex
// (AttributeLayout), copied between Mesh and that layout. Not part of the public API; used by
// collapse_engine.cpp, input_surface.cpp, repair.cpp, decimate.cpp and progressive_mesh.cpp.
#pragma once

#include <vector>

#include "meshlod/mesh.h"

namespace thicket::meshlod::detail {

// Largest attribute stride (colour 3 + normal 3 + texcoord 2).
constexpr int kMaxStride = 8;

// The per-vertex attributes of a Mesh, interleaved: [colour (3)] [normal (3)] [texcoord (2)],
// each present iff the mesh has it.
struct AttributeLayout {
  int color = -1, normal = -1, texcoord = -1;  // offsets into one vertex's attributes, -1 = absent
  int stride = 0;
  explicit AttributeLayout(const Mesh& m) {
    if (!m.vertex_colors.empty()) color = stride, stride += 3;
    if (!m.vertex_normals.empty()) normal = stride, stride += 3;
    if (!m.texcoords.empty()) texcoord = stride, stride += 2;
  }
  AttributeLayout() = default;
  // The mesh's attributes interleaved, stride per vertex.
  std::vector<float> interleave(const Mesh& m) const;
  // Appends one vertex's interleaved attributes `a` to the mesh's attribute arrays.
  void append_to(Mesh& m, const float* a) const;
};

}  // namespace thicket::meshlod::detail
