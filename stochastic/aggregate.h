// An aggregate: many small disconnected elements (leaves, blades, hairs), as plain arrays.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "stochastic/contrast.h"
#include "stochastic/curves.h"
#include "stochastic/element_scaling.h"

namespace thicket::stochastic {

// An element is either triangles or a curve (curves.h), never both.
//
// Triangles: element e owns the vertices [vertex_offsets[e], vertex_offsets[e+1]) and the
// triangles [triangle_offsets[e], triangle_offsets[e+1]); its triangles index only its own
// vertices (indices are global into positions).
//
// Curves: element e owns the control points [curve_point_offsets[e], curve_point_offsets[e+1])
// and the segments [curve_segment_offsets[e], curve_segment_offsets[e+1]); each segment's first
// control point (curve_indices, global into curve_points) is such that all the
// points_per_segment(curve_basis) points it reads are the element's own. curve_points and
// curve_indices are Embree's vertex (RTC_FORMAT_FLOAT4: x, y, z, radius) and index
// (RTC_FORMAT_UINT) buffers as they are. One basis for the whole aggregate. A curve element has
// no vertices and no triangles (its vertex and triangle ranges are empty); a triangle element
// has no control points. Both curve offset arrays empty means no element is a curve (what
// code written before curves existed builds, and still may).
//
// Keeping each element contiguous in every array, in element order, is what lets a prefix of
// the elements be read, copied and rendered without touching the rest: the first m elements
// are the first vertex_offsets[m] vertices, curve_point_offsets[m] control points, and so on.
struct Aggregate {
  std::vector<float> positions;            // 3 per vertex
  std::vector<uint32_t> indices;           // 3 per triangle
  std::vector<uint32_t> vertex_offsets{0};   // N + 1
  std::vector<uint32_t> triangle_offsets{0}; // N + 1
  std::vector<Color> colors;               // one per element (linear RGB albedo)
  std::vector<uint32_t> groups;            // one per element: index into the group list
  size_t group_count = 1;
  // Optional, one per element: how the element is enlarged (element_scaling.h). Empty means
  // every triangle element is scaled in two dimensions, as before per-element kinds existed.
  // Curves are always scaled in width (their radius); a curve's entry, if present, must say
  // ElementScaling::width (choose_scaling does).
  std::vector<ElementScaling> scaling;
  // Textured elements (cards: a quad whose alpha mask shows only a leaf), all optional:
  // texcoords, 2 per vertex, carried to the renderer with the positions; coverage, one per
  // element in (0, 1], the fraction of its area the mask keeps (Eq 3 and 6's area is the
  // covered area, statistics.h); texture_means, one per element, the mean texel colour under
  // the mask, so that colors[e] (Eq 13's element colour) is the element's multiplier of its
  // texture times this mean. Each is empty or has one entry per vertex / element.
  std::vector<float> texcoords;
  std::vector<float> coverage;
  std::vector<Color> texture_means;

  CurveBasis curve_basis = CurveBasis::bezier;
  std::vector<float> curve_points;              // 4 per control point: x, y, z, radius
  std::vector<uint32_t> curve_indices;          // 1 per segment: its first control point
  std::vector<uint32_t> curve_point_offsets;    // N + 1, or empty: no curves
  std::vector<uint32_t> curve_segment_offsets;  // N + 1, or empty: no curves

  size_t element_count() const { return colors.size(); }
  size_t triangle_count() const { return indices.size() / 3; }
  size_t curve_point_count() const { return curve_points.size() / 4; }
  size_t curve_segment_count() const { return curve_indices.size(); }
  bool has_curves() const { return !curve_point_offsets.empty(); }
  bool is_curve(size_t e) const {
    return has_curves() && curve_point_offsets[e + 1] > curve_point_offsets[e];
  }
};

// Appends one element of triangles: vertex_count vertices (3 floats each) and triangle_count
// triangles whose indices (3 each) count from the element's first vertex. Keeps the curve
// offsets (when the aggregate has them) and the scaling kinds (when present: `kind` is
// stored) in step. Nothing is validated here; validate() checks the result.
void append_triangle_element(Aggregate& aggregate, const float* positions, size_t vertex_count,
                             const uint32_t* local_indices, size_t triangle_count,
                             const Color& color, uint32_t group,
                             ElementScaling kind = ElementScaling::area);

// Appends one curve element: a single chain of point_count control points (4 floats each:
// x, y, z, radius) in the aggregate's curve_basis, its segments from chain_segments(). Creates
// the curve offset arrays (zero ranges for the elements before) on the first curve. Throws
// std::invalid_argument for a point count that makes no chain in that basis.
void append_curve_element(Aggregate& aggregate, const float* points, size_t point_count,
                          const Color& color, uint32_t group);

// Throws std::invalid_argument naming the first inconsistency (offsets not monotone, an index
// outside its element, sizes that disagree, a group id out of range, a non-finite coordinate;
// for curves: an unknown basis, a negative or non-finite radius, a segment reading control
// points outside its element, an element with both triangles and a curve, a curve with no
// segment, a curve whose scaling kind is not width).
void validate(const Aggregate& aggregate);

// The same elements rearranged so that element order[i] of `in` becomes element i of the
// result: the result is stored in priority order. order must be a permutation.
Aggregate reorder(const Aggregate& in, const std::vector<uint32_t>& order);

// A read-only view of elements [first, available) of an aggregate of `total_elements`
// elements stored in priority order, in the same layout as Aggregate (offsets are global into
// positions, indices, curve_points and curve_indices). It is what simplify() reads, so the
// elements can live in an Aggregate or in a memory-mapped element file (element_file.h)
// without a copy. Only elements [first, available) may be accessed, and offset entries
// [first, available]. A prefix (first = 0) is what the kept elements need; the far end of the
// order (available = total_elements) is what an occluder set needs (occluders.h).
struct AggregateView {
  size_t total_elements = 0;  // N: element i sits at x = (i + 0.5) / N in the priority order
  size_t first = 0;
  size_t available = 0;
  size_t group_count = 0;
  const float* positions = nullptr;
  const uint32_t* indices = nullptr;
  const uint32_t* vertex_offsets = nullptr;
  const uint32_t* triangle_offsets = nullptr;
  const Color* colors = nullptr;
  const uint32_t* groups = nullptr;
  const ElementScaling* scaling = nullptr;  // null: every triangle element two-dimensional
  // Textured elements (Aggregate::texcoords, coverage, texture_means): null when absent.
  const float* texcoords = nullptr;
  const float* coverage = nullptr;
  const Color* texture_means = nullptr;
  // Curves: all four null when no element is a curve.
  CurveBasis curve_basis = CurveBasis::bezier;
  const float* curve_points = nullptr;      // 4 per control point: x, y, z, radius
  const uint32_t* curve_indices = nullptr;  // first control point per segment
  const uint32_t* curve_point_offsets = nullptr;
  const uint32_t* curve_segment_offsets = nullptr;

  bool has_curves() const { return curve_point_offsets != nullptr; }
};

// A view of every element of `aggregate`, valid while it lives and is not modified.
AggregateView view_of(const Aggregate& aggregate);

}  // namespace thicket::stochastic
