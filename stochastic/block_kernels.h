// Internal to stochastic (simplify.cpp): the per-block passes of simplify's straight blocks
// other than the scaling (scale_block.h), with vector paths on processors with AVX-512. Each
// gives the bits its scalar loop gives: the same IEEE float operations lane by lane.
#pragma once

#include <cstddef>
#include <cstdint>

#include "stochastic/contrast.h"
#include "stochastic/element_scaling.h"
#include "stochastic/statistics.h"

namespace thicket::stochastic {

// Whether offsets[j] = offsets[0] + j * step for j <= count: a block whose elements all have
// `step` vertices (or triangles).
bool uniform_offsets(const uint32_t* offsets, size_t count, uint32_t step);

// Whether none of the count kinds is width scaling.
bool all_area(const ElementScaling* kinds, size_t count);

// Whether s[i] > 0 for every i < count (false for a NaN): no element of the block dropped.
bool all_positive(const double* s, size_t count);

// out[j] = in[j] + shift for j < n (the indices of a block whose elements are all kept).
void shift_indices(const uint32_t* in, size_t n, uint32_t shift, uint32_t* out);

// The group means as a table a vector register can index: rgb[3 g + k] = groups[g].mean[k]
// for the first ten groups. `fits`: the statistics have at most ten groups.
struct GroupMeans {
  alignas(64) float rgb[32] = {};
  bool fits = false;
};
GroupMeans group_means(const AggregateStatistics& st);

// Eq 13 for `count` consecutive elements of two triangles each: element i's colour pulled to
// its group's mean at alpha[i] (correct_contrast's c_mean + alpha (c - c_mean)), written to
// both its triangles, 6 floats per element into out.
void pull_quad_colors(const Color* colors, const uint32_t* groups, const AggregateStatistics& st,
                      const GroupMeans& means, const float* alpha, size_t count, float* out);

}  // namespace thicket::stochastic
