// Properties of the default (optimal-placement) decimation beyond reaching the face count: valid
// output (CGAL checks), lower error than keeping input vertices, colours interpolated; and the
// simplify() entry point of `thicket simplify`.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "meshlod/decimate.h"
#include "meshlod/error.h"
#include "meshlod/progressive_mesh.h"
#include "meshlod/simplify.h"
#include "test_meshes.h"

namespace thicket::meshlod {
namespace {

using test_meshes::terrain;
using test_meshes::uv_sphere;

// Two triangles crossing each other through their interiors.
Mesh crossing_triangles() {
  Mesh m;
  m.positions = {0, 0, 0, 2, 0, 0, 1, 2, 0,  // in z = 0
                 1, 1, -1, 1, 1, 1, 1, -1, 0};  // in x = 1, piercing the first
  m.indices = {0, 1, 2, 3, 4, 5};
  return m;
}

TEST(CheckMesh, DetectsSelfIntersectionAndNonManifoldness) {
  const MeshCheck crossing = check_mesh(crossing_triangles());
  EXPECT_TRUE(crossing.self_intersects);
  EXPECT_TRUE(crossing.manifold);  // two separate triangles are a valid (open) surface
  const MeshCheck sphere = check_mesh(uv_sphere(1.0, 10, 20));
  EXPECT_TRUE(sphere.manifold);
  EXPECT_FALSE(sphere.self_intersects);
  Mesh fin = uv_sphere(1.0, 10, 20);
  fin.positions.insert(fin.positions.end(), {3.f, 3.f, 3.f});
  fin.indices.insert(fin.indices.end(), {fin.indices[0], fin.indices[1], 10 * 20 - 20 + 2});
  const MeshCheck c = check_mesh(fin);
  EXPECT_FALSE(c.manifold);
  EXPECT_EQ(c.faces_not_added, 1u);
}

TEST(DecimateQuality, OutputIsManifoldAndFreeOfSelfIntersections) {
  const Mesh sphere = uv_sphere(1.0, 60, 120);
  const Mesh ground = terrain(101);
  for (const Mesh* in : {&sphere, &ground})
    for (const double fraction : {0.5, 0.1, 0.01}) {
      DecimationSettings s;
      s.target_faces = static_cast<size_t>(fraction * double(in->face_count()));
      const DecimationResult r = decimate(*in, s);
      const MeshCheck c = check_mesh(r.mesh);
      EXPECT_TRUE(c.manifold) << fraction;
      EXPECT_FALSE(c.self_intersects) << fraction;
    }
}

TEST(DecimateQuality, OptimalPlacementHasLowerErrorThanKeepingInputVertices) {
  const Mesh in = terrain(151);
  for (const double fraction : {0.1, 0.01}) {
    DecimationSettings s;
    s.target_faces = static_cast<size_t>(fraction * double(in.face_count()));
    const MeshError optimal = measure_error(in, decimate(in, s).mesh);
    s.placement = Placement::input_vertex;
    const MeshError kept = measure_error(in, decimate(in, s).mesh);
    std::printf("terrain at %4.1f %%: hausdorff %.3e optimal, %.3e input vertices; rms %.3e / %.3e\n",
                100 * fraction, optimal.hausdorff, kept.hausdorff, optimal.rms, kept.rms);
    // The whole point of optimal placement: 0.9 asks for a real gain, not a sampling
    // fluctuation. Measured: RMS 42 % lower at 10 %, 61 % at 1 %; Hausdorff 30 % lower at 10 %
    // but only 6 % at 1 %, where the worst point is a ridge that 450 faces cannot follow with
    // either placement, so at 1 % the Hausdorff error is only required not to be worse.
    EXPECT_LT(optimal.rms, 0.9 * kept.rms) << fraction;
    EXPECT_LT(optimal.hausdorff, (fraction > 0.05 ? 0.9 : 1.0) * kept.hausdorff) << fraction;
  }
}

TEST(DecimateQuality, ColoursAreInterpolatedAtTheNewPositions) {
  // Colour = 0.5 + 0.5 * position (linear). A kept vertex gets the input's colour at the input
  // surface point nearest to its new position, so it differs from color_of(position) by half its
  // distance from the input surface (measured 1.4e-3; interpolating along the collapsed edge, as
  // before normals and texcoords were carried, gave 2.6e-3).
  Mesh in = uv_sphere(1.0, 60, 120);
  test_meshes::paint_by_position(in);
  DecimationSettings s;
  s.target_faces = in.face_count() / 10;
  const DecimationResult r = decimate(in, s);
  ASSERT_EQ(r.mesh.vertex_colors.size(), r.mesh.positions.size());
  double worst = 0, moved = 0;
  for (size_t v = 0; v < r.mesh.vertex_count(); ++v) {
    float expected[3];
    test_meshes::color_of(&r.mesh.positions[3 * v], expected);
    for (int c = 0; c < 3; ++c)
      worst = std::max(worst, double(std::fabs(r.mesh.vertex_colors[3 * v + c] - expected[c])));
    // Distance from the sphere: optimal placement leaves it (input vertices are on it).
    const float* p = &r.mesh.positions[3 * v];
    moved = std::max(moved, std::fabs(std::sqrt(double(p[0]) * p[0] + double(p[1]) * p[1] +
                                                double(p[2]) * p[2]) - 1.0));
  }
  std::printf("worst colour error %.2e, worst distance off the sphere %.2e\n", worst, moved);
  EXPECT_GT(moved, 1e-5);  // vertices did move off the input: interpolation was needed
  // Placements stay within ~3e-3 of the sphere (printed above); 0.01 is far below a visible
  // colour step (1/255 = 0.004 is one 8-bit step at most 2.5x over) and far above interpolation
  // rounding; copying an endpoint's colour instead gives errors of half an edge length, ~0.05.
  EXPECT_LT(worst, 0.01);
}

TEST(Simplify, ToAFaceCount) {
  const Mesh in = uv_sphere(1.0, 40, 80);
  SimplifyRequest q;
  q.target_faces = 1000;
  const SimplifyResult r = simplify(in, q);
  EXPECT_EQ(r.faces_before, in.face_count());
  EXPECT_LE(r.faces_after, 1000u);
  EXPECT_GE(r.faces_after, 998u);  // closed mesh: 2 faces per collapse, none blocked on a sphere
  EXPECT_EQ(r.faces_after, r.mesh.face_count());
  EXPECT_EQ(r.error_bound, 0.0);
  EXPECT_TRUE(r.notes.empty());  // a clean sphere reaches its target: nothing to say
}

TEST(Simplify, SaysWhyItStoppedAboveTheFaceCountAndWhatTheInputHad) {
  // The knotted spindle crosses itself (test_meshes.h); a single face is more than any closed
  // mesh can reach (a tetrahedron's 4 is the least).
  SimplifyRequest q;
  q.target_faces = 1;
  const SimplifyResult r = simplify(test_meshes::knotted_spindle(40, 48), q);
  ASSERT_EQ(r.notes.size(), 2u);
  EXPECT_EQ(r.notes[0].find("stopped above the 1 faces asked: no legal collapse left at " +
                            std::to_string(r.faces_after) + " faces"),
            0u)
      << r.notes[0];
  EXPECT_EQ(r.notes[1].find("the input intersects itself"), 0u) << r.notes[1];
}

TEST(Simplify, ToAnErrorBound) {
  const Mesh in = uv_sphere(1.0, 40, 80);
  for (const double bound : {1e-3, 1e-2}) {
    SimplifyRequest q;
    q.target_error = bound;
    const SimplifyResult r = simplify(in, q);
    const MeshError e = measure_error(in, r.mesh);
    std::printf("--error %.0e: %zu faces, recorded %.3e, measured %.3e\n", bound, r.faces_after,
                r.error_bound, e.hausdorff);
    EXPECT_LE(r.error_bound, bound);
    // The recorded error is measure_error's own at the checkpoint levels, and the chosen level is
    // one: equal up to the samples of two separate measurements (5 %).
    EXPECT_LE(e.hausdorff, 1.05 * bound);
    EXPECT_LT(r.faces_after, in.face_count());  // it did simplify
  }
}

TEST(Simplify, RejectsAmbiguousRequests) {
  const Mesh in = uv_sphere(1.0, 8, 8);
  SimplifyRequest neither;
  EXPECT_THROW(simplify(in, neither), std::invalid_argument);
  SimplifyRequest both;
  both.target_faces = 10;
  both.target_error = 0.01;
  EXPECT_THROW(simplify(in, both), std::invalid_argument);
  SimplifyRequest negative;
  negative.target_error = -0.01;
  EXPECT_THROW(simplify(in, negative), std::invalid_argument);
  SimplifyRequest nan;
  nan.target_error = std::nan("");
  EXPECT_THROW(simplify(in, nan), std::invalid_argument);
}

}  // namespace
}  // namespace thicket::meshlod

#include "meshlod/collapse_engine.h"
#include "off_reader.h"

namespace thicket::meshlod {
namespace {

TEST(TrianglesOverlap, SeparatingAxisCases) {
  const double base[9] = {0, 0, 0, 2, 0, 0, 0, 2, 0};  // in z = 0
  const double piercing[9] = {0.5, 0.5, -1, 0.5, 0.5, 1, 0.6, -1, 0};  // crosses base's interior
  const double above[9] = {0, 0, 0.1, 2, 0, 0.1, 0, 2, 0.1};          // parallel, 0.1 above
  const double beside[9] = {2, 2, 0, 3, 2, 0, 2, 3, 0};               // coplanar, apart
  const double overlapping[9] = {0.5, 0.5, 0, 3, 0.5, 0, 0.5, 3, 0};  // coplanar, overlapping
  const double edge_neighbour[9] = {2, 0, 0, 0, 2, 0, 2, 2, 0};       // shares base's long edge
  EXPECT_TRUE(detail::triangles_overlap(base, piercing));
  EXPECT_TRUE(detail::triangles_overlap(piercing, base));
  EXPECT_FALSE(detail::triangles_overlap(base, above));
  EXPECT_FALSE(detail::triangles_overlap(base, beside));  // caught only by the in-plane axes
  EXPECT_TRUE(detail::triangles_overlap(base, overlapping));
  EXPECT_TRUE(detail::triangles_overlap(base, edge_neighbour));  // touching counts (the engine
                                                                 // shrinks neighbours first)
}

// On real meshes of CGAL's data set where, without the local intersection veto, the 10 % output
// self-intersects (measured: joint.off, rotor.off, femur.off); with it none does. Needs
// THICKET_MESH_DIR (see bench/meshlod.md); skipped without it.
TEST(DecimateQuality, LocalIntersectionVetoOnRealMeshes) {
  const std::string dir = test_meshes::mesh_dir();
  if (dir.empty()) GTEST_SKIP() << "THICKET_MESH_DIR not set";
  size_t intersecting_without = 0;
  for (const char* name : {"joint.off", "rotor.off", "femur.off"}) {
    const Mesh in = test_meshes::read_off(dir + "/" + name);
    ASSERT_FALSE(check_mesh(in).self_intersects) << name;
    DecimationSettings s;
    s.target_faces = in.face_count() / 10;
    EXPECT_FALSE(check_mesh(decimate(in, s).mesh).self_intersects) << name;
    s.prevent_local_intersections = false;
    intersecting_without += check_mesh(decimate(in, s).mesh).self_intersects;
  }
  EXPECT_GT(intersecting_without, 0u) << "the veto is what keeps these outputs clean";
}

// Two concentric spheres, 4 % apart: no vertex of one is any number of rings from the other, so
// only a test of every face near a collapse's new faces in space sees them. Decimated far, each
// sphere's faces are chords that cut inside it by much more than 4 %: the outer sphere's new
// faces would pass through the inner sphere's vertices.
Mesh nested_spheres() {
  Mesh m = uv_sphere(1.0, 30, 60);
  const Mesh inner = uv_sphere(0.96, 30, 60);
  const uint32_t offset = uint32_t(m.vertex_count());
  m.positions.insert(m.positions.end(), inner.positions.begin(), inner.positions.end());
  for (const uint32_t v : inner.indices) m.indices.push_back(v + offset);
  return m;
}

TEST(DecimateQuality, NoSelfIntersectionBetweenFacesFarApartOnTheSurface) {
  const Mesh in = nested_spheres();
  ASSERT_FALSE(check_mesh(in).self_intersects);
  for (const size_t target : {size_t(700), size_t(140), size_t(36)}) {
    DecimationSettings s;
    s.target_faces = target;
    const DecimationResult r = decimate(in, s);
    EXPECT_LE(r.faces_after, 2 * target) << target;  // it decimates, not just refuses
    const MeshCheck c = check_mesh(r.mesh);
    EXPECT_TRUE(c.manifold) << target;
    EXPECT_FALSE(c.self_intersects) << target << " faces asked, " << r.faces_after << " out";
  }
}

// Every level of the progressive mesh is a prefix of the collapses, each tested against the
// mesh as it was: none of them intersects itself, the coarse ones included.
TEST(DecimateQuality, ProgressiveLevelsStayFreeOfSelfIntersections) {
  const Mesh in = nested_spheres();
  ProgressiveSettings s;
  s.measure_errors = false;
  const ProgressiveMesh pm = build_progressive_mesh(in, s);
  ASSERT_LT(pm.base_face_count, 100u);
  size_t checked = 0;
  for (size_t level = 0; level < pm.level_count(); level += level < 300 ? 1 : 97) {
    const MeshCheck c = check_mesh(extract_level(pm, level));
    EXPECT_FALSE(c.self_intersects) << "level " << level << ", " << pm.face_count(level) << " faces";
    EXPECT_TRUE(c.manifold) << "level " << level;
    ++checked;
  }
  EXPECT_GT(checked, 300u);
}

// CGAL's knot1.off at 0.5 % of its faces: its strands come close to each other, and its coarse
// faces crossed a strand more than two rings away when only those were tested. Needs
// THICKET_MESH_DIR (bench/meshlod.md).
TEST(DecimateQuality, IntersectionTestOnAKnotAtCoarseLevels) {
  const std::string dir = test_meshes::mesh_dir();
  if (dir.empty()) GTEST_SKIP() << "THICKET_MESH_DIR not set";
  const Mesh in = test_meshes::read_off(dir + "/knot1.off");
  ASSERT_FALSE(check_mesh(in).self_intersects);
  for (const double fraction : {0.02, 0.005}) {
    DecimationSettings s;
    s.target_faces = static_cast<size_t>(fraction * double(in.face_count()));
    const DecimationResult r = decimate(in, s);
    EXPECT_FALSE(check_mesh(r.mesh).self_intersects) << fraction << ": " << r.faces_after;
  }
  ProgressiveSettings ps;
  ps.measure_errors = false;
  const ProgressiveMesh pm = build_progressive_mesh(in, ps);
  for (size_t level = 0; level < pm.level_count() && pm.face_count(level) <= 400; ++level)
    EXPECT_FALSE(check_mesh(extract_level(pm, level)).self_intersects)
        << "level " << level << ", " << pm.face_count(level) << " faces";
}

}  // namespace
}  // namespace thicket::meshlod
