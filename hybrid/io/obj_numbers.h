// What tinyobjloader does not check in an OBJ file: it reads "nan", "1e999" and "abc" as numbers
// and wraps face indices such as 99999999999999999999 into valid ones, and it follows `mtllib`
// to anything (a FIFO, /dev/zero). check_obj_numbers reads the file once before tinyobjloader
// does and refuses these with the file, the line and what is wrong.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace thicket::hybrid {

// Throws InputError ("PATH:LINE: ...") when a v/vn/vt line holds a token that is not a finite
// number, a face index is not an integer, is 0, or lies outside the vertices, normals or
// texture coordinates the file defines, or an mtllib names something other than a regular file
// of at most 256 MiB. Returns whether every vertex line carries a colour ("v x y z r g b").
// face_corners, when given, receives the corner count of every face of 3 or more corners, in
// the file's order: tinyobjloader keeps a polygon's count in a byte (a 1,000-gon reads as 232
// corners), and its importer takes the counts from here.
bool check_obj_numbers(const std::string& path, std::vector<uint32_t>* face_corners = nullptr);

}  // namespace thicket::hybrid
