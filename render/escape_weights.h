// What a secondary ray that leaves a geometry and escapes is worth, relative to 1, by its angles
// to the way back to the viewer and to the object's up axis.
//
// Why: a simplified aggregate keeps a fraction lambda of its elements, each enlarged to keep the
// area (Eq 3 / Eq 6). Rays that cross the whole aggregate (the camera's, a shadow cast on the
// ground) see the same area and come out right; rays that start on a kept element see larger
// gaps around it, so the points the camera sees on a simplified plant get more sun and sky than
// the whole plant's do (bench/fidelity-causes.md: +4 to +19 % luminance at lambda 0.5 to 0.05).
// The weight for bin b is P_full(b) / P_kept(b), the probability that such a ray escapes the
// whole aggregate over that for the kept elements, measured once per asset and lambda level with
// the renderer's own ray caster (render::probe_visibility, hybrid/frame/escape_calibration.h).
// Multiplying every escaping secondary ray by it gives the whole aggregate's expected light at
// the points the camera sees; the rays themselves, and every other geometry's, are unchanged.
//
// The bins are uniform in two cosines, each over [-1, 1]: cos(v, w), v towards the viewer and w
// the secondary ray, since the gaps a visible point is seen through also let light through from
// nearby directions (the hot spot of foliage); and cos(u, w), u the object's up axis (its +y in
// its own space), since an aggregate is not isotropic: its crown is open above and its ground
// below, and rays towards the sky cross it unlike rays sideways (measured on the sagebrush at
// lambda 0.05: +23 % more light for the kept elements upwards, +16 % downwards).
#pragma once

#include <array>
#include <cstddef>

namespace thicket::render {

inline constexpr int kEscapeViewBins = 4, kEscapeElevationBins = 4;
inline constexpr int kEscapeBins = kEscapeViewBins * kEscapeElevationBins;

// The bin of a cosine in [-1, 1] among `bins` uniform ones.
inline int cosine_bin(float cosine, int bins) {
  const int b = static_cast<int>((cosine + 1.f) * 0.5f * static_cast<float>(bins));
  return b < 0 ? 0 : (b >= bins ? bins - 1 : b);
}

// The table index of a ray at cos(v, w) = `view` and cos(u, w) = `elevation`: view-major.
inline int escape_bin(float view, float elevation) {
  return cosine_bin(view, kEscapeViewBins) * kEscapeElevationBins +
         cosine_bin(elevation, kEscapeElevationBins);
}

struct EscapeWeights {
  bool active = false;  // false: every escaping ray counts 1, as without weights
  std::array<float, kEscapeBins> by_bin = filled(1.f);
  // The weight of a ray leaving at cos(v, w) = `view` and cos(u, w) = `elevation` (unit vectors).
  float at(float view, float elevation) const {
    return by_bin[static_cast<std::size_t>(escape_bin(view, elevation))];
  }
  static std::array<float, kEscapeBins> filled(float w) {
    std::array<float, kEscapeBins> a{};
    a.fill(w);
    return a;
  }
};

}  // namespace thicket::render
