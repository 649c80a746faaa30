#include "meshlod/repair.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <stdexcept>
#include <string>

#include "meshlod/decimate.h"
#include "meshlod/error.h"
#include "meshlod/progressive_mesh.h"
#include "test_meshes.h"

namespace thicket::meshlod {
namespace {

//        3
//       /|\        A tetrahedron, outward winding: 4 faces, 6 edges, closed.
//      / | \       Vertices 0 (0,0,0), 1 (1,0,0), 2 (0,1,0), 3 (0,0,1).
//     0--|--1
//      \ | /
//        2
Mesh tetrahedron() {
  Mesh m;
  m.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  m.indices = {0, 2, 1, 0, 1, 3, 1, 2, 3, 0, 3, 2};
  return m;
}

std::string repair_error(const Mesh& m, const RepairSettings& s = {}) {
  try {
    repair_mesh(m, s);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no exception)";
}

TEST(RepairMesh, CleanMeshComesBackUnchanged) {
  const Mesh in = tetrahedron();
  const RepairedMesh r = repair_mesh(in);
  EXPECT_EQ(r.mesh.positions, in.positions);
  EXPECT_EQ(r.mesh.indices, in.indices);
  EXPECT_EQ(r.report.faces_removed(), 0u);
  EXPECT_EQ(r.report.isolated_vertices, 0u);
  EXPECT_EQ(r.report.boundary_edges, 0u);
  EXPECT_EQ(r.source_face, (std::vector<uint32_t>{0, 1, 2, 3}));
}

TEST(RepairMesh, RemovesDegenerateAndDuplicateFaces) {
  Mesh in = tetrahedron();
  in.indices.insert(in.indices.end(), {1, 1, 2});  // repeated index: face 4
  in.indices.insert(in.indices.end(), {0, 2, 1});  // face 0 again: face 5
  in.indices.insert(in.indices.end(), {1, 2, 0});  // face 0 rotated: face 6
  in.indices.insert(in.indices.end(), {0, 1, 2});  // face 0 reversed: face 7
  const RepairedMesh r = repair_mesh(in);
  EXPECT_EQ(r.report.degenerate_faces, 1u);
  EXPECT_EQ(r.report.duplicate_faces, 3u);
  EXPECT_EQ(r.report.nonmanifold_faces, 0u);
  EXPECT_EQ(r.mesh.indices, tetrahedron().indices);  // the first copy of each face stays
  EXPECT_TRUE(check_mesh(r.mesh).manifold);
}

TEST(RepairMesh, RemovesAThirdFaceOnAnEdge) {
  // A fin on edge 0-1 of the tetrahedron: vertex 4 below it, triangle (0, 1, 4) makes the edge
  // carry three faces.
  Mesh in = tetrahedron();
  in.positions.insert(in.positions.end(), {0.5f, -1.f, 0.f});
  in.indices.insert(in.indices.end(), {0, 1, 4});
  ASSERT_FALSE(check_mesh(in).manifold);
  // 1 of 5 faces is more than the default 5 %: rejected by default, repaired when allowed.
  EXPECT_THROW(repair_mesh(in), std::invalid_argument);
  RepairSettings lenient;
  lenient.max_nonmanifold_fraction = 0.2;
  const RepairedMesh r = repair_mesh(in, lenient);
  EXPECT_EQ(r.report.nonmanifold_faces, 1u);
  EXPECT_EQ(r.report.isolated_vertices, 1u);  // vertex 4 belonged to the fin only
  EXPECT_EQ(r.mesh.vertex_count(), 4u);
  EXPECT_EQ(r.mesh.indices, tetrahedron().indices);
  EXPECT_TRUE(check_mesh(r.mesh).manifold);
}

TEST(RepairMesh, RemovesIsolatedVerticesAndMapsTheRest) {
  Mesh in = tetrahedron();
  // Vertex 0 unused: shift everything by one and put a stray vertex first.
  in.positions.insert(in.positions.begin(), {9.f, 9.f, 9.f});
  for (uint32_t& v : in.indices) ++v;
  in.positions.insert(in.positions.end(), {7.f, 7.f, 7.f});  // and one at the end
  const RepairedMesh r = repair_mesh(in);
  EXPECT_EQ(r.report.isolated_vertices, 2u);
  EXPECT_EQ(r.source_vertex, (std::vector<uint32_t>{1, 2, 3, 4}));
  EXPECT_EQ(r.mesh.positions, tetrahedron().positions);
  EXPECT_EQ(r.mesh.indices, tetrahedron().indices);
}

TEST(RepairMesh, KeepsHolesOpenAndCountsTheirEdges) {
  Mesh in = tetrahedron();
  in.indices.resize(9);  // drop the bottom... one face: a triangular hole
  const RepairedMesh r = repair_mesh(in);
  EXPECT_EQ(r.report.boundary_edges, 3u);
  EXPECT_EQ(r.mesh.face_count(), 3u);
  // A holed sphere decimates and keeps its hole's rim in place (boundary planes).
  Mesh sphere = test_meshes::uv_sphere(1.0, 30, 60);
  sphere.indices.erase(sphere.indices.begin(), sphere.indices.begin() + 3 * 60);  // north cap
  DecimationSettings s;
  s.target_faces = sphere.face_count() / 10;
  const DecimationResult d = decimate(sphere, s);
  EXPECT_LE(d.faces_after, s.target_faces);
  const MeshCheck c = check_mesh(d.mesh);
  EXPECT_TRUE(c.manifold);
  EXPECT_FALSE(c.self_intersects);
  // 1 % of the diagonal: the rim's 60 edges of length ~0.1 may be coarsened, but the hole must not
  // close or grow (closing it would move the surface by ~0.3, 9 % of the diagonal).
  EXPECT_LT(measure_error(sphere, d.mesh).hausdorff, 1e-2);
}

TEST(RepairMesh, KeepsZeroAreaFacesAndDecimationRemovesThem) {
  // A sphere with one equator vertex moved onto its neighbour: two faces become zero-area with
  // distinct indices. Removing them would open a slit; collapsing the zero-length edge is free.
  Mesh in = test_meshes::uv_sphere(1.0, 20, 40);
  const uint32_t v = 1 + 10 * 40, w = v + 1;  // neighbours on ring 11
  for (int c = 0; c < 3; ++c) in.positions[3 * v + c] = in.positions[3 * w + c];
  const RepairedMesh r = repair_mesh(in);
  EXPECT_EQ(r.report.zero_area_faces, 2u);
  EXPECT_EQ(r.report.faces_removed(), 0u);
  DecimationSettings s;
  s.target_faces = in.face_count() - 2;  // exactly one collapse
  const DecimationResult d = decimate(in, s);
  EXPECT_EQ(repair_mesh(d.mesh).report.zero_area_faces, 0u);
}

TEST(RepairMesh, RejectsMostlyNonManifoldInput) {
  // Twenty triangles sharing one edge, all oriented 0 -> 1: only the first fits a manifold (a
  // second would need the opposite orientation), so 19 are non-manifold (95 % > 5 %).
  Mesh fan;
  fan.positions = {0, 0, 0, 1, 0, 0};
  for (int i = 0; i < 20; ++i) {
    fan.positions.insert(fan.positions.end(), {0.5f, std::cos(0.3f * i), std::sin(0.3f * i)});
    fan.indices.insert(fan.indices.end(), {0, 1, uint32_t(2 + i)});
  }
  const std::string message = repair_error(fan);
  EXPECT_NE(message.find("19 of 20 triangles lie on non-manifold edges"), std::string::npos)
      << message;
  RepairSettings lenient;
  lenient.max_nonmanifold_fraction = 1.0;
  EXPECT_EQ(repair_mesh(fan, lenient).mesh.face_count(), 1u);
  // decimate() keeps its contract (drop and count what OpenMesh cannot hold); the progressive
  // mesh, built once per asset, refuses a mesh that is mostly not a surface.
  DecimationSettings s;
  s.target_faces = 1;
  const DecimationResult d = decimate(fan, s);
  EXPECT_EQ(d.faces_rejected_on_import, 19u);
  EXPECT_EQ(d.faces_after, 1u);
  EXPECT_THROW(build_progressive_mesh(fan), std::invalid_argument);
  Mesh degenerate_only;
  degenerate_only.positions = {0, 0, 0, 1, 0, 0};
  degenerate_only.indices = {0, 0, 1};
  const DecimationResult nothing = decimate(degenerate_only, DecimationSettings{});  // target 0
  EXPECT_EQ(nothing.faces_after, 0u);
  EXPECT_EQ(nothing.faces_rejected_on_import, 1u);
}

TEST(RepairMesh, RejectsMeshesWithNothingUsable) {
  Mesh degenerate;
  degenerate.positions = {0, 0, 0, 1, 0, 0};
  degenerate.indices = {0, 0, 1, 1, 1, 0};
  EXPECT_NE(repair_error(degenerate).find("no usable triangle"), std::string::npos);
  EXPECT_NE(repair_error(Mesh()).find("no usable triangle"), std::string::npos);
  Mesh bad = tetrahedron();
  bad.indices[0] = 17;
  EXPECT_NE(repair_error(bad).find("references vertex 17"), std::string::npos);
  RepairSettings s;
  s.max_nonmanifold_fraction = 2;
  EXPECT_NE(repair_error(tetrahedron(), s).find("max_nonmanifold_fraction"), std::string::npos);
}

// Random triangle soups over few vertices (many non-manifold edges, duplicates, degenerate
// faces) through repair, decimation and progressive meshes: each either succeeds with a valid
// mesh or throws std::invalid_argument, never crashes or returns garbage.
TEST(RepairMesh, RandomSoupsNeverCrash) {
  std::mt19937 rng(7);
  size_t accepted = 0, rejected = 0;
  for (int trial = 0; trial < 300; ++trial) {
    Mesh m;
    const int nv = 4 + int(rng() % 12), nf = 1 + int(rng() % 30);
    for (int i = 0; i < 3 * nv; ++i) m.positions.push_back(float(rng() % 5));  // coincidences
    for (int i = 0; i < 3 * nf; ++i) m.indices.push_back(uint32_t(rng() % uint32_t(nv)));
    RepairSettings lenient;
    lenient.max_nonmanifold_fraction = trial % 2 ? 1.0 : 0.05;
    try {
      const RepairedMesh r = repair_mesh(m, lenient);
      ASSERT_NO_THROW(validate_mesh(r.mesh));
      ASSERT_GT(r.mesh.face_count(), 0u);
      ASSERT_TRUE(check_mesh(r.mesh).manifold) << trial;
      DecimationSettings s;
      s.target_faces = r.mesh.face_count() / 2;
      const DecimationResult d = decimate(r.mesh, s);
      ASSERT_NO_THROW(validate_mesh(d.mesh));
      ProgressiveSettings ps;
      ps.measure_errors = false;
      const ProgressiveMesh pm = build_progressive_mesh(r.mesh, ps);
      for (size_t level = 0; level <= pm.split_count(); ++level)
        ASSERT_NO_THROW(validate_mesh(extract_level(pm, level)));
      ++accepted;
    } catch (const std::invalid_argument&) {
      ++rejected;
    }
  }
  std::printf("random soups: %zu repaired and decimated, %zu rejected\n", accepted, rejected);
  EXPECT_GT(accepted, 30u);  // the test must exercise the decimation of odd meshes, not only throws
  EXPECT_GT(rejected, 10u);
}

}  // namespace
}  // namespace thicket::meshlod

namespace thicket::meshlod {
namespace {

TEST(RepairMesh, ReorientsFacesWoundAgainstTheirNeighbours) {
  // A sphere with every third face flipped (like CGAL's cube-shuffled.off): OpenMesh would refuse
  // a third of the faces; reorientation restores the whole closed surface, outward as most of its
  // faces were.
  const Mesh sphere = test_meshes::uv_sphere(1.0, 20, 40);
  Mesh shuffled = sphere;
  for (size_t f = 0; f < shuffled.face_count(); f += 3)
    std::swap(shuffled.indices[3 * f + 1], shuffled.indices[3 * f + 2]);
  ASSERT_FALSE(check_mesh(shuffled).manifold);
  const RepairedMesh r = repair_mesh(shuffled);
  EXPECT_EQ(r.report.reoriented_faces, (sphere.face_count() + 2) / 3);
  EXPECT_EQ(r.report.nonmanifold_faces, 0u);
  EXPECT_EQ(r.mesh.indices, sphere.indices);  // exactly the unshuffled sphere
  // Mostly flipped: the majority decides, so the whole sphere comes back inward-facing.
  Mesh inward = sphere;
  for (size_t f = 0; f < inward.face_count(); ++f)
    if (f % 3 != 0) std::swap(inward.indices[3 * f + 1], inward.indices[3 * f + 2]);
  const RepairedMesh r2 = repair_mesh(inward);
  EXPECT_EQ(r2.report.reoriented_faces, (sphere.face_count() + 2) / 3);
  EXPECT_TRUE(check_mesh(r2.mesh).manifold);
  for (size_t f = 0; f < sphere.face_count(); ++f) {
    // Every face is the inward (flipped) copy of the sphere's.
    const uint32_t* a = &sphere.indices[3 * f];
    const uint32_t* b = &r2.mesh.indices[3 * f];
    ASSERT_TRUE(b[0] == a[0] && b[1] == a[2] && b[2] == a[1]) << f;
  }
}

}  // namespace
}  // namespace thicket::meshlod
