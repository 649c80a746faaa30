// triangulate_polygon: n - 2 triangles that cover a simple polygon exactly once (their areas add
// up to the polygon's), in the polygon's winding, and, on a convex polygon, layers of small
// triangles rather than a fan of slivers through one corner.
#include "hybrid/io/polygon_triangulation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace thicket::hybrid {
namespace {

using Corners = std::vector<std::array<double, 3>>;

double distance(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                   (a[2] - b[2]) * (a[2] - b[2]));
}

// Signed area in the x y plane (positive: counter-clockwise).
double signed_area(const Corners& c, const std::array<uint32_t, 3>& t) {
  const auto &a = c[t[0]], &b = c[t[1]], &d = c[t[2]];
  return 0.5 * ((b[0] - a[0]) * (d[1] - a[1]) - (b[1] - a[1]) * (d[0] - a[0]));
}

double polygon_area(const Corners& c) {  // shoelace, x y plane
  double twice = 0;
  for (size_t i = 0; i < c.size(); ++i) {
    const auto &a = c[i], &b = c[(i + 1) % c.size()];
    twice += a[0] * b[1] - a[1] * b[0];
  }
  return 0.5 * twice;
}

Corners regular(size_t n, double radius = 1.0, size_t every = 0, double inner = 1.0) {
  Corners c;
  for (size_t i = 0; i < n; ++i) {
    const double a = 2 * M_PI * double(i) / double(n);
    const double r = every > 0 && i % every == 1 ? inner * radius : radius;
    c.push_back({r * std::cos(a), r * std::sin(a), 0.0});
  }
  return c;
}

// Every triangle turns as the polygon does and none overlaps another: the absolute areas add up
// to the polygon's area (a fan of a concave polygon covers parts twice and parts outside).
void expect_covers_once(const Corners& c, const std::vector<std::array<uint32_t, 3>>& triangles) {
  ASSERT_EQ(triangles.size(), c.size() - 2);
  const double area = polygon_area(c);
  double sum = 0;
  for (const auto& t : triangles) {
    const double a = signed_area(c, t);
    EXPECT_GE(a * (area > 0 ? 1 : -1), -1e-12) << "a triangle turns against the polygon";
    sum += std::abs(a);
  }
  // Rounding only: the sum of n - 2 areas, each exact to a few ulps of the polygon's size.
  EXPECT_NEAR(sum, std::abs(area), 1e-9 * std::abs(area));
}

TEST(PolygonTriangulation, AConvexPolygonIsLayersOfSmallTrianglesNotAFan) {
  for (size_t n : {5u, 100u, 1000u, 10000u}) {
    const Corners c = regular(n);
    const auto triangles = triangulate_polygon(c);
    expect_covers_once(c, triangles);
    double longest = 0;
    for (const auto& t : triangles) {
      longest += std::max(
          {distance(c[t[0]], c[t[1]]), distance(c[t[1]], c[t[2]]), distance(c[t[2]], c[t[0]])});
    }
    // Layers: each halves the corners and its triangles' longest edges add up to about one
    // perimeter, so about log2(n) perimeters in all; a fan's add up to n / pi perimeters (318
    // for n = 1000), its slivers all through one corner.
    const double perimeter = 2 * M_PI;
    EXPECT_LE(longest, std::log2(double(n)) * perimeter) << n << " corners";
  }
}

TEST(PolygonTriangulation, AConcavePolygonIsCoveredOnceInItsWinding) {
  // A star (every other corner pulled in to half the radius), both windings, and an L.
  Corners star = regular(40, 1.0, 2, 0.5);
  expect_covers_once(star, triangulate_polygon(star));
  std::reverse(star.begin(), star.end());
  const auto clockwise = triangulate_polygon(star);
  expect_covers_once(star, clockwise);
  const Corners l = {{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {1, 1, 0}, {1, 2, 0}, {0, 2, 0}};
  expect_covers_once(l, triangulate_polygon(l));
}

TEST(PolygonTriangulation, APolygonInAnyPlaneIsTriangulatedInItsOwn) {
  // The L stood up in the x z plane, facing -y (its projection along y is mirrored).
  const Corners l = {{0, 0, 0}, {2, 0, 0}, {2, 0, 1}, {1, 0, 1}, {1, 0, 2}, {0, 0, 2}};
  Corners flat;  // the same polygon in the x y plane
  for (const auto& p : l) flat.push_back({p[0], p[2], 0.0});
  const auto triangles = triangulate_polygon(l);
  expect_covers_once(flat, triangles);
}

TEST(PolygonTriangulation, HugeConcavePolygonsAreRefusedWithWhatTheyNeed) {
  // 200,000 corners, half reflex: about 10^10 tests.
  const Corners star = regular(200000, 1.0, 2, 0.999);
  try {
    triangulate_polygon(star);
    FAIL() << "triangulated";
  } catch (const std::length_error& e) {
    EXPECT_NE(std::string(e.what()).find("200000 corners"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace thicket::hybrid
