// internal: triangle geometry for the collapse engine: aspect ratio, closest point, texture-space
// area and the separating-axis overlap test. Not part of the public API.
#pragma once

#include <algorithm>
#include <limits>

#include "meshlod/om_mesh.h"

namespace thicket::meshlod::detail {

// Longest edge squared over twice the area: longest edge / its height, the aspect ratio of
// OpenMesh's ModAspectRatioT. Infinite for a zero-area triangle.
inline double aspect(const Vec3& p0, const Vec3& p1, const Vec3& p2, double twice_area) {
  const double longest2 = std::max({(p1 - p0).sqrnorm(), (p2 - p1).sqrnorm(), (p0 - p2).sqrnorm()});
  return twice_area > 0 ? longest2 / twice_area : std::numeric_limits<double>::infinity();
}

// The point of triangle (a, b, c) closest to p, as barycentric weights w; returns the squared
// distance. C. Ericson, "Real-Time Collision Detection" (2005), section 5.1.5: Voronoi regions of
// the corners, then the edges, then the interior. The triangle must have non-zero area.
double closest_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c, double w[3]);

// Twice the signed area of a triangle in texture space.
inline double uv_area(const float* a, const float* b, const float* c) {
  return (double(b[0]) - a[0]) * (double(c[1]) - a[1]) -
         (double(c[0]) - a[0]) * (double(b[1]) - a[1]);
}

// Separating-axis test: true if the triangles a and b (3 points each) overlap, touching included.
// (The overload on 9 coordinates each, for tests, is declared in collapse_engine.h.)
bool triangles_overlap(const Vec3* a, const Vec3* b);

}  // namespace thicket::meshlod::detail
