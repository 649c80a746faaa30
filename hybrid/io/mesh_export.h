// Writing simplified geometry for other renderers and tools.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "hybrid/io/simplified_part.h"

namespace thicket::hybrid {

// Writes the parts as one mesh, format by extension, with a colour on every vertex (a face's
// colour on its corners, a vertex shared by faces of different colours copied once per colour;
// parts with no colour get default_color). Colours are written sRGB-encoded, as other software
// reads them:
//   .ply  binary little-endian; vertex x y z, then nx ny nz when every part has normals and s t
//         (texture coordinates, Blender's names) when every part has them (float), red green
//         blue (uchar, sRGB); face vertex_indices (uchar count, uint indices) and group (int, -1
//         for element-detail faces, else the element's group id; load_mesh reads it back);
//   .obj  v x y z r g b (sRGB floats in [0, 1]), vt u v and vn x y z for the parts that have
//         them (one per vertex), and f lines (v/vt/vn, v/vt or v//vn where the part has them);
//   .off  COFF: x y z r g b a per vertex (sRGB bytes, alpha 255), triangles.
// Returns what the format could not carry of what the parts hold (normals or uvs in OFF, groups
// in OBJ or OFF, attributes only some parts have in PLY), one sentence each, for the caller to
// say. Written to a temporary file and renamed into place. Throws InputError for an unknown
// extension and std::runtime_error for a failed write.
std::vector<std::string> write_parts(const std::string& path,
                                     const std::vector<const SimplifiedPart*>& parts,
                                     const std::array<float, 3>& default_color = {0.5f, 0.5f,
                                                                                  0.5f});

}  // namespace thicket::hybrid
