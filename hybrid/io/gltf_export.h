// Writing simplified geometry as glTF 2.0 (.gltf: one JSON file, the buffer embedded; .glb:
// binary), with tinygltf. Each simplified copy is written once, as a mesh; every placement of
// it is a node, so a thousand instances of one plant cost one plant and a thousand small nodes.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "hybrid/io/simplified_part.h"
#include "render/camera.h"

namespace thicket::hybrid {

// GLB's header and chunk lengths are uint32: a .glb holds at most 2^32 - 1 bytes in all.
constexpr uint64_t kGlbMaxBytes = 0xFFFFFFFFull;
// The size of a .glb of a JSON chunk of `json_bytes` and a binary chunk of `bin_bytes` (none
// when 0): the 12-byte header, and each chunk's 8-byte header and content padded to 4 bytes.
uint64_t glb_bytes(uint64_t json_bytes, uint64_t bin_bytes);
// Throws InputError naming `path` and the size when a .glb of these chunks is over kGlbMaxBytes.
void check_glb_size(const std::string& path, uint64_t json_bytes, uint64_t bin_bytes);

class GltfWriter {
 public:
  GltfWriter();
  ~GltfWriter();
  GltfWriter(const GltfWriter&) = delete;
  GltfWriter& operator=(const GltfWriter&) = delete;

  // Adds the parts as one mesh (a triangle primitive per part with triangles; occluder parts are
  // never geometry of the object and are left out) and returns its index. Attributes: POSITION;
  // NORMAL when the part has vertex normals (normalized; left out, and said, when one has no
  // length); TEXCOORD_0 when it has texture coordinates (v flipped: glTF's origin is the top);
  // COLOR_0 as linear float RGB, as glTF defines it: the vertex colours, else the face colours
  // (a vertex is split where its faces' colours differ, so every face keeps its own), else
  // `color`; components outside [0, 1], which glTF cannot hold, are clamped and said. One
  // material: base colour 1, metallic 0, roughness 1 (COLOR_0 is the albedo), double-sided.
  // `extras` (JSON, e.g. the object's plan) goes into the mesh's extras.
  size_t add_mesh(const std::string& name, const std::vector<const SimplifiedPart*>& parts,
                  const std::array<float, 3>& color, const nlohmann::json& extras = {});
  // A node of the scene showing mesh `mesh` (an index add_mesh returned) at `transform`, row-major
  // 3x4 (world = M * p + t, render/instance.h's layout), written as the node's matrix.
  void add_node(const std::string& name, size_t mesh, const std::array<float, 12>& transform,
                const nlohmann::json& extras = {});
  // The camera as a glTF perspective camera on its own node (looking down its -z, y up), its
  // depth range covering every node added before write().
  void set_camera(const render::PinholeCamera& camera);
  // Curve segments of the parts added: glTF has no curve primitive, so they are not in the file.
  size_t curve_segments() const;

  // Writes the file, format by extension (.gltf or .glb), atomically (files/atomic_file.h).
  // Throws InputError for another extension or a .glb over kGlbMaxBytes (checked before
  // anything is written), std::runtime_error for a failed write.
  void write(const std::string& path) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// One mesh at the origin: write_parts (mesh_export.h) for .gltf and .glb.
void write_gltf(const std::string& path, const std::vector<const SimplifiedPart*>& parts,
                const std::array<float, 3>& color, const nlohmann::json& extras = {});

bool is_gltf_path(const std::string& path);  // .gltf or .glb, in any case

}  // namespace thicket::hybrid
