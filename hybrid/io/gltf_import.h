// Reading glTF 2.0 (.gltf with embedded or external buffers, and .glb) into TriangleSoups, with
// tinygltf (Debian's libtinygltf, linked as its shared library: its implementation is compiled
// there, not in thicket).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "hybrid/io/triangle_soup.h"

namespace thicket::hybrid {

// One placement of a mesh: world = M * p + t, row-major 3x4 (render/instance.h's layout), the
// product of the node's ancestors' transforms, its own (matrix or TRS) and, for
// EXT_mesh_gpu_instancing, the instance's TRS. Doubles: composed hierarchies keep float precision.
struct GltfInstance {
  size_t mesh = 0;
  std::array<double, 12> transform{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};
  std::string name;  // the node's name (EXT_mesh_gpu_instancing: "name[k]")
};

// The most a glTF file may hold once read, counted over its meshes (each once) and again over
// every placed instance: a TriangleSoup's vertex indices and face ids are uint32. A small file
// can ask for more (one accessor read by many meshes, EXT_mesh_gpu_instancing with a long count,
// many nodes): the totals are checked before anything of that size is allocated.
constexpr uint64_t kGltfMaxVertices = 0xFFFFFFFFull;   // 2^32 - 1
constexpr uint64_t kGltfMaxTriangles = 0xFFFFFFFFull;  // 2^32 - 1

struct GltfAsset {
  // Every mesh the scene uses, once, in its own space: all its triangle primitives. Attributes
  // (TriangleSoup): POSITION; NORMAL and TEXCOORD_0 as per-corner attributes indexed like the
  // positions, kept when every primitive of the mesh has them (v flipped to OBJ's convention,
  // origin at the bottom); COLOR_0 (vec3 or vec4, float or normalized unsigned byte or short,
  // linear as glTF defines it) times the material's baseColorFactor as vertex_colors; without
  // COLOR_0 in any primitive, baseColorFactor as face_colors. Each material is a group: the
  // meshes' face_groups index group_names below, their own group_names are empty (one list per
  // file, not one per mesh: 15,000 meshes of a file of 50,000 materials would copy it 15,000
  // times).
  std::vector<TriangleSoup> meshes;
  std::vector<std::string> group_names;  // the file's materials, then "(no material)"
  std::vector<std::string> mesh_names;
  std::vector<GltfInstance> instances;  // every node of the default scene that shows a mesh
};

// Reads the default scene (else the first; a file without scenes: every root node). Throws
// InputError naming the file and what is wrong: bad JSON or GLB container, a missing or short
// buffer, an index (accessor, buffer view, buffer, mesh, node, material) out of range, an
// accessor reaching past its buffer view, sparse accessors or ones without a buffer view,
// primitives that are not triangles, a node hierarchy with a cycle, non-finite values, no
// triangles at all, more vertices or triangles than kGltfMaxVertices / kGltfMaxTriangles in its
// meshes or once its instances are placed.
GltfAsset read_gltf(const std::string& path);

// The asset flattened for load_mesh (mesh_import.h): every instance's triangles in world space,
// normals transformed by the inverse transpose, winding reversed under mirroring transforms (glTF
// makes the front face follow the determinant's sign). Attributes are kept when every instance
// has them; vertex colours fill in baseColorFactor for meshes without COLOR_0.
TriangleSoup flatten_gltf(const GltfAsset& asset, const std::string& path);
TriangleSoup load_gltf(const std::string& path);

}  // namespace thicket::hybrid
