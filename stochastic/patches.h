// Lambda within one object (section 3.1, the rats of Figure 12): elements grown over a surface
// (hair, fur, grass on a mesh) are stored patch by patch, each patch in its own stratified
// priority order, and each patch gets its own lambda and contrast from its own screen size and
// blur, so the near side of a rat keeps its hairs while the far side or the blurred tail
// loses them. Every patch preserves its own area (the band integrates to 1 per patch), so
// neighbouring patches at different lambda show the same coverage in expectation and no
// seam; each patch's lambda changing continuously over frames never pops (section 3.5).
#pragma once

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

struct PatchLevel {
  double lambda = 1.0;  // Eq 1 for this patch: its own lambda_size * lambda_blur
  double alpha = 1.0;   // Eq 23 for this patch
};

// Simplifies every patch [patch_offsets[p], patch_offsets[p+1]) of `prioritized` at its own
// level, with settings' transition and corrections (settings.lambda and settings.alpha are
// ignored). Only each patch's prefix (lambda_p + t_p) N_p is read. The output holds the patches
// one after another; elements_read and elements_rendered are sums over patches. Throws
// std::invalid_argument for offsets that do not partition the aggregate or a level per patch
// missing.
SimplifiedAggregate simplify_patches(const AggregateView& prioritized,
                                     const std::vector<uint32_t>& patch_offsets,
                                     const std::vector<PatchLevel>& levels,
                                     const AggregateStatistics& statistics,
                                     const SimplifySettings& settings);

}  // namespace thicket::stochastic
