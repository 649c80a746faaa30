// An aggregate's silhouette along an axis, by rasterising (coverage_r, the statistics' r and the
// coverage table): what an orthographic camera along that axis would see covered.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "stochastic/aggregate.h"
#include "stochastic/alpha_mask.h"
#include "stochastic/curves.h"
#include "stochastic/simplify.h"

namespace thicket::stochastic {

// Triangles and curves as plain arrays: an aggregate's, or a simplified one's.
struct SilhouetteGeometry {
  const float* positions = nullptr;   // 3 per vertex
  const uint32_t* indices = nullptr;  // 3 per triangle
  size_t triangles = 0;
  CurveBasis curve_basis = CurveBasis::bezier;
  const float* curve_points = nullptr;      // 4 per control point (x, y, z, radius)
  const uint32_t* curve_indices = nullptr;  // each segment's first control point
  size_t curve_segments = 0;
  // Cards: texture coordinates (2 per vertex) and the mask they are cut by, both or neither.
  // A triangle then covers only the samples inside it whose interpolated texture coordinates
  // the mask keeps. of() fills texcoords when the aggregate has them, never the mask.
  const float* texcoords = nullptr;
  const AlphaMask* mask = nullptr;
  static SilhouetteGeometry of(const Aggregate& a);
  static SilhouetteGeometry of(const SimplifiedAggregate& s);
};

// The area the silhouette covers (in scene units) and the sum of the elements' projected areas,
// rasterised orthographically along `axis` (0 = x, 1 = y, 2 = z) onto resolution x resolution
// sample points over the box [lo, hi] (what falls outside is not counted). A triangle covers the
// samples inside it (half-open edges, so shared edges cover a sample once) that its mask keeps,
// if it has one (its projected area is then still the whole triangle's); a curve is drawn as
// the quads of its chords (measure_curve's), as wide as twice the radius across their projected
// direction; a chord seen end-on is left out (a tube's end cap, pi r^2, is ignored).
struct AxisCoverage {
  double covered = 0, projected = 0;
};
AxisCoverage rasterise_silhouette(const SilhouetteGeometry& geometry,
                                  const std::array<float, 3>& lo, const std::array<float, 3>& hi,
                                  int axis, int resolution);

}  // namespace thicket::stochastic
