#include "stochastic/patches.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

#include "stochastic/occluders.h"
#include "stochastic/priority_order.h"
#include "stochastic/random.h"
#include "stochastic/transition.h"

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

namespace {

bool valid_box(const std::array<float, 3>& lo, const std::array<float, 3>& hi) {
  return lo[0] <= hi[0] && lo[1] <= hi[1] && lo[2] <= hi[2];
}

// Euclidean distance between two boxes (0 when they touch or overlap).
double box_distance(const std::array<float, 3>& lo_a, const std::array<float, 3>& hi_a,
                    const std::array<float, 3>& lo_b, const std::array<float, 3>& hi_b) {
  double d2 = 0;
  for (int k = 0; k < 3; ++k) {
    const double gap = std::max({double(lo_b[k]) - hi_a[k], double(lo_a[k]) - hi_b[k], 0.0});
    d2 += gap * gap;
  }
  return std::sqrt(d2);
}

double weight_at(const PatchBlend& blend, size_t q, const float* x) {
  double d2 = 0;
  for (int k = 0; k < 3; ++k) {
    const double gap =
        std::max({double(blend.lo[q][k]) - x[k], double(x[k]) - blend.hi[q][k], 0.0});
    d2 += gap * gap;
  }
  if (d2 == 0.0) return 1.0;
  if (!(blend.reach[q] > 0.f)) return 0.0;  // a patch of one point reaches nothing beyond it
  return std::max(0.0, 1.0 - std::sqrt(d2) / blend.reach[q]);
}

// Where an element is, for its blended level: a curve's root (its first control point, where
// it grows from the surface), a triangle element's vertex centroid.
void element_anchor(const AggregateView& a, size_t e, float* x) {
  if (a.has_curves() && a.curve_point_offsets[e + 1] > a.curve_point_offsets[e]) {
    const float* root = &a.curve_points[4 * size_t{a.curve_point_offsets[e]}];
    x[0] = root[0], x[1] = root[1], x[2] = root[2];
    return;
  }
  const uint32_t v0 = a.vertex_offsets[e], v1 = a.vertex_offsets[e + 1];
  double sum[3] = {0, 0, 0};
  for (uint32_t v = v0; v < v1; ++v) {
    for (int k = 0; k < 3; ++k) sum[k] += a.positions[3 * size_t{v} + k];
  }
  const double count = std::max<double>(1.0, v1 - v0);
  for (int k = 0; k < 3; ++k) x[k] = static_cast<float>(sum[k] / count);
}

}  // namespace

PatchBlend make_patch_blend(const std::vector<std::array<float, 3>>& lo,
                            const std::vector<std::array<float, 3>>& hi) {
  if (lo.size() != hi.size()) {
    throw std::invalid_argument("make_patch_blend: " + std::to_string(lo.size()) +
                                " lower corners for " + std::to_string(hi.size()) + " boxes");
  }
  PatchBlend blend;
  blend.lo = lo;
  blend.hi = hi;
  const size_t n = lo.size();
  blend.reach.assign(n, 0.f);
  // Each patch's nearest other centre, by a sweep over the centres sorted along x: a search
  // stops in each direction once the x distance alone exceeds the nearest found.
  std::vector<std::array<double, 3>> centre(n);
  std::vector<uint32_t> valid;
  for (size_t p = 0; p < n; ++p) {
    if (!valid_box(lo[p], hi[p])) continue;  // an empty patch: no elements, no weight
    for (int k = 0; k < 3; ++k) centre[p][k] = 0.5 * (double(lo[p][k]) + hi[p][k]);
    valid.push_back(static_cast<uint32_t>(p));
  }
  std::sort(valid.begin(), valid.end(),
            [&](uint32_t a, uint32_t b) { return centre[a][0] < centre[b][0]; });
  float widest = 0.f;
  for (size_t i = 0; i < valid.size(); ++i) {
    const uint32_t p = valid[i];
    double nearest = std::numeric_limits<double>::infinity();
    const auto visit = [&](uint32_t q) {
      double d2 = 0;
      for (int k = 0; k < 3; ++k)
        d2 += (centre[q][k] - centre[p][k]) * (centre[q][k] - centre[p][k]);
      if (d2 > 0.0) nearest = std::min(nearest, std::sqrt(d2));  // coincident centres: no spacing
    };
    for (size_t j = i + 1; j < valid.size() && centre[valid[j]][0] - centre[p][0] < nearest; ++j) {
      visit(valid[j]);
    }
    for (size_t j = i; j-- > 0 && centre[p][0] - centre[valid[j]][0] < nearest;) visit(valid[j]);
    if (std::isfinite(nearest)) blend.reach[p] = static_cast<float>(0.5 * nearest);
    widest = std::max(widest, blend.reach[p]);
  }
  // Neighbours by a sweep along x: patches sorted by their lower x, so only those that start
  // before box p ends (plus the widest reach) are looked at.
  std::vector<uint32_t> by_x(n);
  std::iota(by_x.begin(), by_x.end(), 0u);
  std::sort(by_x.begin(), by_x.end(), [&](uint32_t a, uint32_t b) { return lo[a][0] < lo[b][0]; });
  std::vector<std::vector<uint32_t>> near(n);
  for (size_t p = 0; p < n; ++p) {
    if (!valid_box(lo[p], hi[p])) continue;
    for (uint32_t q : by_x) {
      if (lo[q][0] > hi[p][0] + widest) break;
      if (q == p || !valid_box(lo[q], hi[q]) || blend.reach[q] <= 0.f) continue;
      if (box_distance(lo[p], hi[p], lo[q], hi[q]) < blend.reach[q]) near[p].push_back(q);
    }
  }
  blend.neighbor_offsets.assign(1, 0);
  for (size_t p = 0; p < n; ++p) {
    std::sort(near[p].begin(), near[p].end());  // the blend's sums in one order on any machine
    blend.neighbors.insert(blend.neighbors.end(), near[p].begin(), near[p].end());
    blend.neighbor_offsets.push_back(static_cast<uint32_t>(blend.neighbors.size()));
  }
  return blend;
}

PatchBlend patch_blend_of(const Aggregate& a, const std::vector<uint32_t>& offsets) {
  constexpr float kInf = std::numeric_limits<float>::infinity();
  const size_t patches = offsets.empty() ? 0 : offsets.size() - 1;
  std::vector<std::array<float, 3>> lo(patches, {kInf, kInf, kInf}), hi(patches, {-kInf, -kInf, -kInf});
  const AggregateView v = view_of(a);
  float x[3];
  for (size_t p = 0; p < patches; ++p) {
    for (uint32_t e = offsets[p]; e < offsets[p + 1]; ++e) {
      element_anchor(v, e, x);
      for (int k = 0; k < 3; ++k) lo[p][k] = std::min(lo[p][k], x[k]), hi[p][k] = std::max(hi[p][k], x[k]);
    }
  }
  return make_patch_blend(lo, hi);
}

PatchLevel blended_level(const PatchBlend& blend, const std::vector<PatchLevel>& levels, size_t p,
                         const float* x) {
  double w = weight_at(blend, p, x);
  double sum = w, lambda = w * levels[p].lambda, alpha = w * levels[p].alpha;
  for (uint32_t k = blend.neighbor_offsets[p]; k < blend.neighbor_offsets[p + 1]; ++k) {
    const uint32_t q = blend.neighbors[k];
    w = weight_at(blend, q, x);
    if (w <= 0.0) continue;
    sum += w;
    lambda += w * levels[q].lambda;
    alpha += w * levels[q].alpha;
  }
  if (!(sum > 0.0)) return levels[p];  // an anchor outside every reach: the patch's own
  // A mean of lambdas in (0, 1] stays in (0, 1]; min() guards the last bit of rounding.
  return {std::min(1.0, lambda / sum), std::min(1.0, alpha / sum)};
}

double patch_read_lambda(const PatchBlend* blend, const std::vector<PatchLevel>& levels, size_t p) {
  double lambda = levels[p].lambda;
  if (!blend) return lambda;
  for (uint32_t k = blend->neighbor_offsets[p]; k < blend->neighbor_offsets[p + 1]; ++k) {
    lambda = std::max(lambda, levels[blend->neighbors[k]].lambda);
  }
  return lambda;
}

size_t patch_elements_read(const std::vector<uint32_t>& offsets,
                           const std::vector<PatchLevel>& levels, double transition,
                           const PatchBlend* blend) {
  size_t read = 0;
  for (size_t p = 0; p + 1 < offsets.size() && p < levels.size(); ++p) {
    const size_t n = offsets[p + 1] - offsets[p];
    if (n == 0) continue;
    read += TransitionBand(patch_read_lambda(blend, levels, p), transition).elements_read(n);
  }
  return read;
}

namespace {

// Elements [first, end) of patch p's slice: its kept prefix or its occluders' far end.
struct PatchRange {
  size_t first = 0, end = 0;
};

PatchRange patch_range(const std::vector<uint32_t>& offsets, const std::vector<PatchLevel>& levels,
                       const PatchBlend* blend, double transition, size_t p, bool occluders) {
  const size_t n = offsets[p + 1] - offsets[p];
  if (n == 0) return {};
  const double read_lambda = patch_read_lambda(blend, levels, p);
  if (!occluders) return {0, TransitionBand(read_lambda, transition).elements_read(n)};
  return {n - occluder_elements_read_up_to(n, read_lambda, transition), n};
}

void check_patches(const AggregateView& a, const std::vector<uint32_t>& offsets,
                   const std::vector<PatchLevel>& levels, const PatchBlend* blend) {
  if (offsets.empty() || offsets.front() != 0 || offsets.back() != a.total_elements ||
      a.first != 0 || a.available != a.total_elements) {
    throw std::invalid_argument("simplify_patches: patch offsets must run from 0 to the "
                                "element count, over a view of every element");
  }
  if (levels.size() + 1 != offsets.size()) {
    throw std::invalid_argument("simplify_patches: " + std::to_string(levels.size()) +
                                " levels for " + std::to_string(offsets.size() - 1) + " patches");
  }
  if (blend && blend->patch_count() != levels.size()) {
    throw std::invalid_argument("simplify_patches: a blend of " +
                                std::to_string(blend->patch_count()) + " patches for " +
                                std::to_string(levels.size()));
  }
  for (size_t p = 0; p + 1 < offsets.size(); ++p) {
    if (offsets[p + 1] < offsets[p]) {
      throw std::invalid_argument("simplify_patches: patch offsets decrease at patch " +
                                  std::to_string(p));
    }
  }
}

// A patch as a view of its own elements; offsets stay global, so positions and indices are
// shared with the whole aggregate.
AggregateView patch_view(const AggregateView& a, const std::vector<uint32_t>& offsets, size_t p) {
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
  return v;
}

void append(SimplifiedAggregate& out, const SimplifiedAggregate& patch) {
  const uint32_t base = static_cast<uint32_t>(out.positions.size() / 3);
  out.positions.insert(out.positions.end(), patch.positions.begin(), patch.positions.end());
  for (uint32_t i : patch.indices) out.indices.push_back(i + base);
  out.face_colors.insert(out.face_colors.end(), patch.face_colors.begin(), patch.face_colors.end());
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

// The kept elements (occluders false) or the occluder set (true) of the selected patches.
SimplifiedAggregate simplify_patch_pass(const AggregateView& a, const std::vector<uint32_t>& offsets,
                                        const std::vector<PatchLevel>& levels,
                                        const AggregateStatistics& st,
                                        const SimplifySettings& settings, const PatchBlend* blend,
                                        const std::vector<uint32_t>* selected, bool occluders) {
  check_patches(a, offsets, levels, blend);
  std::vector<uint32_t> all;
  if (!selected) {
    all.resize(levels.size());
    std::iota(all.begin(), all.end(), 0u);
    selected = &all;
  }
  // Each patch's range, and the output's size from them: reserved once, so appending the
  // patches one after another never reallocates.
  size_t vertices = 0, triangles = 0, points = 0, segments = 0;
  for (uint32_t p : *selected) {
    const PatchRange r = patch_range(offsets, levels, blend, settings.transition, p, occluders);
    const size_t first = offsets[p] + r.first, end = offsets[p] + r.end;
    vertices += a.vertex_offsets[end] - a.vertex_offsets[first];
    triangles += a.triangle_offsets[end] - a.triangle_offsets[first];
    if (a.has_curves()) {
      points += a.curve_point_offsets[end] - a.curve_point_offsets[first];
      segments += a.curve_segment_offsets[end] - a.curve_segment_offsets[first];
    }
  }
  SimplifiedAggregate out, patch;
  out.positions.reserve(3 * vertices);
  out.indices.reserve(3 * triangles);
  out.face_colors.reserve(3 * triangles);
  out.curve_points.reserve(4 * points);
  out.curve_indices.reserve(segments);
  out.curve_segment_colors.reserve(3 * segments);
  std::vector<DetailLevel> element_levels;
  out.curve_basis = a.curve_basis;
  for (uint32_t p : *selected) {
    const AggregateView v = patch_view(a, offsets, p);
    if (v.total_elements == 0) continue;
    SimplifySettings s = settings;
    s.lambda = levels[p].lambda;
    s.alpha = levels[p].alpha;
    bool uniform = true;  // no neighbour at another level: the patch's own level throughout
    if (blend) {
      for (uint32_t k = blend->neighbor_offsets[p]; k < blend->neighbor_offsets[p + 1]; ++k) {
        const PatchLevel& q = levels[blend->neighbors[k]];
        uniform &= q.lambda == s.lambda && q.alpha == s.alpha;
      }
    }
    if (uniform) {
      occluders ? simplify_occluders_into(v, st, s, patch) : simplify_into(v, st, s, patch);
    } else {
      const PatchRange r = patch_range(offsets, levels, blend, settings.transition, p, occluders);
      element_levels.resize(r.end - r.first);
      float x[3];
      for (size_t e = r.first; e < r.end; ++e) {
        element_anchor(v, e, x);
        element_levels[e - r.first] = blended_level(*blend, levels, p, x);
      }
      occluders ? simplify_occluders_into(v, st, s, element_levels,
                                          patch_read_lambda(blend, levels, p), patch)
                : simplify_into(v, st, s, element_levels, patch);
    }
    append(out, patch);
  }
  return out;
}

}  // namespace

SimplifiedAggregate simplify_patches(const AggregateView& a, const std::vector<uint32_t>& offsets,
                                     const std::vector<PatchLevel>& levels,
                                     const AggregateStatistics& st,
                                     const SimplifySettings& settings, const PatchBlend* blend,
                                     const std::vector<uint32_t>* selected) {
  return simplify_patch_pass(a, offsets, levels, st, settings, blend, selected, false);
}

SimplifiedAggregate simplify_patch_occluders(const AggregateView& a,
                                             const std::vector<uint32_t>& offsets,
                                             const std::vector<PatchLevel>& levels,
                                             const AggregateStatistics& st,
                                             const SimplifySettings& settings,
                                             const PatchBlend* blend,
                                             const std::vector<uint32_t>* selected) {
  return simplify_patch_pass(a, offsets, levels, st, settings, blend, selected, true);
}

double patch_occluder_weight(const PatchBlend* blend, const std::vector<PatchLevel>& levels,
                             size_t p, double transition) {
  return occluder_level(patch_read_lambda(blend, levels, p), transition).weight;
}

}  // namespace thicket::stochastic
