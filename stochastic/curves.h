// Curve elements (hair, fur, grass blades drawn as ribbons): a chain of segments over control
// points that each carry a radius, in the layout Embree's curve geometries take as they are
// (RTC_GEOMETRY_TYPE_{FLAT,ROUND}_{LINEAR,BEZIER,BSPLINE}_CURVE):
//
//   control points: 4 floats each, x, y, z, radius     -> vertex buffer, RTC_FORMAT_FLOAT4
//   segments:       1 u32 each, its first control point -> index buffer,  RTC_FORMAT_UINT
//
// A segment reads points_per_segment(basis) consecutive control points from its first one. The
// radius is interpolated with the same basis as the position (Embree does the same).
//
// A curve is a one-dimensionally scaled element (section 3.3: "scaling can be in one dimension
// (e.g. the width of curves)"): it is enlarged by multiplying every radius by the area scale s,
// which multiplies its area below by s exactly and leaves its length and shape alone.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace thicket::stochastic {

enum class CurveBasis : uint32_t {
  linear = 0,   // segment i joins points indices[i] and indices[i] + 1 (Embree *_LINEAR_CURVE)
  bezier = 1,   // cubic Bezier of points indices[i] .. indices[i] + 3 (Embree *_BEZIER_CURVE);
                // a chain of k segments has 3k + 1 points, segment j starting at 3j
  bspline = 2,  // uniform cubic B-spline of points indices[i] .. indices[i] + 3 (Embree
                // *_BSPLINE_CURVE); a chain of k segments has k + 3 points, segment j at j
};

// 2 for linear, 4 for the cubic bases. Throws std::invalid_argument for an unknown basis.
uint32_t points_per_segment(CurveBasis basis);

// The first control point of every segment of one chain of point_count control points,
// counted from the chain's first point: linear n - 1 segments at 0, 1, ...; Bezier (n - 1) / 3
// at 0, 3, 6, ...; B-spline n - 3 at 0, 1, .... Throws std::invalid_argument if the count makes
// no segment (fewer than 2 or 4 points) or is not 3k + 1 for Bezier.
std::vector<uint32_t> chain_segments(CurveBasis basis, size_t point_count);

// The point (x, y, z, radius) at parameter u in [0, 1] of the segment whose control points
// start at `points` (4 floats each, points_per_segment(basis) of them).
std::array<double, 4> evaluate_segment(CurveBasis basis, const float* points, double u);

// Length and area of a curve, measured along kChordsPerCubicSegment chords per cubic segment
// (one per linear segment): length = sum of chord lengths, area = sum of chord length x
// (r_start + r_end), i.e. the integral of 2 r ds, the area the curve shows when seen
// side-on (a round tube's silhouette, or a ray-facing ribbon). This is an element's "a" in the
// statistics (r, k1, element size). 16 chords per cubic segment put the length within 0.2 % of
// the exact arc length for a segment that turns by up to 180 degrees.
constexpr int kChordsPerCubicSegment = 16;
struct CurveMeasure {
  double length = 0;
  double area = 0;
};
// points: the aggregate's control points (4 floats each); first: segment_count segment starts,
// global into points.
CurveMeasure measure_curve(CurveBasis basis, const float* points, const uint32_t* first,
                           size_t segment_count);

// Writes point_count control points (4 floats each) into out with every radius multiplied by s
// and the positions unchanged: the curve's area (measure_curve) times s, its length the same.
// out may alias in.
void scale_curve(const float* in, size_t point_count, double s, float* out);

}  // namespace thicket::stochastic
