// Imported geometry before classification: triangles with optional per-face colour and group.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace thicket::hybrid {

struct TriangleSoup {
  std::vector<float> positions;     // 3 per vertex
  std::vector<uint32_t> indices;    // 3 per triangle
  std::vector<float> face_colors;   // 3 per triangle (linear RGB albedo), or empty
  std::vector<uint32_t> face_groups;  // material / group id per triangle, or empty
  std::vector<std::string> group_names;

  size_t vertex_count() const { return positions.size() / 3; }
  size_t face_count() const { return indices.size() / 3; }
};

}  // namespace thicket::hybrid
