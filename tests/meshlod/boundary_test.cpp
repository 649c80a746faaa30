// Open boundaries under decimation (issue 21, item 1): a boundary is simplified like the rest of
// the surface (its vertex count falls), but it stays where it was: the boundary polyline of the
// output is measured against the input's (symmetric Hausdorff distance between the polylines),
// on a curved sheet with many round holes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <stdexcept>
#include <utility>
#include <vector>

#include "meshlod/decimate.h"
#include "meshlod/error.h"
#include "test_meshes.h"

namespace thicket::meshlod {
namespace {

using test_meshes::kPi;

// A curved sheet over [0, 1]^2 (a dome of height 0.15 with ripples), n x n cells, with `holes`
// x `holes` round holes of radius 0.35 / holes: every face whose centroid lies inside a hole is
// left out, and the vertices around the hole are moved onto its circle (radially in x, y; z
// follows the sheet), so each hole is a fine polygon inscribed in a circle, as in a scan, not a
// staircase of grid edges. Open: the outer rim plus holes^2 boundary loops.
Mesh sheet_with_holes(int n, int holes) {
  Mesh m;
  auto height = [](double x, double y) {
    return 0.15 * (1 - (2 * x - 1) * (2 * x - 1)) * (1 - (2 * y - 1) * (2 * y - 1)) +
           0.01 * std::sin(5 * kPi * x) * std::sin(3 * kPi * y);
  };
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const double x = double(i) / n, y = double(j) / n;
      m.positions.insert(m.positions.end(),
                         {float(x), float(y), float(height(x, y))});
    }
  const double r = 0.35 / holes;
  auto in_hole = [&](double x, double y) {
    const double cx = (std::floor(x * holes) + 0.5) / holes, cy = (std::floor(y * holes) + 0.5) / holes;
    return (x - cx) * (x - cx) + (y - cy) * (y - cy) < r * r;
  };
  auto id = [n](int i, int j) { return uint32_t(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const uint32_t a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      const double x = (i + 0.5) / n, y = (j + 0.5) / n;
      // Each triangle's centroid is a third of a cell off the cell's centre.
      if (!in_hole(x + 1.0 / (6 * n), y - 1.0 / (6 * n))) m.indices.insert(m.indices.end(), {a, b, c});
      if (!in_hole(x - 1.0 / (6 * n), y + 1.0 / (6 * n))) m.indices.insert(m.indices.end(), {a, c, d});
    }
  std::vector<int> faces_at(m.vertex_count(), 0);
  for (const uint32_t v : m.indices) ++faces_at[v];
  for (size_t v = 0; v < m.vertex_count(); ++v) {
    float* p = &m.positions[3 * v];
    const double cx = (std::floor(p[0] * holes) + 0.5) / holes;
    const double cy = (std::floor(p[1] * holes) + 0.5) / holes;
    const double dx = p[0] - cx, dy = p[1] - cy, d = std::hypot(dx, dy);
    // An inner grid vertex has 6 faces; one by a hole has fewer, and so has one on the rim.
    const bool rim = p[0] == 0.f || p[0] == 1.f || p[1] == 0.f || p[1] == 1.f;
    if (faces_at[v] == 0 || faces_at[v] == 6 || rim) continue;
    p[0] = float(cx + dx * r / d);
    p[1] = float(cy + dy * r / d);
    p[2] = float(height(p[0], p[1]));
  }
  // Drop the vertices no face uses (the holes' interiors).
  std::vector<uint32_t> remap(m.vertex_count(), 0xffffffffu);
  Mesh out;
  for (uint32_t& v : m.indices) {
    if (remap[v] == 0xffffffffu) {
      remap[v] = uint32_t(out.vertex_count());
      out.positions.insert(out.positions.end(), &m.positions[3 * v], &m.positions[3 * v] + 3);
    }
    out.indices.push_back(remap[v]);
  }
  return out;
}

// The boundary edges of a mesh (edges with one face), as pairs of positions.
struct Segment {
  double a[3], b[3];
};
// Each runs in its face's winding order (a hole's boundary then runs clockwise seen from +z).
std::vector<Segment> boundary_segments(const Mesh& m) {
  std::map<std::pair<uint32_t, uint32_t>, int> count;
  for (size_t f = 0; f < m.face_count(); ++f)
    for (int k = 0; k < 3; ++k) {
      const uint32_t u = m.indices[3 * f + k], v = m.indices[3 * f + (k + 1) % 3];
      ++count[{std::min(u, v), std::max(u, v)}];
    }
  std::vector<Segment> out;
  for (size_t f = 0; f < m.face_count(); ++f)
    for (int k = 0; k < 3; ++k) {
      const uint32_t u = m.indices[3 * f + k], v = m.indices[3 * f + (k + 1) % 3];
      if (count[{std::min(u, v), std::max(u, v)}] != 1) continue;
      Segment s;
      for (int c = 0; c < 3; ++c) {
        s.a[c] = m.positions[3 * u + c];
        s.b[c] = m.positions[3 * v + c];
      }
      out.push_back(s);
    }
  return out;
}

// The largest relative change of a hole's area (projected on z = 0, by the shoelace formula
// over its boundary edges) between `in` and `out`; holes as in sheet_with_holes.
double worst_hole_area_change(const Mesh& in, const Mesh& out, int holes) {
  auto areas = [holes](const Mesh& m) {
    std::vector<double> a(size_t(holes * holes), 0.0);
    for (const Segment& s : boundary_segments(m)) {
      const double mx = 0.5 * (s.a[0] + s.b[0]), my = 0.5 * (s.a[1] + s.b[1]);
      if (mx <= 0 || mx >= 1 || my <= 0 || my >= 1) continue;
      const int i = std::min(holes - 1, int(mx * holes)), j = std::min(holes - 1, int(my * holes));
      const double cx = (i + 0.5) / holes, cy = (j + 0.5) / holes;
      if (std::hypot(mx - cx, my - cy) > 0.45 / holes) continue;  // the rim
      // Clockwise around the hole: minus the shoelace term.
      a[size_t(j * holes + i)] -=
          0.5 * ((s.a[0] - cx) * (s.b[1] - cy) - (s.b[0] - cx) * (s.a[1] - cy));
    }
    return a;
  };
  const std::vector<double> a = areas(in), b = areas(out);
  double worst = 0;
  for (size_t h = 0; h < a.size(); ++h) worst = std::max(worst, std::fabs(b[h] / a[h] - 1));
  return worst;
}

double distance_to_segment(const double* p, const Segment& s) {
  double d[3], e[3], dd = 0, de = 0;
  for (int c = 0; c < 3; ++c) {
    e[c] = s.b[c] - s.a[c];
    d[c] = p[c] - s.a[c];
    dd += e[c] * e[c];
    de += d[c] * e[c];
  }
  const double t = dd > 0 ? std::clamp(de / dd, 0.0, 1.0) : 0.0;
  double r = 0;
  for (int c = 0; c < 3; ++c) r += (d[c] - t * e[c]) * (d[c] - t * e[c]);
  return std::sqrt(r);
}

// The largest distance from a point of polyline `from` (16 samples per segment, ends included)
// to polyline `to`.
double one_sided(const std::vector<Segment>& from, const std::vector<Segment>& to) {
  double worst = 0;
  for (const Segment& s : from)
    for (int k = 0; k <= 16; ++k) {
      double p[3];
      for (int c = 0; c < 3; ++c) p[c] = s.a[c] + (s.b[c] - s.a[c]) * k / 16.0;
      double best = 1e300;
      for (const Segment& t : to) best = std::min(best, distance_to_segment(p, t));
      worst = std::max(worst, best);
    }
  return worst;
}

// Symmetric Hausdorff distance between the two meshes' boundary polylines (absolute units).
double boundary_hausdorff(const Mesh& a, const Mesh& b) {
  const std::vector<Segment> sa = boundary_segments(a), sb = boundary_segments(b);
  return std::max(one_sided(sa, sb), one_sided(sb, sa));
}

struct BoundaryResult {
  size_t faces, boundary_edges;
  double surface, boundary;  // Hausdorff errors, relative to the diagonal
  double hole_area;          // worst relative change of a hole's area
};

BoundaryResult decimate_sheet(const Mesh& in, int holes, size_t target, double boundary_weight,
                              double distance_hold = DecimationSettings{}.distance_hold) {
  DecimationSettings s;
  s.target_faces = target;
  s.boundary_weight = boundary_weight;
  s.distance_hold = distance_hold;
  const DecimationResult r = decimate(in, s);
  const MeshError e = measure_error(in, r.mesh);
  return {r.faces_after, boundary_segments(r.mesh).size(), e.hausdorff,
          boundary_hausdorff(in, r.mesh) / e.diagonal, worst_hole_area_change(in, r.mesh, holes)};
}

TEST(Boundary, HolesKeepTheirShapeWhileTheirEdgesAreDecimated) {
  // 96 x 96 cells, 5 x 5 holes of radius 0.07 (6.7 cells), 1,696 boundary edges in 26 loops.
  const Mesh in = sheet_with_holes(96, 5);
  const size_t boundary_in = boundary_segments(in).size();
  for (const double fraction : {0.1, 0.02}) {
    const size_t target = size_t(fraction * double(in.face_count()));
    // The boundary planes' weight alone is compared with the distance hold off in both runs
    // (DecimationSettings::distance_hold, which measures the rims too: with it, weight 1 erodes
    // them less); the defaults must keep the holes as well.
    const BoundaryResult r = decimate_sheet(in, 5, target, DecimationSettings{}.boundary_weight, 0);
    const BoundaryResult weak = decimate_sheet(in, 5, target, 1.0, 0);
    const BoundaryResult defaults = decimate_sheet(in, 5, target, DecimationSettings{}.boundary_weight);
    for (const BoundaryResult* x : {&r, &weak, &defaults})
      std::printf("sheet with 25 holes at %4.1f %%, boundary weight %s: %zu faces, boundary edges "
                  "%zu -> %zu, hausdorff surface %.3e boundary %.3e, worst hole area change %.3f\n",
                  100 * fraction,
                  x == &r ? "default, no distance hold" : x == &weak ? "1, no distance hold" : "default, distance hold",
                  x->faces, boundary_in, x->boundary_edges, x->surface, x->boundary, x->hole_area);
    EXPECT_LE(defaults.faces, target);
    EXPECT_LT(defaults.boundary_edges, boundary_in * (fraction > 0.05 ? 6 : 2) / 10);
    if (fraction > 0.05) {
      EXPECT_LT(defaults.hole_area, 0.005);
    }
    EXPECT_LE(r.faces, target);
    // Simplified, not frozen: fewer boundary edges in proportion to the faces' reduction
    // (measured 846 of 1,696 at 10 %, 178 at 2 %; lock_boundary would keep all 1,696).
    EXPECT_LT(r.boundary_edges, boundary_in * (fraction > 0.05 ? 6 : 2) / 10);
    // Not eroded: the rims stay closer to the input's rims than with boundary planes of a face
    // plane's weight (measured 1.01e-3 against 1.56e-3 at 10 %, 8.1e-3 against 1.06e-2 at 2 %),
    EXPECT_LT(r.boundary, (fraction > 0.05 ? 0.75 : 1.0) * weak.boundary);
    // and at 10 % every hole keeps its area within half a percent, a rim displacement of a
    // sixtieth of a cell on average (measured 0.3 %; 0.9 % with weight 1). At 2 % a hole is
    // a polygon of ~7 edges, which alone changes its area by ~13 % (measured 11 %).
    if (fraction > 0.05) {
      EXPECT_LT(r.hole_area, 0.005);
      EXPECT_GT(weak.hole_area, r.hole_area);
    }
  }
}

TEST(Boundary, WeightIsValidated) {
  DecimationSettings s;
  s.target_faces = 10;
  const Mesh in = sheet_with_holes(16, 2);
  for (const double w : {0.0, -1.0, std::nan(""), HUGE_VAL}) {
    s.boundary_weight = w;
    EXPECT_THROW(decimate(in, s), std::invalid_argument) << w;
  }
}

}  // namespace
}  // namespace thicket::meshlod
