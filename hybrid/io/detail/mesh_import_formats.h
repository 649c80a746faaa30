// internal: the format readers behind load_mesh(); not installed.
#pragma once

#include <string>

#include "hybrid/io/triangle_soup.h"

namespace thicket::hybrid {

TriangleSoup load_ply(const std::string& path);  // CGAL's PLY reader; colours per face or vertex
TriangleSoup load_stl(const std::string& path);  // CGAL's STL reader (ASCII or binary)

}  // namespace thicket::hybrid
