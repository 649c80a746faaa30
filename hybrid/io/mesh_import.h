// Reading meshes from files into a TriangleSoup.
#pragma once

#include <string>

#include "hybrid/io/triangle_soup.h"

namespace thicket::hybrid {

// Reads .obj (with its .mtl materials: each material becomes a group and its diffuse colour the
// faces' colour, taken as linear), .ply, .off or .stl, chosen by the file extension, or .gltf /
// .glb (gltf_import.h: every instance of the default scene flattened in world space, COLOR_0 as
// vertex colours, base colours as face colours).
// Colours, decoded to linear albedo (hybrid/io/srgb.h):
//   .ply  per vertex and per face red green blue: uchar is sRGB-encoded (the convention Blender,
//         MeshLab and assimp follow), float or double linear; the face property group (thicket's
//         own output; -1 = none) becomes the face's group, "group N";
//   .obj  "v x y z r g b" (when every vertex has one): sRGB-encoded floats in [0, 1], as Blender
//         and MeshLab write them;
//   .off  [ST][C][N]OFF through CGAL's reader: vertex and face colours (sRGB-encoded; bytes
//         0..255 when all three are integers, else floats 0..1, as CGAL decides), normals and
//         texture coordinates; face colours need a COFF header (off_check.cpp refuses a plain OFF with
//         them, and any line CGAL's scanner could read otherwise than it does).
// Normals and texture coordinates are kept per face corner (TriangleSoup) from .obj (vn, vt: when
// every corner has one), .ply (vertex nx ny nz; s t, u v, texture_u texture_v or texture_s
// texture_t) and .off. Polygons are triangulated; coincident vertices are welded (weld.h:
// positions only, corners keep their own normals and uvs; vertices of different colours stay
// apart). Throws InputError naming the file and, where it can, the line: missing file, malformed
// or truncated content, indices out of range, non-finite coordinates, normals, texture
// coordinates or colours, no faces at all.
TriangleSoup load_mesh(const std::string& path);

}  // namespace thicket::hybrid
