// An object's placement, world = position + scale * p (ObjectDescription::position and scale):
// the one place it is applied, to imported and generated geometry at import, to an element
// file's statistics at import and to what each frame reads from it.
#pragma once

#include <array>
#include <vector>

#include "stochastic/statistics.h"

namespace thicket::hybrid {

struct ObjectPlacement {
  std::array<float, 3> position{0, 0, 0};
  float scale = 1.0f;

  bool is_identity() const { return scale == 1.0f && position == std::array<float, 3>{0, 0, 0}; }
  // 3 floats per point.
  void place_points(std::vector<float>& xyz) const;
  // 4 floats per curve control point (x, y, z, radius): the point moves, the radius scales.
  void place_curve_points(std::vector<float>& xyzr) const;
  // Bounds move and scale, element sizes, lengths and areas scale; r and k1 are ratios and do not
  // change.
  void place_statistics(stochastic::AggregateStatistics& statistics) const;
};

}  // namespace thicket::hybrid
