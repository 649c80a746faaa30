#include "meshlod/decimate.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>

#include "meshlod/error.h"
#include "test_meshes.h"

namespace thicket::meshlod {
namespace {

using test_meshes::face_normal_z;
using test_meshes::terrain;
using test_meshes::uv_sphere;

// 100 rings x 200 segments: 39600 faces, 19802 vertices.
const Mesh& sphere() {
  static const Mesh m = uv_sphere(1.0, 100, 200);
  return m;
}

// 151 x 151 grid: 45000 faces.
const Mesh& bumpy_terrain() {
  static const Mesh m = terrain(151);
  return m;
}

// Every index in range, no triangle repeating a vertex.
void expect_well_formed(const Mesh& m) {
  ASSERT_NO_THROW(validate_mesh(m));
  for (size_t t = 0; t < m.face_count(); ++t) {
    const uint32_t* i = &m.indices[3 * t];
    EXPECT_TRUE(i[0] != i[1] && i[1] != i[2] && i[2] != i[0]) << "degenerate triangle " << t;
  }
}

// Closed oriented 2-manifold: every directed edge occurs exactly once and so does its reverse.
void expect_closed_manifold(const Mesh& m) {
  std::map<std::pair<uint32_t, uint32_t>, int> directed;
  for (size_t t = 0; t < m.face_count(); ++t)
    for (int k = 0; k < 3; ++k) ++directed[{m.indices[3 * t + k], m.indices[3 * t + (k + 1) % 3]}];
  size_t bad = 0;
  for (const auto& [edge, count] : directed)
    if (count != 1 || directed.count({edge.second, edge.first}) != 1) ++bad;
  EXPECT_EQ(bad, 0u) << "of " << directed.size() << " directed edges";
}

DecimationResult decimate_to(const Mesh& m, size_t target, DecimationSettings s = {}) {
  s.target_faces = target;
  return decimate(m, s);
}

TEST(Decimate, ReachesFaceTargetOnClosedSphere) {
  const Mesh& in = sphere();
  for (double fraction : {0.5, 0.1, 0.01}) {
    const size_t target = static_cast<size_t>(fraction * in.face_count());
    const DecimationResult r = decimate_to(in, target);
    std::printf("sphere %zu -> target %zu: %zu faces, %zu vertices, %.3f s\n", r.faces_before,
                target, r.faces_after, r.mesh.vertex_count(), r.seconds);
    EXPECT_EQ(r.faces_before, in.face_count());
    EXPECT_EQ(r.faces_rejected_on_import, 0u);
    EXPECT_EQ(r.faces_after, r.mesh.face_count());
    EXPECT_LE(r.faces_after, target);
    // A closed manifold loses exactly 2 faces per collapse and decimate_to_faces stops at the
    // first count <= target, so it lands on target or target - 1. (The brief's looser 0.9*target
    // would also pass; this is the exact value for a sphere, where no constraint should bind
    // even at 1 %: 396 faces still describe a convex sphere without flips.)
    EXPECT_GE(r.faces_after + 1, target);
    // Euler: a closed genus-0 triangle mesh has F = 2V - 4.
    EXPECT_EQ(r.faces_after, 2 * r.mesh.vertex_count() - 4);
    expect_well_formed(r.mesh);
    expect_closed_manifold(r.mesh);
  }
}

TEST(Decimate, ReachesFaceTargetOnOpenTerrain) {
  const Mesh& in = bumpy_terrain();
  for (double fraction : {0.5, 0.1, 0.01}) {
    const size_t target = static_cast<size_t>(fraction * in.face_count());
    const DecimationResult r = decimate_to(in, target);
    std::printf("terrain %zu -> target %zu: %zu faces, %.3f s\n", r.faces_before, target,
                r.faces_after, r.seconds);
    EXPECT_LE(r.faces_after, target);
    // Boundary collapses remove one face, interior ones two: within 2 of the target unless the
    // normal-flip check blocks every remaining collapse; 0.9 * target allows some such blocking,
    // which on this terrain does not happen even at 1 % (450 faces).
    EXPECT_GE(static_cast<double>(r.faces_after), 0.9 * static_cast<double>(target));
    expect_well_formed(r.mesh);
  }
}

TEST(Decimate, ErrorGrowsAsBudgetFalls) {
  const Mesh& in = sphere();
  double previous_hausdorff = 0, previous_rms = 0;
  MeshError at_half;
  for (double fraction : {0.5, 0.1, 0.01}) {
    const size_t target = static_cast<size_t>(fraction * in.face_count());
    const DecimationResult r = decimate_to(in, target);
    const MeshError e = measure_error(in, r.mesh);
    std::printf("sphere at %4.1f %% (%zu faces): hausdorff %.3e rms %.3e (of diagonal %.4f)\n",
                100 * fraction, r.faces_after, e.hausdorff, e.rms, e.diagonal);
    EXPECT_GT(e.hausdorff, previous_hausdorff) << fraction;
    EXPECT_GT(e.rms, previous_rms) << fraction;
    EXPECT_LE(e.rms, e.hausdorff);
    previous_hausdorff = e.hausdorff;
    previous_rms = e.rms;
    if (fraction == 0.5) at_half = e;
  }
  // A chord of length l on a unit sphere sags l^2 / 8 below it. The input's longest edges are
  // ~2*pi/200 = 0.031 (equator); halving the face count lengthens edges by ~sqrt(2) on average,
  // and the worst collapse around ~2x, so the expected deviation is ~(2 * 0.031)^2 / 8 = 5e-4,
  // 1.4e-4 of the diagonal 3.46. 1e-3 of the diagonal is a 7x margin and still 10x below the
  // brief's 1e-2; a decimater that ignored the quadrics would not stay under it.
  EXPECT_LT(at_half.hausdorff, 1e-3);
}

TEST(Decimate, InputVertexPlacementCarriesColoursOnInputVertices) {
  Mesh in = sphere();
  test_meshes::paint_by_position(in);
  DecimationSettings settings;
  settings.placement = Placement::input_vertex;
  const DecimationResult r = decimate_to(in, in.face_count() / 10, settings);
  ASSERT_EQ(r.mesh.vertex_colors.size(), r.mesh.positions.size());
  ASSERT_EQ(r.source_vertex.size(), r.mesh.vertex_count());
  for (size_t v = 0; v < r.mesh.vertex_count(); ++v) {
    const uint32_t s = r.source_vertex[v];
    ASSERT_LT(s, in.vertex_count());
    if (v > 0) {
      ASSERT_LT(r.source_vertex[v - 1], s) << "output vertices keep input order";
    }
    for (int c = 0; c < 3; ++c)  // a collapse never moves a kept vertex: exact equality
      ASSERT_EQ(r.mesh.positions[3 * v + c], in.positions[3 * s + c]) << v;
    float expected[3];
    test_meshes::color_of(&r.mesh.positions[3 * v], expected);
    for (int c = 0; c < 3; ++c) ASSERT_EQ(r.mesh.vertex_colors[3 * v + c], expected[c]) << v;
  }
}

TEST(Decimate, NoColoursInNoColoursOut) {
  const DecimationResult r = decimate_to(sphere(), 1000);
  EXPECT_TRUE(r.mesh.vertex_colors.empty());
}

// Angle in degrees between triangle t's normal and +z.
double tilt_degrees(const Mesh& m, size_t t) {
  const float* a = &m.positions[3 * m.indices[3 * t]];
  const float* b = &m.positions[3 * m.indices[3 * t + 1]];
  const float* c = &m.positions[3 * m.indices[3 * t + 2]];
  const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  const double v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  const double n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2],
                       u[0] * v[1] - u[1] * v[0]};
  const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  return std::acos(std::clamp(n[2] / len, -1.0, 1.0)) * 180.0 / test_meshes::kPi;
}

double max_tilt_degrees(const Mesh& m) {
  double worst = 0;
  for (size_t t = 0; t < m.face_count(); ++t) worst = std::max(worst, tilt_degrees(m, t));
  return worst;
}

TEST(Decimate, NoNormalFlipsOnTerrain) {
  const Mesh& in = bumpy_terrain();
  for (size_t t = 0; t < in.face_count(); ++t) ASSERT_GT(face_normal_z(in, t), 0.0);
  const double input_tilt = max_tilt_degrees(in);
  const DecimationSettings defaults;
  // Each output face is within max_normal_deviation_degrees of the normal it had in the input
  // (decimate.h), so the worst output tilt is at most input_tilt + 45; below 90 no face can point
  // down or stand edge-on. That needs a terrain whose steepest face is under 45 degrees.
  ASSERT_LT(input_tilt + defaults.max_normal_deviation_degrees, 90.0) << input_tilt;
  for (double fraction : {0.5, 0.1, 0.01}) {
    const DecimationResult r = decimate_to(in, static_cast<size_t>(fraction * in.face_count()));
    size_t down = 0;
    for (size_t t = 0; t < r.mesh.face_count(); ++t)
      if (!(face_normal_z(r.mesh, t) > 0.0)) ++down;
    const double output_tilt = max_tilt_degrees(r.mesh);
    std::printf("terrain at %4.1f %%: steepest face %.1f deg (input %.1f), %zu facing down\n",
                100 * fraction, output_tilt, input_tilt, down);
    EXPECT_EQ(down, 0u) << "faces facing down or edge-on at " << fraction;
    // 0.01 degree: float coordinates of the output against the double-precision check.
    EXPECT_LE(output_tilt, input_tilt + defaults.max_normal_deviation_degrees + 0.01);
  }
}

// A thin ring meshed unevenly, as scans are: a uv sphere's 80 x 160 grid (its faces shrinking
// towards the poles) mapped onto a torus of radii 1 and 0.08, the sphere's longitude going round
// the ring and twice its latitude round the tube.
Mesh uneven_thin_ring() {
  Mesh m = test_meshes::uv_sphere(1.0, 80, 160);
  for (size_t v = 0; v < m.vertex_count(); ++v) {
    float* p = &m.positions[3 * v];
    const double around = std::atan2(p[1], p[0]);
    const double tube = 2 * std::acos(std::clamp(double(p[2]), -1.0, 1.0));
    const double rho = 1 + 0.08 * std::cos(tube);
    p[0] = static_cast<float>(rho * std::cos(around));
    p[1] = static_cast<float>(rho * std::sin(around));
    p[2] = static_cast<float>(0.08 * std::sin(tube));
  }
  return m;
}

// At coarse levels a face stands for hundreds of input faces: the cumulative normal limit holds
// it within 45 degrees of the surface it stands for (its corners' summed input normals, or its
// own input normal), not of its own input normal alone, which refused the collapses that follow
// a thin part round (CGAL's elk.off at 2 %: 1.77x CGAL GH's Hausdorff distance, 1.05x after).
// Measured on this ring, Hausdorff with the limit over without it: 1.01 at 64 faces and 0.71 at
// 16 (with the face's own input normal as the only reference: 1.02 and 1.31, which fails).
// Both runs refuse collapses beyond the aspect-ratio limit, as when this was measured: deferring
// them (the default aspect_penalty) changes which collapses the normal limit meets, and the
// ratios become 1.07 and 1.17 (Hausdorff 0.039 and 0.073 of the diagonal with the normal limit,
// 0.036 and 0.046 when refusing), so this isolates the normal limit's rule. The distance hold
// (DecimationSettings::distance_hold) is off in both runs for the same reason (with it the
// ratios are 1.13 and 1.16).
TEST(Decimate, NormalLimitFollowsTheSurfaceACoarseFaceStandsFor) {
  const Mesh in = uneven_thin_ring();
  for (const size_t target : {size_t(64), size_t(16)}) {
    DecimationSettings refusing;
    refusing.aspect_penalty = INFINITY;
    refusing.distance_hold = 0;
    const DecimationResult limited = decimate_to(in, target, refusing);
    DecimationSettings unlimited = refusing;
    unlimited.max_normal_deviation_degrees = 180.0;
    const DecimationResult free = decimate_to(in, target, unlimited);
    ASSERT_EQ(limited.faces_after, target) << limited.stopped_because;
    ASSERT_EQ(free.faces_after, target);
    const double ratio = measure_error(in, limited.mesh).hausdorff /
                         measure_error(in, free.mesh).hausdorff;
    std::printf("thin ring at %zu faces: Hausdorff with the normal limit / without %.3f\n", target,
                ratio);
    EXPECT_LE(ratio, 1.05) << target;
  }
}

// Without normal-flip protection (180 degrees disables it) quadric collapses do fold this terrain
// over: evidence that NoNormalFlipsOnTerrain can fail, and that the setting reaches OpenMesh.
// (With the default optimal placement this terrain does not fold even unprotected: the optimal
// point stays near the surface, and a collapse creating a zero-area face is always refused. So
// this shows the setting on the DecimaterT path; the optimal path's checks are the same test in
// collapse_engine.cpp, and NoNormalFlipsOnTerrain holds them to the bound.)
TEST(Decimate, FlipProtectionIsWhatPreventsFlips) {
  DecimationSettings unprotected;
  unprotected.max_normal_deviation_degrees = 180.0;
  unprotected.placement = Placement::input_vertex;
  const Mesh& in = bumpy_terrain();
  const DecimationResult r = decimate_to(in, in.face_count() / 10, unprotected);
  size_t down = 0;
  for (size_t t = 0; t < r.mesh.face_count(); ++t)
    if (!(face_normal_z(r.mesh, t) > 0.0)) ++down;
  std::printf("terrain at 10 %% without flip protection: %zu of %zu faces face down\n", down,
              r.faces_after);
  EXPECT_GT(down, 0u);
}

// Without ModQuadricT's missing boundary planes an open mesh erodes from its edges: measured
// 9.5e-3 of the diagonal at 50 % on this terrain with plain ModQuadricT, 2.1e-4 with them (the
// same as with the boundary locked). 1e-3 sits between the two with a ~5x margin either side.
TEST(Decimate, OpenBoundaryDoesNotErode) {
  const Mesh& in = bumpy_terrain();
  const DecimationResult r = decimate_to(in, in.face_count() / 2);
  const MeshError e = measure_error(in, r.mesh);
  std::printf("terrain at 50 %%, boundary free: hausdorff %.3e rms %.3e\n", e.hausdorff, e.rms);
  EXPECT_LT(e.hausdorff, 1e-3);
}

TEST(Decimate, LockBoundaryKeepsTerrainEdges) {
  const Mesh& in = bumpy_terrain();
  DecimationSettings s;
  s.lock_boundary = true;
  const DecimationResult r = decimate_to(in, in.face_count() / 20, s);
  // The 151 x 151 grid has 600 boundary vertices; each must survive with its exact position
  // (optimal placement moves kept vertices, so survival is by position, not by index).
  auto positions_of = [](const Mesh& m) {
    std::set<std::array<float, 3>> p;
    for (size_t v = 0; v < m.vertex_count(); ++v)
      p.insert({m.positions[3 * v], m.positions[3 * v + 1], m.positions[3 * v + 2]});
    return p;
  };
  const auto kept = positions_of(r.mesh);
  auto present = [](const std::set<std::array<float, 3>>& set, const float* p) {
    return set.count({p[0], p[1], p[2]}) != 0;
  };
  size_t boundary = 0, lost = 0;
  for (size_t v = 0; v < in.vertex_count(); ++v) {
    const float x = in.positions[3 * v], y = in.positions[3 * v + 1];
    if (x == 0.f || x == 1.f || y == 0.f || y == 1.f) {
      ++boundary;
      if (!present(kept, &in.positions[3 * v])) ++lost;
    }
  }
  EXPECT_EQ(boundary, 600u);
  EXPECT_EQ(lost, 0u);
  EXPECT_LE(r.faces_after, in.face_count() / 20);

  // Without the lock, boundary vertices are collapsed too (along the edge, where the boundary
  // planes make it cheap), so the lock is what keeps them.
  const DecimationResult free = decimate_to(in, in.face_count() / 20);
  const auto kept_free = positions_of(free.mesh);
  size_t lost_free = 0;
  for (size_t v = 0; v < in.vertex_count(); ++v) {
    const float x = in.positions[3 * v], y = in.positions[3 * v + 1];
    if ((x == 0.f || x == 1.f || y == 0.f || y == 1.f) && !present(kept_free, &in.positions[3 * v]))
      ++lost_free;
  }
  EXPECT_GT(lost_free, 0u);
}

TEST(Decimate, LockedBoundaryCanStopAboveTarget) {
  // 600 locked boundary vertices need more than 450 faces (1 %): the decimater runs out of legal
  // collapses and says so through faces_after rather than breaking the lock.
  const Mesh& in = bumpy_terrain();
  DecimationSettings s;
  s.lock_boundary = true;
  const DecimationResult r = decimate_to(in, in.face_count() / 100, s);
  std::printf("terrain at 1 %% with locked boundary: %zu faces\n", r.faces_after);
  EXPECT_GT(r.faces_after, in.face_count() / 100);
  EXPECT_LT(r.faces_after, in.face_count() / 10);
}

// Longest edge / its height, the aspect ratio of ModAspectRatioT, over all faces.
double worst_aspect(const Mesh& m) {
  double worst = 0;
  for (size_t t = 0; t < m.face_count(); ++t) {
    const float* p[3];
    for (int k = 0; k < 3; ++k) p[k] = &m.positions[3 * m.indices[3 * t + k]];
    double longest2 = 0;
    for (int k = 0; k < 3; ++k) {
      double l2 = 0;
      for (int c = 0; c < 3; ++c)
        l2 += (p[(k + 1) % 3][c] - p[k][c]) * (p[(k + 1) % 3][c] - p[k][c]);
      longest2 = std::max(longest2, l2);
    }
    const double u[3] = {p[1][0] - p[0][0], p[1][1] - p[0][1], p[1][2] - p[0][2]};
    const double w[3] = {p[2][0] - p[0][0], p[2][1] - p[0][1], p[2][2] - p[0][2]};
    const double n[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2],
                         u[0] * w[1] - u[1] * w[0]};
    const double twice_area = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    worst = std::max(worst, longest2 / twice_area);
  }
  return worst;
}

TEST(Decimate, AspectRatioLimitBoundsWorstTriangle) {
  const Mesh& in = bumpy_terrain();
  DecimationSettings strict;  // limit 20, refused beyond it
  strict.aspect_penalty = INFINITY;
  // Grid right triangles: aspect 2, up to ~2.3 where the slope stretches them.
  ASSERT_LT(worst_aspect(in), 2.5);
  DecimationSettings unlimited;
  unlimited.max_aspect_ratio = 0;
  const DecimationResult a = decimate_to(in, in.face_count() / 10, unlimited);
  const DecimationResult b = decimate_to(in, in.face_count() / 10, strict);
  const DecimationResult c = decimate_to(in, in.face_count() / 10);  // deferred (the default)
  std::printf("terrain at 10 %%: worst aspect %.1f unlimited, %.1f refused beyond %.0f, %.1f "
              "deferred (%zu deferred collapses taken)\n",
              worst_aspect(a.mesh), worst_aspect(b.mesh), strict.max_aspect_ratio,
              worst_aspect(c.mesh), c.deferred_collapses);
  // Refused: no collapse may create a triangle worse than the limit unless it improves the
  // worst one around it, so from an input within the limit the output stays within it (0.1 %:
  // the module works in float).
  EXPECT_LE(worst_aspect(b.mesh), strict.max_aspect_ratio * 1.001);
  EXPECT_EQ(b.deferred_collapses, 0u);
  EXPECT_GT(worst_aspect(a.mesh), strict.max_aspect_ratio);  // the limit is what binds
  EXPECT_LE(b.faces_after, in.face_count() / 10);
  // Deferred: a collapse beyond the limit is taken only when nothing queued is cheaper than
  // aspect_penalty times its cost. On a smooth surface some collapse within the limit is always
  // about as cheap, so the limit still binds there (documented as measured on this terrain; a
  // smaller penalty, 1.5, lets the worst triangle reach 29.4).
  EXPECT_LE(worst_aspect(c.mesh), strict.max_aspect_ratio * 1.001);
  EXPECT_LE(c.faces_after, in.face_count() / 10);
}

// A closed box of flat pieces, each a grid of squares of side `cell`: size[0] x size[1] x size[2]
// cells. Every vertex is a lattice point, shared by the pieces meeting there.
Mesh gridded_box(const int size[3], float cell) {
  Mesh m;
  std::map<std::array<int, 3>, uint32_t> index;
  const auto vertex = [&](std::array<int, 3> p) {
    const auto [it, added] = index.emplace(p, uint32_t(m.vertex_count()));
    if (added)
      for (int c = 0; c < 3; ++c) m.positions.push_back(cell * float(p[c]));
    return it->second;
  };
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) {
      const int b = (axis + 1) % 3, c = (axis + 2) % 3;  // e_b x e_c = e_axis
      for (int i = 0; i < size[b]; ++i)
        for (int j = 0; j < size[c]; ++j) {
          std::array<uint32_t, 4> q;
          const int corner[4][2] = {{i, j}, {i + 1, j}, {i + 1, j + 1}, {i, j + 1}};
          for (int k = 0; k < 4; ++k) {
            std::array<int, 3> p;
            p[axis] = side * size[axis];
            p[b] = corner[k][0];
            p[c] = corner[k][1];
            q[size_t(k)] = vertex(p);
          }
          if (side == 0) std::swap(q[1], q[3]);  // facing -axis
          m.indices.insert(m.indices.end(), {q[0], q[1], q[2], q[0], q[2], q[3]});
        }
    }
  return m;
}

TEST(Decimate, AspectRatioLimitDefersSliversThatCostNothing) {
  // A thin plate of flat pieces (a CAD part): 40 x 10 x 1 cells, 1,800 faces. Its long narrow
  // sides are 40 cells by 1, so the 12 triangles that keep it exactly have aspect 40 there,
  // beyond the limit of 20; every collapse inside a flat piece costs nothing.
  const int size[3] = {40, 10, 1};
  const Mesh in = gridded_box(size, 0.1f);
  ASSERT_LT(worst_aspect(in), 2.5);
  const size_t target = 12;  // the box itself: two triangles per side
  DecimationSettings strict;
  strict.aspect_penalty = INFINITY;  // the limit refuses (before: the only rule)
  const DecimationResult refused = decimate_to(in, target, strict);
  const DecimationResult deferred = decimate_to(in, target);
  const double e_refused = measure_error(in, refused.mesh).hausdorff;
  const double e_deferred = measure_error(in, deferred.mesh).hausdorff;
  std::printf("plate to %zu faces: %zu faces, Hausdorff %.2e refused; %zu faces, %.2e deferred "
              "(%zu deferred collapses, worst aspect %.1f)\n",
              target, refused.faces_after, e_refused, deferred.faces_after, e_deferred,
              deferred.deferred_collapses, worst_aspect(deferred.mesh));
  EXPECT_LE(deferred.faces_after, target);
  // Free collapses stay free: the plate is kept to float rounding (1e-6 of the diagonal) ...
  EXPECT_LT(e_deferred, 1e-6);
  EXPECT_GT(deferred.deferred_collapses, 0u);
  // ... where refusing them leaves an error of percents of the diagonal.
  EXPECT_GT(e_refused, 1e-2);
  // And the slivers are a valid surface.
  expect_closed_manifold(deferred.mesh);
  const MeshCheck check = check_mesh(deferred.mesh);
  EXPECT_TRUE(check.manifold);
  EXPECT_FALSE(check.self_intersects);
}

TEST(Decimate, TargetAtOrAboveFaceCountPassesThrough) {
  Mesh in = uv_sphere(1.0, 8, 12);
  test_meshes::paint_by_position(in);
  const DecimationResult r = decimate_to(in, in.face_count());
  EXPECT_EQ(r.mesh.positions, in.positions);
  EXPECT_EQ(r.mesh.indices, in.indices);
  EXPECT_EQ(r.mesh.vertex_colors, in.vertex_colors);
  EXPECT_EQ(r.faces_after, r.faces_before);
  ASSERT_EQ(r.source_vertex.size(), in.vertex_count());
  EXPECT_EQ(r.source_vertex.back(), in.vertex_count() - 1);
}

TEST(Decimate, IsDeterministic) {
  const DecimationResult a = decimate_to(sphere(), 2000);
  const DecimationResult b = decimate_to(sphere(), 2000);
  EXPECT_EQ(a.mesh.positions, b.mesh.positions);
  EXPECT_EQ(a.mesh.indices, b.mesh.indices);
}

TEST(Decimate, ReportsFacesRejectedOnImport) {
  // A sphere plus a degenerate triangle and a third triangle on an existing edge (a complex,
  // non-manifold edge): OpenMesh cannot represent either, and the count must say so.
  Mesh in = uv_sphere(1.0, 10, 16);
  const size_t sphere_faces = in.face_count();
  const uint32_t extra = static_cast<uint32_t>(in.vertex_count());
  in.positions.insert(in.positions.end(), {2.f, 2.f, 2.f});
  in.indices.insert(in.indices.end(), {in.indices[0], in.indices[1], extra});  // 3rd face on edge
  in.indices.insert(in.indices.end(), {in.indices[3], in.indices[3], in.indices[4]});  // degenerate
  const DecimationResult r = decimate_to(in, 100);
  EXPECT_EQ(r.faces_before, sphere_faces + 2);
  EXPECT_EQ(r.faces_rejected_on_import, 2u);
  EXPECT_LE(r.faces_after, 100u);
  expect_closed_manifold(r.mesh);  // what remains is the sphere, decimated
}

std::string invalid_argument_message(const Mesh& m, DecimationSettings s = {}) {
  try {
    decimate(m, s);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no exception)";
}

TEST(Decimate, RejectsMalformedInput) {
  Mesh bad_index = uv_sphere(1.0, 4, 4);
  bad_index.indices[5] = 1000;
  EXPECT_NE(invalid_argument_message(bad_index).find("references vertex 1000"), std::string::npos)
      << invalid_argument_message(bad_index);

  Mesh bad_positions = uv_sphere(1.0, 4, 4);
  bad_positions.positions.pop_back();
  EXPECT_NE(invalid_argument_message(bad_positions).find("positions.size()"), std::string::npos);

  Mesh bad_indices = uv_sphere(1.0, 4, 4);
  bad_indices.indices.pop_back();
  EXPECT_NE(invalid_argument_message(bad_indices).find("indices.size()"), std::string::npos);

  Mesh bad_colors = uv_sphere(1.0, 4, 4);
  bad_colors.vertex_colors = {1.f, 0.f, 0.f};
  EXPECT_NE(invalid_argument_message(bad_colors).find("vertex_colors"), std::string::npos);

  Mesh nan = uv_sphere(1.0, 4, 4);
  nan.positions[4] = std::nanf("");
  EXPECT_NE(invalid_argument_message(nan).find("non-finite"), std::string::npos);

  DecimationSettings bad_angle;
  bad_angle.max_normal_deviation_degrees = 0;
  EXPECT_NE(invalid_argument_message(uv_sphere(1.0, 4, 4), bad_angle)
                .find("max_normal_deviation_degrees"),
            std::string::npos);
  DecimationSettings bad_aspect;
  bad_aspect.max_aspect_ratio = 0.5;
  EXPECT_NE(invalid_argument_message(uv_sphere(1.0, 4, 4), bad_aspect).find("max_aspect_ratio"),
            std::string::npos);
  for (const double penalty : {0.5, double(NAN)}) {  // below 1 would favour slivers
    DecimationSettings bad_penalty;
    bad_penalty.aspect_penalty = penalty;
    EXPECT_NE(invalid_argument_message(uv_sphere(1.0, 4, 4), bad_penalty).find("aspect_penalty"),
              std::string::npos)
        << penalty;
  }
}

}  // namespace
}  // namespace thicket::meshlod
