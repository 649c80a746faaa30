// Vertex normals for meshes that arrive without them, so that they can be shaded smooth.
#pragma once

#include "hybrid/io/triangle_soup.h"

namespace thicket::hybrid {

// Gives every corner of `soup` a normal (soup.normals, soup.normal_indices), replacing any it
// had: around each vertex, the faces are split into fans at crease edges (an edge whose two faces'
// normals differ by more than crease_angle_degrees; boundary and non-manifold edges also end a
// fan), and the corners of a fan share the mean of its faces' normals weighted by each face's
// area and its angle at the vertex (G. Thürmer, C. Wüthrich, "Computing Vertex Normals from
// Polygonal Facets", 1998, for the angle; the area so that slivers count little). A smooth
// surface gets one normal per vertex; a hard edge gets one per side, which
// extract_element_detail turns into a seam so that the edge stays hard.
// crease_angle_degrees in [0, 180]: 0 splits every edge between faces that are not coplanar
// (flat), 180 splits none. Deterministic; O(corners log(valence)).
// Throws std::invalid_argument for a crease angle outside [0, 180].
void compute_vertex_normals(TriangleSoup& soup, double crease_angle_degrees);

}  // namespace thicket::hybrid
