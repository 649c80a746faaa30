#include "hybrid/assets/vertex_normals.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <stdexcept>

#include "hybrid/assets/classify.h"

namespace thicket::hybrid {
namespace {

// The cube [-1, 1]^3 with each face cut into n x n squares of two triangles, outward-facing,
// vertices shared between faces (welded on the integer lattice).
TriangleSoup grid_cube(int n) {
  TriangleSoup soup;
  std::map<std::array<int, 3>, uint32_t> index;
  auto vertex = [&](std::array<int, 3> l) {
    auto [it, inserted] = index.emplace(l, static_cast<uint32_t>(soup.vertex_count()));
    if (inserted) {
      for (int a = 0; a < 3; ++a) soup.positions.push_back(2.f * l[a] / n - 1.f);
    }
    return it->second;
  };
  for (int axis = 0; axis < 3; ++axis) {
    for (int side = 0; side < 2; ++side) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
          uint32_t q[4];
          const int corner[4][2] = {{i, j}, {i + 1, j}, {i + 1, j + 1}, {i, j + 1}};
          for (int k = 0; k < 4; ++k) {
            std::array<int, 3> l{};
            l[axis] = side * n;
            l[u] = corner[k][0];
            l[v] = corner[k][1];
            q[k] = vertex(l);
          }
          // (u, v, axis) is right-handed: counter-clockwise in (u, v) faces +axis.
          if (side == 1) {
            soup.indices.insert(soup.indices.end(), {q[0], q[1], q[2], q[0], q[2], q[3]});
          } else {
            soup.indices.insert(soup.indices.end(), {q[0], q[2], q[1], q[0], q[3], q[2]});
          }
        }
      }
    }
  }
  return soup;
}

std::array<float, 3> corner_normal(const TriangleSoup& s, size_t corner) {
  const float* n = &s.normals[3 * size_t{s.normal_indices[corner]}];
  return {n[0], n[1], n[2]};
}

// The face's outward axis: the coordinate its three corners share at +-1.
std::array<float, 3> face_axis(const TriangleSoup& s, size_t f) {
  std::array<float, 3> n{0, 0, 0};
  for (int a = 0; a < 3; ++a) {
    const float c0 = s.positions[3 * size_t{s.indices[3 * f]} + a];
    bool shared = std::fabs(c0) == 1.f;
    for (int k = 1; k < 3; ++k)
      shared = shared && s.positions[3 * size_t{s.indices[3 * f + k]} + a] == c0;
    if (shared) n[a] = c0;
  }
  return n;
}

// At the default 60 degrees every cube edge (90 degrees) is a crease: each corner's normal is its
// own face's, exactly (the faces of a fan are coplanar), and the edges stay hard.
TEST(VertexNormals, ACubesEdgesStayHard) {
  TriangleSoup cube = grid_cube(4);
  compute_vertex_normals(cube, 60.0);
  ASSERT_EQ(cube.normal_indices.size(), cube.indices.size());
  for (size_t f = 0; f < cube.face_count(); ++f) {
    const auto axis = face_axis(cube, f);
    for (int k = 0; k < 3; ++k) {
      const auto n = corner_normal(cube, 3 * f + k);
      for (int a = 0; a < 3; ++a) ASSERT_NEAR(n[a], axis[a], 1e-6f) << "face " << f;
    }
  }
  // A vertex on an edge has two normals, a cube corner three, a face-interior vertex one:
  // 6 faces * 5 * 5 corners of the grids, each grid vertex counted once per face it is on.
  EXPECT_EQ(cube.normals.size() / 3, 6u * 25u);
}

// Past the edges' 90 degrees nothing is split: a cube corner's normal is the diagonal. Area
// times angle weighs each face alike whichever way it is cut (at a corner, one triangle of area 2
// with angle pi/2, or two of area 2 with pi/4 each), so the diagonal is exact.
TEST(VertexNormals, WithoutCreasesACubeCornerPointsAlongTheDiagonal) {
  TriangleSoup cube = grid_cube(1);
  compute_vertex_normals(cube, 180.0);
  EXPECT_EQ(cube.normals.size() / 3, 8u);  // one per vertex
  const float d = 1.f / std::sqrt(3.f);
  for (size_t c = 0; c < cube.indices.size(); ++c) {
    const auto n = corner_normal(cube, c);
    const float* p = &cube.positions[3 * size_t{cube.indices[c]}];
    for (int a = 0; a < 3; ++a) ASSERT_NEAR(n[a], d * p[a], 1e-6f) << "corner " << c;
  }
}

// On a latitude-longitude sphere the computed normals are close to the exact ones (the position):
// the area-and-angle weights see the bands above and below a vertex at slightly different
// sizes, so the normal tilts by a fraction of a band's angle (15 degrees for 12 bands).
TEST(VertexNormals, ASphereGetsNearlyItsExactNormals) {
  TriangleSoup sphere;
  const int stacks = 12, sectors = 24;
  const double pi = 3.14159265358979323846;
  sphere.positions = {0, 1, 0, 0, -1, 0};
  for (int i = 1; i < stacks; ++i) {
    for (int j = 0; j < sectors; ++j) {
      const double t = pi * i / stacks, p = 2 * pi * j / sectors;
      sphere.positions.insert(sphere.positions.end(),
                              {float(std::sin(t) * std::cos(p)), float(std::cos(t)),
                               float(-std::sin(t) * std::sin(p))});
    }
  }
  auto ring = [&](int i, int j) { return uint32_t(2 + (i - 1) * sectors + j % sectors); };
  for (int j = 0; j < sectors; ++j) {
    sphere.indices.insert(sphere.indices.end(), {0u, ring(1, j), ring(1, j + 1)});
    sphere.indices.insert(sphere.indices.end(), {1u, ring(stacks - 1, j + 1), ring(stacks - 1, j)});
    for (int i = 1; i + 1 < stacks; ++i) {
      sphere.indices.insert(sphere.indices.end(), {ring(i, j), ring(i + 1, j), ring(i + 1, j + 1)});
      sphere.indices.insert(sphere.indices.end(), {ring(i, j), ring(i + 1, j + 1), ring(i, j + 1)});
    }
  }
  compute_vertex_normals(sphere, 60.0);
  EXPECT_EQ(sphere.normals.size(), sphere.positions.size());  // smooth: one normal per vertex
  double worst = 0;
  for (size_t c = 0; c < sphere.indices.size(); ++c) {
    const auto n = corner_normal(sphere, c);
    const float* p = &sphere.positions[3 * size_t{sphere.indices[c]}];
    const double cosine = n[0] * p[0] + n[1] * p[1] + n[2] * p[2];
    worst = std::max(worst, std::acos(std::min(1.0, cosine)) * 180 / pi);
  }
  std::printf("largest angle to the exact normal: %.3f degrees\n", worst);
  EXPECT_LT(worst, 1.5);  // a tenth of a band
}

TEST(VertexNormals, CreaseAngleOutOfRangeThrows) {
  TriangleSoup cube = grid_cube(1);
  EXPECT_THROW(compute_vertex_normals(cube, -1.0), std::invalid_argument);
  EXPECT_THROW(compute_vertex_normals(cube, 181.0), std::invalid_argument);
  EXPECT_THROW(compute_vertex_normals(cube, std::nan("")), std::invalid_argument);
}

// Through extract_element_detail the crease becomes a seam of vertex copies; on a finely cut cube
// those are few enough (< kMaxNormalSplitFraction) to keep the normals; on the 8-vertex cube
// every vertex is split and the normals are dropped: it renders flat, which is as hard.
TEST(VertexNormals, CreasesBecomeSeams) {
  TriangleSoup fine = grid_cube(32);
  compute_vertex_normals(fine, 60.0);
  const meshlod::Mesh mesh = extract_element_detail(fine, classify(fine));
  EXPECT_EQ(mesh.vertex_normals.size(), mesh.positions.size());
  // Each edge vertex is copied once per extra face: 12 edges * 31 inner vertices + 8 corners * 2.
  EXPECT_EQ(mesh.vertex_count(), fine.vertex_count() + 12u * 31u + 8u * 2u);
  TriangleSoup coarse = grid_cube(1);
  compute_vertex_normals(coarse, 60.0);
  EXPECT_TRUE(extract_element_detail(coarse, classify(coarse)).vertex_normals.empty());
}

// On an indexed mesh the seams are the creases: a finely cut cube's vertices, their normals
// scrambled, get their own face's normal back (a seam copy belongs to one face of the cube).
TEST(VertexNormals, RecomputedOnAMeshTheSeamsStayHard) {
  TriangleSoup soup = grid_cube(32);
  compute_vertex_normals(soup, 60.0);
  meshlod::Mesh mesh = extract_element_detail(soup, classify(soup));
  ASSERT_FALSE(mesh.vertex_normals.empty());
  std::fill(mesh.vertex_normals.begin(), mesh.vertex_normals.end(), 0.3f);
  recompute_vertex_normals(mesh);
  for (size_t c = 0; c < mesh.indices.size(); ++c) {
    const size_t f = c / 3;
    // The face's axis: the coordinate its corners share at +-1.
    std::array<float, 3> axis{0, 0, 0};
    for (int a = 0; a < 3; ++a) {
      const float c0 = mesh.positions[3 * size_t{mesh.indices[3 * f]} + a];
      bool shared = std::fabs(c0) == 1.f;
      for (int k = 1; k < 3; ++k)
        shared = shared && mesh.positions[3 * size_t{mesh.indices[3 * f + k]} + a] == c0;
      if (shared) axis[a] = c0;
    }
    const float* n = &mesh.vertex_normals[3 * size_t{mesh.indices[c]}];
    for (int a = 0; a < 3; ++a) ASSERT_NEAR(n[a], axis[a], 1e-6f) << "corner " << c;
  }
  meshlod::Mesh bare = mesh;
  bare.vertex_normals.clear();
  EXPECT_THROW(recompute_vertex_normals(bare), std::invalid_argument);
}

}  // namespace
}  // namespace thicket::hybrid
