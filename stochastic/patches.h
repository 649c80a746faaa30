// Lambda within one object (section 3.1, the rats of Figure 12): elements grown over a surface
// (hair, fur, grass on a mesh) are stored patch by patch, each patch in its own stratified
// priority order, and each patch gets its own lambda and contrast from its own screen size and
// blur, so the near side of a rat keeps its hairs while the far side or the blurred tail
// loses them. Every patch preserves its own area (the band integrates to 1 per patch), so
// neighbouring patches at different lambda show the same coverage in expectation; each
// patch's lambda changing continuously over frames never pops (section 3.5).
//
// Smooth transitions between patches: with a PatchBlend, lambda is not a step at a patch's
// border but blended between neighbouring patches by where each element is, so the density
// of kept elements (and their size) changes continuously across the surface. An element's
// lambda depends only on its position, never on its rank, so its expected area is still
// preserved exactly.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "stochastic/aggregate.h"
#include "stochastic/simplify.h"
#include "stochastic/statistics.h"

namespace thicket::stochastic {

// A priority order for patched elements: elements grouped by patch (patch 0 first), each
// patch's elements in the stratified order of stratified_priority_order(), seeded per patch.
// patch_of_element has one entry per element, values < patch_count. patch_offsets receives
// patch_count + 1 offsets into the reordered aggregate.
std::vector<uint32_t> patch_priority_order(const Aggregate& aggregate,
                                           const std::vector<uint32_t>& patch_of_element,
                                           uint32_t patch_count, uint64_t seed,
                                           std::vector<uint32_t>* patch_offsets);

// A patch's level: Eq 1 for this patch (its own lambda_size * lambda_blur) and its Eq 23.
using PatchLevel = DetailLevel;

// Where each patch's lambda reaches. Patch q's weight at a point x is
//   w_q(x) = max(0, 1 - d(x, box_q) / reach_q),
// reach_q half the distance from box_q's centre to the nearest other patch's centre (half the
// patch spacing, whatever the boxes' shapes: a slab's box is as wide as the object): 1 inside
// its box, 0 half a patch away from it. The boxes are around the elements' anchors (roots), so
// patches tile the surface without overlapping. An element in patch p gets
//   lambda(x) = sum_q w_q(x) lambda_q / sum_q w_q(x)
// over p and its neighbours (alpha alike). Every w_q is continuous in x, so lambda(x) is: at
// a border between two patches it is their mean, and it reaches a patch's own lambda half a
// patch inside it (at the centre of a grid of patches: lambda interpolated between centres).
struct PatchBlend {
  std::vector<std::array<float, 3>> lo, hi;  // each patch's box around its elements' anchors
  std::vector<float> reach;
  // Patch p's neighbours, neighbors[neighbor_offsets[p] .. neighbor_offsets[p + 1]): every
  // other patch q whose reach touches box p, d(box_p, box_q) < reach_q.
  std::vector<uint32_t> neighbor_offsets, neighbors;
  size_t patch_count() const { return reach.size(); }
};

// Builds the blend for patches with these boxes (one per patch, lo <= hi; empty patches may
// have inverted boxes and take no part). Every element's anchor must lie in its own patch's
// box. Throws std::invalid_argument if the sizes differ.
PatchBlend make_patch_blend(const std::vector<std::array<float, 3>>& lo,
                            const std::vector<std::array<float, 3>>& hi);

// The blend of a patched aggregate (stored patch by patch, [patch_offsets[p], patch_offsets[p +
// 1])), from boxes around each patch's anchors, the points simplify_patches blends at (a
// curve's root, a triangle element's vertex centroid): not around whole elements, whose boxes
// overlap their neighbours' (hair leans over the next patch) and would blend far inside them.
PatchBlend patch_blend_of(const Aggregate& prioritized, const std::vector<uint32_t>& patch_offsets);

// The blended level at point x of an element of patch p.
PatchLevel blended_level(const PatchBlend& blend, const std::vector<PatchLevel>& levels, size_t p,
                         const float* x);

// The largest lambda an element of patch p can get: its own or a neighbour's. The patch's
// prefix is read up to this lambda's band.
double patch_read_lambda(const PatchBlend* blend, const std::vector<PatchLevel>& levels, size_t p);

// Elements simplify_patches reads with these levels: each patch's band prefix at
// patch_read_lambda (its own lambda without a blend).
size_t patch_elements_read(const std::vector<uint32_t>& patch_offsets,
                           const std::vector<PatchLevel>& levels, double transition,
                           const PatchBlend* blend);

// Simplifies every patch [patch_offsets[p], patch_offsets[p+1]) of `prioritized` at its own
// level, with settings' transition and corrections (settings.lambda and settings.alpha are
// ignored). Only each patch's prefix (lambda_p + t_p) N_p is read, lambda_p its
// patch_read_lambda. With a blend (for these patches), each element near a neighbour of
// another lambda gets its blended level at its anchor: a curve's first control point, a
// triangle element's vertex centroid. The output holds the patches one after another;
// elements_read and elements_rendered are sums over patches. Throws std::invalid_argument for
// offsets that do not partition the aggregate, a level per patch missing or a blend for
// another patch count. `selected`: only these patches (in this order), or all.
SimplifiedAggregate simplify_patches(const AggregateView& prioritized,
                                     const std::vector<uint32_t>& patch_offsets,
                                     const std::vector<PatchLevel>& levels,
                                     const AggregateStatistics& statistics,
                                     const SimplifySettings& settings,
                                     const PatchBlend* blend = nullptr,
                                     const std::vector<uint32_t>* selected = nullptr);

// The occluder set of the same patches (occluders.h), patch by patch: each patch's far end,
// read up to occluder_elements_read_up_to its patch_read_lambda, each element at the occluder
// level of its own (blended) level, so it stays disjoint from the kept prefix. Same arguments
// and errors as simplify_patches.
SimplifiedAggregate simplify_patch_occluders(const AggregateView& prioritized,
                                             const std::vector<uint32_t>& patch_offsets,
                                             const std::vector<PatchLevel>& levels,
                                             const AggregateStatistics& statistics,
                                             const SimplifySettings& settings,
                                             const PatchBlend* blend = nullptr,
                                             const std::vector<uint32_t>* selected = nullptr);

// The share of secondary rays that sees patch p's occluders: occluder_level's weight at its
// patch_read_lambda (the most any of its elements is kept at, so every element has room for
// its occluders in the far end).
double patch_occluder_weight(const PatchBlend* blend, const std::vector<PatchLevel>& levels,
                             size_t p, double transition);

}  // namespace thicket::stochastic
