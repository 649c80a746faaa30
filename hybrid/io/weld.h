// Welding coincident vertices, so that geometry that looks connected counts as connected.
#pragma once

#include "hybrid/io/triangle_soup.h"

namespace thicket::hybrid {

// Merges vertices closer than relative_tolerance times the soup's bounding-box diagonal (each
// onto the first of its cluster, in index order, so the result is deterministic) and drops
// vertices no face uses. Returns the number of vertices removed. STL files store every triangle
// with its own corners, and many exporters split vertices at UV or normal seams: without this,
// one mesh would classify as thousands of disconnected triangles. Only positions are merged:
// the soup's per-corner normals and texture coordinates are untouched, and
// extract_element_detail splits a vertex again where its corners' values differ. Per-vertex
// colours are the exception, having no per-corner form: vertices merge only where their colours
// are equal too, and one that differs from its neighbour within the tolerance is moved onto it
// instead (exactly coincident, so classify still counts them as connected and decimation keeps
// the pair as a colour seam).
size_t weld_vertices(TriangleSoup& soup, double relative_tolerance = 1e-6);

}  // namespace thicket::hybrid
