// The distance hold (DecimationSettings::distance_hold): a collapse whose new faces lie much
// farther from the input surface than those of any collapse so far is sent back into the queue
// once. Its quadric cost measures the kept vertex against the planes merged into it, not the new
// faces against the surface; on these procedural surfaces, as on CGAL's turbine.off and bull.off
// (bench/meshlod.md), one such collapse at a coarse level sets the Hausdorff distance.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "meshlod/decimate.h"
#include "meshlod/error.h"
#include "meshlod/simplify.h"
#include "test_meshes.h"

namespace thicket::meshlod {
namespace {

// A rounded box: the unit sphere's directions d scaled onto |x|^6 + |y|^6 + |z|^6 = 1 (flat
// sides, rounded edges and corners, like a machined part).
Mesh rounded_box(int rings, int segments) {
  Mesh m = test_meshes::uv_sphere(1.0, rings, segments);
  for (size_t v = 0; v < m.vertex_count(); ++v) {
    float* p = &m.positions[3 * v];
    const double r = std::pow(std::pow(std::fabs(p[0]), 6) + std::pow(std::fabs(p[1]), 6) +
                                  std::pow(std::fabs(p[2]), 6),
                              1.0 / 6);
    for (int k = 0; k < 3; ++k) p[k] = float(p[k] / r);
  }
  return m;
}

struct Compared {
  double with_hold, without_hold;
  size_t held;
};

Compared compare(const Mesh& in, double fraction) {
  DecimationSettings s;
  s.target_faces = size_t(fraction * double(in.face_count()));
  const DecimationResult with = decimate(in, s);
  s.distance_hold = 0;
  const DecimationResult without = decimate(in, s);
  EXPECT_LE(with.faces_after, s.target_faces);  // (a boundary collapse removes one face)
  EXPECT_GE(with.faces_after + 1, s.target_faces);
  EXPECT_TRUE(check_mesh(with.mesh).manifold);
  EXPECT_FALSE(check_mesh(with.mesh).self_intersects);
  return {measure_error(in, with.mesh).hausdorff, measure_error(in, without.mesh).hausdorff,
          with.held_collapses};
}

TEST(DistanceHold, KeepsCoarseLevelsCloserToTheSurface) {
  const Mesh ground = test_meshes::terrain(101);
  const Mesh box = rounded_box(40, 80);
  for (const Mesh* in : {&ground, &box}) {
    const Compared c = compare(*in, 0.02);
    std::printf("%s at 2 %%: Hausdorff %.3e with the hold (%zu collapses held), %.3e without\n",
                in == &ground ? "terrain 101 x 101" : "rounded box", c.with_hold, c.held,
                c.without_hold);
    EXPECT_GT(c.held, 0u);
    // Measured: 0.62x (terrain) and 0.64x (rounded box).
    EXPECT_LT(c.with_hold, 0.75 * c.without_hold);
  }
}

TEST(DistanceHold, OffChangesNothingElseAndIsValidated) {
  const Mesh sphere = test_meshes::uv_sphere(1.0, 20, 40);
  DecimationSettings s;
  s.target_faces = 100;
  s.distance_hold = 0;
  const DecimationResult r = decimate(sphere, s);
  EXPECT_EQ(r.held_collapses, 0u);
  EXPECT_LE(r.faces_after, 100u);
  for (const double bad : {0.5, -1.0, double(NAN), double(INFINITY)}) {
    s.distance_hold = bad;
    EXPECT_THROW(decimate(sphere, s), std::invalid_argument) << bad;
  }
}

// simplify() (thicket simplify --faces) measures only the end of the run (the one-off window,
// collapse_engine.cpp) and does not repair twice; with the hold off it must make decimate()'s
// mesh exactly, and with it the checks of a decimation still hold.
TEST(DistanceHold, SimplifyDiffersFromDecimateOnlyByTheWindow) {
  const Mesh ground = test_meshes::terrain(101);
  const Mesh box = rounded_box(40, 80);
  for (const Mesh* in : {&ground, &box}) {
    SimplifyRequest q;
    q.target_faces = size_t(0.02 * double(in->face_count()));
    q.decimation.distance_hold = 0;
    DecimationSettings s;
    s.target_faces = q.target_faces;
    s.distance_hold = 0;
    const Mesh decimated = decimate(*in, s).mesh;
    const Mesh simplified = simplify(*in, q).mesh;
    EXPECT_EQ(simplified.indices, decimated.indices);
    EXPECT_EQ(simplified.positions, decimated.positions);
    q.decimation.distance_hold = 1.25;
    const SimplifyResult held = simplify(*in, q);
    EXPECT_LE(held.mesh.face_count(), q.target_faces);
    EXPECT_TRUE(check_mesh(held.mesh).manifold);
    EXPECT_FALSE(check_mesh(held.mesh).self_intersects);
  }
}

}  // namespace
}  // namespace thicket::meshlod
