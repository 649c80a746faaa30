// How often the points an aggregate shows are lit, measured with the renderer's own ray caster
// (Embree): rays from random directions find the first surface points of `seen`, and from each
// a cosine-weighted ray about its normal (facing the incoming ray) tests `occluding`. The mean
// is what a sky, or a sun from a random direction, lights those points with, relative to
// unoccluded; comparing it between an aggregate and its simplified versions measures what
// their secondary rays get wrong (hybrid's occluder calibration).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "render/escape_weights.h"  // cosine_bin
#include "render/curve_set.h"
#include "render/triangle_mesh.h"
#include "render/vec3.h"

namespace thicket::render {

struct VisibilityProbe {
  // A sphere around the geometry: each probe ray starts outside it, aimed at a uniformly random
  // point of its disk across the ray's uniformly random direction.
  Vec3f centre{0, 0, 0};
  float radius = 1;
  size_t rays = 200000;
  uint64_t seed = 1;  // the rays are a hash of (seed, ray index): any thread count, same result
  // The outcomes are also counted in view_bins x elevation_bins bins (view-major), uniform in
  // cos(v, w) and cos(up, w) over [-1, 1]: v the direction back along the probe ray (towards its
  // viewer), w the cosine ray's, `up` the geometry's up axis (render/escape_weights.h says why).
  int view_bins = 1, elevation_bins = 1;
  Vec3f up{0, 1, 0};  // unit
  // Zero: the probe rays' directions are uniform over the sphere. Otherwise (unit) every probe
  // ray has this direction: the points one distant camera sees (what weights measured over every
  // view leave at one, BM_EscapeWeightsAtOneView).
  Vec3f view_direction{0, 0, 0};
};

struct ProbeResult {
  size_t hits = 0;            // probe rays that hit `seen`
  double visibility = 0;      // the mean over those of the cosine ray's visibility (0 or 1)
  double standard_error = 0;  // of that mean
  // Per bin (VisibilityProbe::view_bins x elevation_bins, view-major): the hits whose cosine ray
  // fell in it, and those of them that were unoccluded. They add up to hits and to
  // visibility * hits.
  std::vector<size_t> bin_hits, bin_lit;
};

// What the probe sees and tests against: triangles and curves, either may be null. Only
// positions, indices, an alpha-masked mesh's texture and texture coordinates (its masked texels
// are holes, as in the renderer) and the curves' radii, basis and shape are read.
struct ProbeGeometry {
  const TriangleMesh* triangles = nullptr;
  const CurveSet* curves = nullptr;
};

// Throws std::runtime_error if Embree reports an error, std::invalid_argument for fewer than 1 bin
// or a texture that cannot be read. Every triangle is two-sided, every curve is the renderer's (flat ribbons facing the ray); a
// cosine ray leaving a curve of `seen` ignores that curve near its start, as the renderer's
// secondary rays do, when `occluding` holds the same CurveSet (the same object).
ProbeResult probe_visibility(const ProbeGeometry& seen, const ProbeGeometry& occluding,
                             const VisibilityProbe& probe);
// The same for triangles alone.
ProbeResult probe_visibility(const TriangleMesh& seen, const TriangleMesh& occluding,
                             const VisibilityProbe& probe);

}  // namespace thicket::render
