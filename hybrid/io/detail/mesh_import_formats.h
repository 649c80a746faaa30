// internal: the format readers behind load_mesh(); not installed.
#pragma once

#include <string>

#include "hybrid/io/triangle_soup.h"

namespace thicket::hybrid {

// CGAL's PLY reader: colours per face and per vertex (uchar: sRGB-encoded; float: linear), the
// face property group (thicket's own output), normals and texture coordinates.
TriangleSoup load_ply(const std::string& path);
// CGAL's OFF reader (after off_check): [ST][C][N]OFF, vertex and face colours (sRGB-encoded;
// CGAL reads them as bytes), normals and texture coordinates.
TriangleSoup load_off(const std::string& path);

// What off_check found in a well-formed ASCII OFF file.
struct OffLayout {
  bool textures = false, colors = false, normals = false;  // ST, C, N in the header
  bool vertex_colors = false;                              // vertex lines carry a colour (C only)
  bool vertex_extras = false;  // vertex lines carry more numbers than the header's layout
  bool face_colors = false;    // some face line ends in a colour
  size_t header_offset = 0;    // byte offset of the header keyword in the file
};
// Checks the file's structure line by line before CGAL reads it (CGAL says only "false" and
// trusts the header's counts): throws InputError naming the file, the line and the problem.
OffLayout off_check(const std::string& path);
TriangleSoup load_stl(const std::string& path);  // CGAL's STL reader (ASCII or binary)

}  // namespace thicket::hybrid
