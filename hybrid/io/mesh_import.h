// Reading meshes from files into a TriangleSoup.
#pragma once

#include <string>

#include "hybrid/io/triangle_soup.h"

namespace thicket::hybrid {

// Reads .obj (with its .mtl materials: each material becomes a group and its diffuse colour the
// faces' colour), .ply (per-face or per-vertex colours), .off (COFF face colours) or .stl, chosen
// by the file extension, or .gltf / .glb (gltf_import.h: every instance of the default scene
// flattened in world space, COLOR_0 as vertex colours, base colours as face colours). Normals and texture coordinates are kept per face corner (TriangleSoup)
// from .obj (vn, vt: when every corner has one) and .ply (vertex nx ny nz; s t, u v, texture_u
// texture_v or texture_s texture_t). Polygons are triangulated; coincident vertices are welded
// (weld.h: positions only, corners keep their own normals and uvs). Throws InputError naming the
// file and, where it can, the line: missing file, malformed or truncated content, indices out of
// range, non-finite coordinates, normals or texture coordinates, no faces at all.
TriangleSoup load_mesh(const std::string& path);

}  // namespace thicket::hybrid
