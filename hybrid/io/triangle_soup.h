// Imported geometry before classification: triangles with optional per-face or per-vertex colour
// and group.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace thicket::hybrid {

// A material's textures (OBJ .mtl map_Kd and map_d, resolved to paths a process can open):
// the albedo image, multiplied by the face colours, and the alpha mask (render::SurfaceTexture).
struct GroupTexture {
  std::string albedo;  // empty: none
  std::string alpha;   // empty: opaque
  float alpha_cutoff = 0.5f;
  bool empty() const { return albedo.empty() && alpha.empty(); }
};

struct TriangleSoup {
  std::vector<float> positions;     // 3 per vertex
  std::vector<uint32_t> indices;    // 3 per triangle
  std::vector<float> face_colors;   // 3 per triangle (linear RGB albedo), or empty
  std::vector<float> vertex_colors;  // 3 per vertex (linear RGB albedo), or empty
  std::vector<uint32_t> face_groups;  // material / group id per triangle, or empty
  std::vector<std::string> group_names;
  // The textures of each group (parallel to group_names), or empty when no group has any.
  std::vector<GroupTexture> group_textures;
  // Optional per-corner attributes, indexed as OBJ stores them: corner k of triangle t has the
  // normal normals[3 * normal_indices[3t + k]..] and the texture coordinates
  // texcoords[2 * texcoord_indices[3t + k]..]. Each index array is empty or has 3 per triangle;
  // welding merges positions only, so a corner keeps its own normal and uv (extract_element_detail
  // splits a vertex again where its corners' values differ: a UV seam or a hard edge).
  std::vector<float> normals;  // 3 per normal
  std::vector<uint32_t> normal_indices;
  std::vector<float> texcoords;  // 2 per texture coordinate (u, v)
  std::vector<uint32_t> texcoord_indices;
  // A face colour is the face's and a vertex colour its vertex's: where either differs between
  // the faces around a vertex (a colour seam), extract_element_detail splits the vertex as it
  // does at a UV seam, so no colour is blended across the seam. With both, face_colors wins.

  size_t vertex_count() const { return positions.size() / 3; }
  size_t face_count() const { return indices.size() / 3; }
};

}  // namespace thicket::hybrid
