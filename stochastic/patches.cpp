#include "stochastic/patches.h"

#include <stdexcept>
#include <string>

#include "stochastic/priority_order.h"
#include "stochastic/random.h"

namespace thicket::stochastic {

std::vector<uint32_t> patch_priority_order(const Aggregate& a,
                                           const std::vector<uint32_t>& patch_of_element,
                                           uint32_t patch_count, uint64_t seed,
                                           std::vector<uint32_t>* patch_offsets) {
  const size_t n = a.element_count();
  if (patch_of_element.size() != n) {
    throw std::invalid_argument("patch_priority_order: " +
                                std::to_string(patch_of_element.size()) + " patch ids for " +
                                std::to_string(n) + " elements");
  }
  std::vector<std::vector<uint32_t>> members(patch_count);
  for (size_t e = 0; e < n; ++e) {
    if (patch_of_element[e] >= patch_count) {
      throw std::invalid_argument("patch_priority_order: element " + std::to_string(e) +
                                  " is in patch " + std::to_string(patch_of_element[e]) + " of " +
                                  std::to_string(patch_count));
    }
    members[patch_of_element[e]].push_back(static_cast<uint32_t>(e));
  }
  // Features relative to the whole aggregate's bounds: the stratification inside a patch is
  // then at the patch's own scale only as far as the Morton key resolves it (16 bits per axis).
  const std::vector<StratificationFeatures> all = stratification_features(a);
  std::vector<uint32_t> order;
  order.reserve(n);
  if (patch_offsets) patch_offsets->assign(1, 0);
  uint64_t state = seed;
  for (uint32_t p = 0; p < patch_count; ++p) {
    std::vector<StratificationFeatures> f;
    f.reserve(members[p].size());
    for (uint32_t e : members[p]) f.push_back(all[e]);
    for (uint32_t local : stratified_priority_order(f, splitmix64(state))) {
      order.push_back(members[p][local]);
    }
    if (patch_offsets) patch_offsets->push_back(static_cast<uint32_t>(order.size()));
  }
  return order;
}

SimplifiedAggregate simplify_patches(const AggregateView& a,
                                     const std::vector<uint32_t>& offsets,
                                     const std::vector<PatchLevel>& levels,
                                     const AggregateStatistics& st,
                                     const SimplifySettings& settings) {
  if (offsets.empty() || offsets.front() != 0 || offsets.back() != a.total_elements ||
      a.available != a.total_elements) {
    throw std::invalid_argument("simplify_patches: patch offsets must run from 0 to the "
                                "element count, over a view of every element");
  }
  if (levels.size() + 1 != offsets.size()) {
    throw std::invalid_argument("simplify_patches: " + std::to_string(levels.size()) +
                                " levels for " + std::to_string(offsets.size() - 1) + " patches");
  }
  SimplifiedAggregate out, patch;
  out.curve_basis = a.curve_basis;
  for (size_t p = 0; p + 1 < offsets.size(); ++p) {
    if (offsets[p + 1] < offsets[p]) {
      throw std::invalid_argument("simplify_patches: patch offsets decrease at patch " +
                                  std::to_string(p));
    }
    // A patch is a view of its own elements; offsets stay global, so positions and indices
    // are shared with the whole aggregate.
    AggregateView v = a;
    v.total_elements = v.available = offsets[p + 1] - offsets[p];
    v.vertex_offsets = a.vertex_offsets + offsets[p];
    v.triangle_offsets = a.triangle_offsets + offsets[p];
    v.colors = a.colors + offsets[p];
    v.groups = a.groups + offsets[p];
    if (a.scaling) v.scaling = a.scaling + offsets[p];
    if (a.has_curves()) {
      v.curve_point_offsets = a.curve_point_offsets + offsets[p];
      v.curve_segment_offsets = a.curve_segment_offsets + offsets[p];
    }
    if (v.total_elements == 0) continue;
    SimplifySettings s = settings;
    s.lambda = levels[p].lambda;
    s.alpha = levels[p].alpha;
    simplify_into(v, st, s, patch);
    const uint32_t base = static_cast<uint32_t>(out.positions.size() / 3);
    out.positions.insert(out.positions.end(), patch.positions.begin(), patch.positions.end());
    for (uint32_t i : patch.indices) out.indices.push_back(i + base);
    out.face_colors.insert(out.face_colors.end(), patch.face_colors.begin(),
                           patch.face_colors.end());
    const uint32_t curve_base = static_cast<uint32_t>(out.curve_points.size() / 4);
    out.curve_points.insert(out.curve_points.end(), patch.curve_points.begin(),
                            patch.curve_points.end());
    for (uint32_t i : patch.curve_indices) out.curve_indices.push_back(i + curve_base);
    out.curve_segment_colors.insert(out.curve_segment_colors.end(),
                                    patch.curve_segment_colors.begin(),
                                    patch.curve_segment_colors.end());
    out.elements_read += patch.elements_read;
    out.elements_rendered += patch.elements_rendered;
  }
  return out;
}

}  // namespace thicket::stochastic
