#include "meshlod/error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "test_meshes.h"

namespace thicket::meshlod {
namespace {

using test_meshes::uv_sphere;

// 60 rings x 120 segments: 14160 faces. Longest edge ~2*pi/120 = 0.052 (equator), which sags
// l^2/8 = 3.4e-4 below the true sphere at its midpoint.
constexpr int kRings = 60, kSegments = 120;
const double kDiagonal = 2 * std::sqrt(3.0);  // bbox [-1, 1]^3 (segments a multiple of 4)

TEST(MeasureError, MeshAgainstItselfIsZero) {
  const Mesh m = uv_sphere(1.0, kRings, kSegments);
  const MeshError e = measure_error(m, m);
  std::printf("self: hausdorff %.3e rms %.3e diagonal %.6f\n", e.hausdorff, e.rms, e.diagonal);
  // Samples are vertices (distance exactly 0) and grid points interpolated on the same triangles
  // in double: only rounding, ~1e-16 relative. 1e-9 is far above rounding, far below any real
  // error.
  EXPECT_LT(e.hausdorff, 1e-9);
  EXPECT_LT(e.rms, 1e-9);
  // Coordinates are floats of +-1 exactly at the poles and the axes' crossings.
  EXPECT_NEAR(e.diagonal, kDiagonal, 1e-6);
}

TEST(MeasureError, ConcentricSpheresAreTheirRadiusDifferenceApart) {
  const Mesh inner = uv_sphere(1.0, kRings, kSegments);
  const Mesh outer = uv_sphere(1.01, kRings, kSegments);
  for (bool swap : {false, true}) {
    const MeshError e = swap ? measure_error(outer, inner) : measure_error(inner, outer);
    const double h = e.hausdorff * e.diagonal, rms = e.rms * e.diagonal;
    std::printf("radius 1 vs 1.01%s: hausdorff %.6f rms %.6f absolute, %.4e relative\n",
                swap ? " (swapped)" : "", h, rms, e.hausdorff);
    // outer = 1.01 * inner, so a point p of either lies at most 0.01 |p| <= 0.0101 from the other
    // (its scaled image); and at least 0.01 * (distance of its face's plane from the origin),
    // >= 0.01 * (1 - 3.4e-4 sag). So both distances are within ~1 % of 0.01: 1e-4 tolerance.
    EXPECT_NEAR(h, 0.01, 1e-4);
    EXPECT_NEAR(rms, 0.01, 1e-4);
    EXPECT_LE(e.rms, e.hausdorff);
    EXPECT_NEAR(e.diagonal, (swap ? 1.01 : 1.0) * kDiagonal, 1e-5);
  }
}

// A single vertex pushed out by 0.1 must be found from either side: as a reference vertex (a
// sample of the reference, forward direction) and as a simplified vertex (backward direction).
TEST(MeasureError, FindsALocalSpikeInEitherDirection) {
  const Mesh smooth = uv_sphere(1.0, kRings, kSegments);
  Mesh spiky = smooth;
  const size_t v = 1 + 30 * kSegments;  // a vertex on the equator ring
  for (int c = 0; c < 3; ++c) spiky.positions[3 * v + c] *= 1.1f;
  for (bool spike_in_reference : {false, true}) {
    const MeshError e =
        spike_in_reference ? measure_error(spiky, smooth) : measure_error(smooth, spiky);
    const double h = e.hausdorff * e.diagonal;
    std::printf("spike in %s: hausdorff %.5f absolute, rms %.3e relative\n",
                spike_in_reference ? "reference" : "simplified", h, e.rms);
    // The tip is 0.1 above the sphere; the smooth mesh's nearest point is within the sag
    // (3.4e-4) of radius 1, so the distance is 0.1 minus at most that.
    EXPECT_NEAR(h, 0.1, 1e-3);
    // One spike among ~1e5 samples barely moves the RMS: the spike's fan covers ~1e-4 of the
    // area at distances up to 0.1.
    EXPECT_LT(e.rms, 0.1 * e.hausdorff);
  }
}

TEST(MeasureError, IsDeterministic) {
  const Mesh a = uv_sphere(1.0, kRings, kSegments);
  const Mesh b = uv_sphere(1.0, 20, 40);
  const MeshError e1 = measure_error(a, b), e2 = measure_error(a, b);
  EXPECT_EQ(e1.hausdorff, e2.hausdorff);  // bit-identical: grid sampling, ordered reduction
  EXPECT_EQ(e1.rms, e2.rms);
  EXPECT_GT(e1.hausdorff, 0.0);
}

TEST(MeasureError, IgnoresUnreferencedVerticesAndDegenerateTriangles) {
  const Mesh m = uv_sphere(1.0, kRings, kSegments);
  Mesh extra = m;
  const uint32_t far_vertex = static_cast<uint32_t>(extra.vertex_count());
  extra.positions.insert(extra.positions.end(), {5.f, 5.f, 5.f});  // referenced by nothing
  extra.indices.insert(extra.indices.end(), {0, 0, 1});            // zero area, on the surface
  (void)far_vertex;
  const MeshError e = measure_error(m, extra);
  EXPECT_LT(e.hausdorff, 1e-9);
  EXPECT_NEAR(e.diagonal, kDiagonal, 1e-6);
}

std::string invalid_argument_message(const Mesh& a, const Mesh& b) {
  try {
    measure_error(a, b);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no exception)";
}

TEST(MeasureError, RejectsBadInput) {
  const Mesh good = uv_sphere(1.0, 8, 8);
  Mesh bad_index = good;
  bad_index.indices[2] = 999;
  EXPECT_NE(invalid_argument_message(good, bad_index).find("simplified"), std::string::npos);
  EXPECT_NE(invalid_argument_message(good, bad_index).find("references vertex 999"),
            std::string::npos);
  EXPECT_NE(invalid_argument_message(bad_index, good).find("reference"), std::string::npos);

  Mesh empty;
  EXPECT_NE(invalid_argument_message(good, empty).find("no triangle"), std::string::npos);

  Mesh flat;  // all vertices at one point: no area, zero diagonal
  flat.positions = {1, 1, 1, 1, 1, 1, 1, 1, 1};
  flat.indices = {0, 1, 2};
  EXPECT_NE(invalid_argument_message(flat, good).find("no triangle"), std::string::npos);
}

}  // namespace
}  // namespace thicket::meshlod
