// An axis-aligned box in scene units: hybrid's one bounding-box type (objects' and patches'
// extents, the planner's footprints, shadows and motion). stochastic keeps its own plain
// bounds_min / bounds_max arrays (it includes nothing of hybrid); Box::of takes them.
#pragma once

#include <algorithm>
#include <array>
#include <limits>

#include "render/instance.h"

namespace thicket::hybrid {

struct Box {
  std::array<float, 3> lo{0, 0, 0}, hi{0, 0, 0};

  static Box of(const std::array<float, 3>& lo, const std::array<float, 3>& hi) { return {lo, hi}; }
  // Nothing yet: lo = +inf, hi = -inf, so that the first extend() sets both.
  static Box empty() {
    constexpr float kInf = std::numeric_limits<float>::infinity();
    return {{kInf, kInf, kInf}, {-kInf, -kInf, -kInf}};
  }
  void extend(const std::array<float, 3>& p) {
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], p[a]), hi[a] = std::max(hi[a], p[a]);
  }
  void extend(const Box& b) {
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], b.lo[a]), hi[a] = std::max(hi[a], b.hi[a]);
  }
  double largest_side() const {
    return std::max({double(hi[0]) - lo[0], double(hi[1]) - lo[1], double(hi[2]) - lo[2]});
  }
  std::array<float, 3> centre() const {
    return {0.5f * (lo[0] + hi[0]), 0.5f * (lo[1] + hi[1]), 0.5f * (lo[2] + hi[2])};
  }
  // The box around the eight corners moved by `transform`.
  Box transformed(const render::Transform3x4& transform) const {
    Box out = empty();
    for (int corner = 0; corner < 8; ++corner) {
      const float p[3] = {corner & 1 ? hi[0] : lo[0], corner & 2 ? hi[1] : lo[1],
                          corner & 4 ? hi[2] : lo[2]};
      out.extend(render::transform_point(transform, p));
    }
    return out;
  }
};

}  // namespace thicket::hybrid
