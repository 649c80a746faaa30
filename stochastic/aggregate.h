// An aggregate: many small disconnected elements (leaves, blades, hairs), as plain arrays.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "stochastic/contrast.h"

namespace thicket::stochastic {

// Element e owns the vertices [vertex_offsets[e], vertex_offsets[e+1]) and the triangles
// [triangle_offsets[e], triangle_offsets[e+1]); its triangles index only its own vertices
// (indices are global into positions). Keeping each element contiguous is what lets a prefix
// of the elements be read, copied and rendered without touching the rest.
struct Aggregate {
  std::vector<float> positions;            // 3 per vertex
  std::vector<uint32_t> indices;           // 3 per triangle
  std::vector<uint32_t> vertex_offsets{0};   // N + 1
  std::vector<uint32_t> triangle_offsets{0}; // N + 1
  std::vector<Color> colors;               // one per element (linear RGB albedo)
  std::vector<uint32_t> groups;            // one per element: index into the group list
  size_t group_count = 1;

  size_t element_count() const { return colors.size(); }
  size_t triangle_count() const { return indices.size() / 3; }
};

// Throws std::invalid_argument naming the first inconsistency (offsets not monotone, an index
// outside its element, sizes that disagree, a group id out of range, a non-finite coordinate).
void validate(const Aggregate& aggregate);

// The same elements rearranged so that element order[i] of `in` becomes element i of the
// result: the result is stored in priority order. order must be a permutation.
Aggregate reorder(const Aggregate& in, const std::vector<uint32_t>& order);

}  // namespace thicket::stochastic
