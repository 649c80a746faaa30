// A hair model as a scene asset: a HAIR file's hairs (hybrid/io/hair_file.h) grouped by
// appearance and split into root patches, as grown assets are.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "hybrid/assets/curve_generators.h"
#include "stochastic/aggregate.h"

namespace thicket::hybrid {

// A HAIR file as a scene asset: its hairs (load_hair) grouped by appearance (grouping.h) and
// split into patches by where their roots are (hair_root_patches), so that a head of hair gets
// lambda per patch and blended across patches as grown assets do (stochastic/patches.h).
GeneratedCurves load_hair_asset(const std::string& path);

// Patches for curves that come without a surface: the cells of a uniform grid over the roots
// (each curve's first control point), as fine as possible while at most `max_patches` cells are
// occupied; patches are numbered in the grid's order, empty cells skipped. Deterministic.
struct RootPatches {
  std::vector<uint32_t> patch_of_element;
  uint32_t patch_count = 1;
};
RootPatches hair_root_patches(const stochastic::Aggregate& curves, uint32_t max_patches);

}  // namespace thicket::hybrid
