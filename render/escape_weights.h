// What a secondary ray that leaves a geometry and escapes is worth, relative to 1, by the angle
// between the ray and the way back to the viewer.
//
// Why: a simplified aggregate keeps a fraction lambda of its elements, each enlarged to keep the
// area (Eq 3 / Eq 6). Rays that cross the whole aggregate (the camera's, a shadow cast on the
// ground) see the same area and come out right; rays that start on a kept element see larger
// gaps around it, so the points the camera sees on a simplified plant get more sun and sky than
// the whole plant's do (bench/fidelity-causes.md: +4 to +19 % luminance at lambda 0.5 to 0.05).
// The weight for bin b is P_full(b) / P_kept(b), the probability that such a ray escapes the
// whole aggregate over that for the kept elements, measured once per asset and lambda level with
// the renderer's own ray caster (render::probe_visibility, hybrid's visibility calibration).
// Multiplying every escaping secondary ray by it gives the whole aggregate's expected light at
// the points the camera sees; the rays themselves, and every other geometry's, are unchanged.
//
// The bins are uniform in cos(v, w) over [-1, 1], v towards the viewer and w the secondary ray:
// the gaps a visible point is seen through also let light through from nearby directions (the
// hot spot of foliage), so a light behind the viewer is weighted unlike a back light.
#pragma once

#include <array>
#include <cstddef>

namespace thicket::render {

inline constexpr int kEscapeBins = 4;

// The bin of cos(v, w) in [-1, 1] among `bins` uniform ones.
inline int view_cosine_bin(float cosine, int bins) {
  const int b = static_cast<int>((cosine + 1.f) * 0.5f * static_cast<float>(bins));
  return b < 0 ? 0 : (b >= bins ? bins - 1 : b);
}

struct EscapeWeights {
  bool active = false;  // false: every escaping ray counts 1, as without weights
  std::array<float, kEscapeBins> by_view_cosine{1.f, 1.f, 1.f, 1.f};
  // The weight of a ray leaving at cos(v, w) = `cosine` (unit vectors).
  float at(float cosine) const { return by_view_cosine[std::size_t(view_cosine_bin(cosine, kEscapeBins))]; }
};

}  // namespace thicket::render
