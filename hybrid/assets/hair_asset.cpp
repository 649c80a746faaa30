#include "hybrid/assets/hair_asset.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

#include "hybrid/assets/grouping.h"
#include "hybrid/io/hair_file.h"

namespace thicket::hybrid {

RootPatches hair_root_patches(const stochastic::Aggregate& curves, uint32_t max_patches) {
  RootPatches out;
  const size_t n = curves.element_count();
  out.patch_of_element.assign(n, 0);
  if (n == 0 || max_patches <= 1 || !curves.has_curves()) return out;
  std::vector<std::array<float, 3>> roots(n);
  std::array<float, 3> lo{}, hi{};
  for (size_t e = 0; e < n; ++e) {
    const float* p = &curves.curve_points[4 * size_t{curves.curve_point_offsets[e]}];
    for (int a = 0; a < 3; ++a) {
      roots[e][a] = p[a];
      lo[a] = e == 0 ? p[a] : std::min(lo[a], p[a]);
      hi[a] = e == 0 ? p[a] : std::max(hi[a], p[a]);
    }
  }
  // In double: float extents of large coordinates can overflow.
  const double extent =
      std::max({double(hi[0]) - lo[0], double(hi[1]) - lo[1], double(hi[2]) - lo[2]});
  if (!(extent > 0.0) || !std::isfinite(extent)) return out;
  // The cells of a grid `cells` to the longest side, keyed in the grid's order.
  const auto occupied = [&](int cells, std::vector<uint64_t>* keys) {
    const double size = extent / cells;
    std::map<uint64_t, uint32_t> seen;
    if (keys) keys->resize(n);
    for (size_t e = 0; e < n; ++e) {
      uint64_t key = 0;
      for (int a = 0; a < 3; ++a) {
        const double cell = std::clamp((double(roots[e][a]) - lo[a]) / size, 0.0, cells - 1.0);
        key = key * static_cast<uint64_t>(cells) + static_cast<uint64_t>(cell);
      }
      seen.emplace(key, 0);
      if (keys) (*keys)[e] = key;
    }
    return seen;
  };
  // The finest grid with at most max_patches occupied cells, by bisection over the
  // resolution: occupancy grows with it (near enough; a coarser grid that fits is kept).
  int best = 1, over = 65;
  while (over - best > 1) {
    const int cells = (best + over) / 2;
    (occupied(cells, nullptr).size() <= max_patches ? best : over) = cells;
  }
  std::vector<uint64_t> keys;
  std::map<uint64_t, uint32_t> cells = occupied(best, &keys);
  uint32_t next = 0;
  for (auto& [key, id] : cells) id = next++;
  for (size_t e = 0; e < n; ++e) out.patch_of_element[e] = cells.at(keys[e]);
  out.patch_count = next;
  return out;
}

GeneratedCurves load_hair_asset(const std::string& path) {
  GeneratedCurves g;
  g.curves = load_hair(path);
  g.group_names = {"hair"};
  group_by_appearance(g.curves, GroupingSettings{}, &g.group_names);
  // Patches of about 2,000 hairs (a stratified order per patch needs some hundreds to spread
  // out), at most 256.
  constexpr size_t kHairsPerPatch = 2000;
  const auto wanted =
      static_cast<uint32_t>(std::clamp<size_t>(g.curves.element_count() / kHairsPerPatch, 1, 256));
  RootPatches patches = hair_root_patches(g.curves, wanted);
  g.patch_of_element = std::move(patches.patch_of_element);
  g.patch_count = patches.patch_count;
  return g;
}

}  // namespace thicket::hybrid
