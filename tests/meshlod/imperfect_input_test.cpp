// Decimation of the meshes people have (issue 21, items 2 and 3): cracks between unwelded parts,
// input that already intersects itself, and targets the topology cannot reach, which must be
// reported rather than silently missed.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "meshlod/decimate.h"
#include "meshlod/error.h"
#include "test_meshes.h"

namespace thicket::meshlod {
namespace {

DecimationResult decimate_to(const Mesh& in, size_t target) {
  DecimationSettings s;
  s.target_faces = target;
  return decimate(in, s);
}

TEST(ImperfectInput, AnUnweldedCrackIsDecimatedLikeAnyBoundary) {
  // Two hemispheres whose equators are copies of each other (positions only): before issue 21
  // the 160 crack vertices were locked as if they were an attribute seam and decimation stopped
  // at 176 faces for 124 asked (Hausdorff 6.1e-2).
  const Mesh in = test_meshes::unwelded_sphere(1.0, 40, 80);
  const size_t target = in.face_count() / 50;
  const DecimationResult r = decimate_to(in, target);
  const MeshError e = measure_error(in, r.mesh);
  std::printf("unwelded sphere at 2 %%: %zu faces (asked %zu), hausdorff %.3e\n", r.faces_after,
              target, e.hausdorff);
  EXPECT_EQ(r.seam_vertices, 0u);
  EXPECT_LE(r.faces_after, target);
  EXPECT_TRUE(r.stopped_because.empty()) << r.stopped_because;
  EXPECT_TRUE(check_mesh(r.mesh).manifold);
  // The crack's two sides are held by their boundary planes: at 124 faces the error is near a
  // welded sphere's at the same count (measured 1.76e-2 against 1.17e-2), not that of a frozen
  // band (6.1e-2). (1.72e-2 while the intersection test looked only two rings around a
  // collapse: it did not see the crack's other side, whose faces a collapse next to the crack
  // can now no longer cross.)
  const MeshError welded = measure_error(
      test_meshes::uv_sphere(1.0, 40, 80),
      decimate_to(test_meshes::uv_sphere(1.0, 40, 80), target).mesh);
  EXPECT_LT(e.hausdorff, 1.6 * welded.hausdorff);
}

TEST(ImperfectInput, AnIntersectionInTheInputDoesNotStopDecimation) {
  // The spindle's bands A-B and C-D cross (test_meshes.h). Before issue 21 the local
  // intersection test refused every collapse whose fan met that crossing, so decimation stopped
  // at 72 faces for 21 asked, and at 2 % the error was 8.5e-2 (now 3.8e-2).
  const Mesh in = test_meshes::knotted_spindle(40, 48);
  ASSERT_TRUE(check_mesh(in).self_intersects);
  for (const size_t target : {in.face_count() / 50, in.face_count() / 200}) {
    const DecimationResult r = decimate_to(in, target);
    const MeshError e = measure_error(in, r.mesh);
    std::printf("knotted spindle: %zu faces (asked %zu), hausdorff %.3e, inherited overlaps %zu, "
                "fallback collapses %zu\n",
                r.faces_after, target, e.hausdorff, r.inherited_overlaps, r.fallback_collapses);
    EXPECT_LE(r.faces_after, target);
    EXPECT_GT(r.inherited_overlaps, 0u);  // the crossing was met, and let pass
    EXPECT_TRUE(check_mesh(r.mesh).manifold);
  }
}

TEST(ImperfectInput, AnIntersectionTheInputDidNotHaveIsStillRefused) {
  // The inherited-overlap rule must not weaken the test on clean input: the sphere has no
  // crossing, so no overlap is ever inherited and the output stays free of self-intersections.
  const Mesh in = test_meshes::uv_sphere(1.0, 40, 80);
  const DecimationResult r = decimate_to(in, in.face_count() / 100);
  EXPECT_EQ(r.inherited_overlaps, 0u);
  EXPECT_FALSE(check_mesh(r.mesh).self_intersects);
}

TEST(ImperfectInput, AnUnreachableTargetIsReportedWithItsReason) {
  // A grid with 3 x 3 one-face holes: every hole is a boundary loop of three edges, which no
  // collapse can shrink (it would close the hole), so the mesh cannot go below a few faces per
  // hole.
  Mesh in = test_meshes::terrain(31);
  Mesh holed;
  holed.positions = in.positions;
  for (size_t f = 0; f < in.face_count(); ++f) {
    const size_t row = f / 60, column = (f % 60) / 2;
    if (f % 2 == 0 && row % 10 == 5 && column % 10 == 5) continue;  // leave a hole
    for (int k = 0; k < 3; ++k) holed.indices.push_back(in.indices[3 * f + k]);
  }
  const DecimationResult far = decimate_to(holed, 4);
  std::printf("grid with 9 holes to 4 faces: %zu faces: %s\n", far.faces_after,
              far.stopped_because.c_str());
  EXPECT_GT(far.faces_after, 4u);
  EXPECT_NE(far.stopped_because.find("no legal collapse left at " +
                                     std::to_string(far.faces_after) + " faces"),
            std::string::npos);
  EXPECT_NE(far.stopped_because.find("topology"), std::string::npos);
  // A reachable target says nothing.
  const DecimationResult near = decimate_to(holed, holed.face_count() / 10);
  EXPECT_LE(near.faces_after, holed.face_count() / 10);
  EXPECT_TRUE(near.stopped_because.empty());
}

}  // namespace
}  // namespace thicket::meshlod
