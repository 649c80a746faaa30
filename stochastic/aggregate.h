// An aggregate: many small disconnected elements (leaves, blades, hairs), as plain arrays.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "stochastic/contrast.h"
#include "stochastic/element_scaling.h"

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
  // Optional, one per element: how the element is enlarged (element_scaling.h). Empty means
  // every element is scaled in two dimensions, as before per-element kinds existed.
  std::vector<ElementScaling> scaling;

  size_t element_count() const { return colors.size(); }
  size_t triangle_count() const { return indices.size() / 3; }
};

// Throws std::invalid_argument naming the first inconsistency (offsets not monotone, an index
// outside its element, sizes that disagree, a group id out of range, a non-finite coordinate).
void validate(const Aggregate& aggregate);

// The same elements rearranged so that element order[i] of `in` becomes element i of the
// result: the result is stored in priority order. order must be a permutation.
Aggregate reorder(const Aggregate& in, const std::vector<uint32_t>& order);

// A read-only view of the first `available` elements of an aggregate of `total_elements`
// elements stored in priority order, in the same layout as Aggregate (offsets are global into
// positions and indices). It is what simplify() reads, so the elements can live in an
// Aggregate or in a memory-mapped element file (element_file.h) without a copy. Only elements
// [0, available) may be accessed; vertex_offsets and triangle_offsets hold available + 1 entries.
struct AggregateView {
  size_t total_elements = 0;  // N: element i sits at x = (i + 0.5) / N in the priority order
  size_t available = 0;
  size_t group_count = 0;
  const float* positions = nullptr;
  const uint32_t* indices = nullptr;
  const uint32_t* vertex_offsets = nullptr;
  const uint32_t* triangle_offsets = nullptr;
  const Color* colors = nullptr;
  const uint32_t* groups = nullptr;
  const ElementScaling* scaling = nullptr;  // null: every element two-dimensional
};

// A view of every element of `aggregate`, valid while it lives and is not modified.
AggregateView view_of(const Aggregate& aggregate);

}  // namespace thicket::stochastic
