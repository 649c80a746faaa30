// Writing simplified geometry for other renderers and tools.
#pragma once

#include <string>
#include <vector>

#include "hybrid/io/simplified_part.h"

namespace thicket::hybrid {

// Writes the parts as one mesh, format by extension:
//   .ply  binary little-endian; vertex x y z, then nx ny nz when every part has normals and s t
//         (texture coordinates, Blender's names) when every part has them (float); face
//         vertex_indices (uchar count, uint indices), red green blue (uchar, the linear albedo
//         times 255) and group (uint, -1 for element-detail faces, else the element's group id);
//   .obj  v x y z [r g b] (vertex colours when every part has them), vt u v and vn x y z for the
//         parts that have them (one per vertex), and f lines (v/vt/vn, v/vt or v//vn where the
//         part has them, else v);
//   .off  OFF, or COFF with per-face colours (no normals or texture coordinates).
// Written to a temporary file and renamed into place. Throws InputError for an unknown
// extension and std::runtime_error for a failed write.
void write_parts(const std::string& path, const std::vector<const SimplifiedPart*>& parts,
                 const std::array<float, 3>& default_color = {0.5f, 0.5f, 0.5f});

}  // namespace thicket::hybrid
