// Vertex normals for meshes that arrive without them, so that they can be shaded smooth.
#pragma once

#include "hybrid/io/triangle_soup.h"
#include "meshlod/mesh.h"

namespace thicket::hybrid {

// Gives every corner of `soup` a normal (soup.normals, soup.normal_indices), replacing any it
// had: around each vertex, the faces are split into fans at crease edges (an edge whose two faces'
// normals differ by more than crease_angle_degrees; boundary and non-manifold edges also end a
// fan), and the corners of a fan share the mean of its faces' normals weighted by each face's
// area and its angle at the vertex (G. Thürmer, C. Wüthrich, "Computing Vertex Normals from
// Polygonal Facets", 1998, for the angle; the area so that slivers count little). A smooth
// surface gets one normal per vertex; a hard edge gets one per side, which
// extract_element_detail turns into a seam so that the edge stays hard (or, when creases split
// more than kMaxNormalSplitFraction of the vertices, as on an 8-vertex cube, drops: the mesh then
// renders flat, which is as hard).
// crease_angle_degrees in [0, 180]: 0 splits every edge between faces that are not coplanar
// (flat), 180 splits none. Deterministic; O(corners log(valence)).
// Throws std::invalid_argument for a crease angle outside [0, 180].
void compute_vertex_normals(TriangleSoup& soup, double crease_angle_degrees);

// The same weights on an indexed mesh's own topology: every vertex's normal becomes the area-
// and angle-weighted mean of its faces' normals (a vertex none of whose faces has an area keeps
// the one it had). No crease test: the mesh's seams (vertex copies, see meshlod::Mesh) are its
// creases. For decimated levels of meshes whose normals were computed at import: carried normals
// are the input's at single points, which on a surface rough at the scale of the removed detail
// (the demo's rock) differ from the level's own surface more than its faces do
// (bench/meshlod.md); the level's own normals follow what is left. Throws std::invalid_argument
// if the mesh's normals are not 3 per vertex.
void recompute_vertex_normals(meshlod::Mesh& mesh);

}  // namespace thicket::hybrid
