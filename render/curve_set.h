// Curves for grass blades, hairs and thin leaves: Embree's flat (ray-facing ribbon) and round
// (swept circle) curves, linear or cubic Bezier, with a width per control point.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "render/escape_weights.h"
#include "render/ray_visibility.h"
#include "render/vec3.h"

namespace thicket::render {

enum class CurveBasis {
  kLinear,  // segment i joins control points indices[i] and indices[i] + 1
  kBezier,  // segment i is the cubic Bezier of control points indices[i] ... indices[i] + 3
};

enum class CurveShape {
  kFlat,   // a ribbon that always faces the ray: the cheapest, right for curves thinner than a
           // pixel (hair, far grass), where the missing roundness cannot be seen
  kRound,  // a tube: right when the curve is wide enough on screen for its shading to show
};

// `points` (and `points_end`) are in Embree's curve vertex layout, RTC_FORMAT_FLOAT4, which is
// also stochastic's (x, y, z, radius per control point): they and `indices` are shared with
// Embree until render() returns, never copied.
struct CurveSet {
  CurveBasis basis = CurveBasis::kLinear;
  CurveShape shape = CurveShape::kFlat;
  // 4 floats per control point: x, y, z (world space, frame time 0) and the radius (world units).
  std::vector<float> points;
  std::vector<uint32_t> indices;      // first control point of each segment (see CurveBasis)
  std::vector<float> segment_colors;  // linear RGB albedo, 3 per segment; or empty
  Vec3f color{0.5f, 0.5f, 0.5f};      // used when segment_colors is empty
  uint32_t object_id = 0;             // written to the object-id channel
  float lambda = 1.f;                 // detail level, for the lambda channel only
  std::vector<float> points_end;      // 4 floats per control point at frame time 1; or empty
  RayVisibility visibility;           // which rays see it (ray_visibility.h); default: all
  // What an escaping secondary ray from this geometry is worth (escape_weights.h): set on a
  // simplified aggregate's kept elements by the visibility calibration; default: 1.
  EscapeWeights escape;
  size_t point_count() const { return points.size() / 4; }
  size_t segment_count() const { return indices.size(); }
  // Segments a and a + 1 are consecutive pieces of one curve (a chain) when they share their
  // joint control point: the next segment starts where this one ends. A curve set of many
  // curves stores each curve's segments so (every chain's points once), and separate curves
  // apart, so that the renderer can tell a curve's own segments from its neighbours'.
  bool continues(size_t a) const {
    return a + 1 < indices.size() &&
           indices[a + 1] == indices[a] + (basis == CurveBasis::kLinear ? 1u : 3u);
  }
  // Segment b is segment a or the next or previous piece of a's chain: what a secondary ray
  // leaving segment a ignores near its start (the array's neighbouring segment may belong to
  // another curve).
  bool same_or_adjacent(size_t a, size_t b) const {
    if (b == a) return true;
    if (b == a + 1) return continues(a);
    if (b + 1 == a) return continues(b);
    return false;
  }
};

}  // namespace thicket::render
