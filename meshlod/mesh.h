// thicket::meshlod: plain triangle-mesh data shared by decimation and error measurement.
// No OpenMesh or CGAL type appears in this module's public headers.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace thicket::meshlod {

// An indexed triangle mesh. Vertex i is positions[3i..3i+2]; triangle t is indices[3t..3t+2]
// (counter-clockwise seen from outside = front). Units are the caller's.
//
// Every attribute is per vertex and optional (empty = absent), and carried through repair,
// decimation and the progressive mesh: a vertex no collapse moved keeps its values bit for bit;
// a vertex placed at a new position gets the input's values at the input surface point nearest
// to it, interpolated on that input triangle (normals renormalised; see decimate.h).
//
// Seams. One vertex has one value of each attribute, so a point of the surface with two texture
// coordinates (a UV seam) or two normals (a hard edge split for shading) is two vertices at the
// same position, and the triangles on either side do not share an edge there: the seam is a
// boundary of the mesh's topology. Decimation never interpolates across it (the two sides are not
// adjacent), and by default keeps it closed: a boundary vertex at the position of another vertex
// is locked in place (DecimationSettings::lock_seams), so the seam keeps its input vertices.
struct Mesh {
  std::vector<float> positions;   // 3 per vertex
  std::vector<uint32_t> indices;  // 3 per triangle
  std::vector<float> vertex_colors;   // optional: 3 per vertex (linear RGB)
  std::vector<float> vertex_normals;  // optional: 3 per vertex (taken as given; need not be unit)
  std::vector<float> texcoords;       // optional: 2 per vertex (u, v)
  size_t vertex_count() const { return positions.size() / 3; }
  size_t face_count() const { return indices.size() / 3; }
};

// Throws std::invalid_argument, naming `what` and the first problem found, if `mesh` is malformed:
// positions or indices not a multiple of 3, an index >= vertex_count(), vertex_colors or
// vertex_normals neither empty nor 3 per vertex, texcoords neither empty nor 2 per vertex, a
// non-finite coordinate or attribute, or more vertices than a 32-bit signed index can hold.
// Degenerate or non-manifold triangles are *not* errors here (see DecimationResult).
void validate_mesh(const Mesh& mesh, const char* what = "mesh");

}  // namespace thicket::meshlod
