// How often the points an aggregate shows are lit, measured with the renderer's own ray caster
// (Embree): rays from random directions find the first surface points of `seen`, and from each
// a cosine-weighted ray about its normal (facing the incoming ray) tests `occluding`. The mean
// is what a sky, or a sun from a random direction, lights those points with, relative to
// unoccluded; comparing it between an aggregate and its simplified versions measures what
// their secondary rays get wrong (hybrid's occluder calibration).
#pragma once

#include <cstddef>
#include <cstdint>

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
};

struct ProbeResult {
  size_t hits = 0;            // probe rays that hit `seen`
  double visibility = 0;      // the mean over those of the cosine ray's visibility (0 or 1)
  double standard_error = 0;  // of that mean
};

// Throws std::runtime_error if Embree reports an error. Only positions and indices are read;
// every triangle is two-sided.
ProbeResult probe_visibility(const TriangleMesh& seen, const TriangleMesh& occluding,
                             const VisibilityProbe& probe);

}  // namespace thicket::render
