// Procedural aggregates of curves, each deterministic from its seed: a field of grass blades and
// a furry creature. Both are grown over a surface in patches, so that each patch can get its own
// lambda from its own screen size and blur (section 3.1, the rats of Figure 12).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "hybrid/io/triangle_soup.h"
#include "stochastic/aggregate.h"

namespace thicket::hybrid {

// What a curve generator grows: the surface it grows on when that is part of the asset (the
// creature's body: element detail), and the curves (cubic Bezier, stochastic/curves.h), not yet
// in priority order, with the patch each grew on.
struct GeneratedCurves {
  TriangleSoup surface;
  stochastic::Aggregate curves;
  std::vector<uint32_t> patch_of_element;  // one per curve, < patch_count
  uint32_t patch_count = 1;
  std::vector<std::string> group_names;    // one per group of `curves`
};

// A square field of grass, `size` on a side, centred on the origin at y = 0: blades of one
// Bezier segment each, leaning and bending at random, tapering to a point, in two groups
// (green "blade", and straw-coloured "seed head" for `seed_head_fraction` of them). The field's
// patches are a patches x patches grid of squares.
struct GrassSettings {
  uint64_t seed = 1;
  uint32_t blades = 200000;
  float size = 4.0f;
  float height = 0.25f;   // mean blade height (each varies by +-40 %)
  float width = 0.005f;   // blade width at its base
  float seed_head_fraction = 0.08f;
  uint32_t patches = 8;   // per side
};
GeneratedCurves generate_grass(const GrassSettings& settings);

// A furry creature: an ellipsoid body (radius x 0.8 radius x 1.4 radius, long along z) resting
// on y = 0, as a closed mesh of element detail, covered with hairs of two Bezier segments that
// leave the surface along its normal and droop under gravity, in two groups (brown "fur" on the
// back, lighter "belly" underneath). Patches are a lat-long grid of rings x segments cells.
struct FurballSettings {
  uint64_t seed = 1;
  uint32_t hairs = 200000;
  float radius = 0.3f;
  float hair_length = 0.05f;
  float hair_width = 0.0012f;  // at the root
  uint32_t rings = 8;          // patch rows from the head to the tail
  uint32_t segments = 12;      // patch columns around the body
};
GeneratedCurves generate_furball(const FurballSettings& settings);

}  // namespace thicket::hybrid
