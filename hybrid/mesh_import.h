// Reading meshes from files into a TriangleSoup.
#pragma once

#include <string>

#include "hybrid/triangle_soup.h"

namespace thicket::hybrid {

// Reads .obj (with its .mtl materials: each material becomes a group and its diffuse colour the
// faces' colour; polygons are triangulated) or .off (COFF face colours too). The format is
// chosen by the file extension. Throws InputError naming the file and, where it can, the line:
// missing file, malformed or truncated content, indices out of range, non-finite coordinates,
// no faces at all.
TriangleSoup load_mesh(const std::string& path);

}  // namespace thicket::hybrid
