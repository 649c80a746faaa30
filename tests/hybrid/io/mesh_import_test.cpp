#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>

#include "hybrid/assets/classify.h"
#include "hybrid/input_error.h"
#include "hybrid/io/mesh_import.h"
#include "hybrid/io/weld.h"

namespace thicket::hybrid {
namespace {

// Per test, so that tests CTest runs in parallel never share a file.
std::string temp(const std::string& name) {
  return testing::TempDir() + "/import_" +
         ::testing::UnitTest::GetInstance()->current_test_info()->name() + "_" + name;
}

std::string error_of(const std::string& path) {
  try {
    load_mesh(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// A unit cube as binary STL: 12 triangles, each with its own three corners (36 vertices).
void write_cube_stl(const std::string& path) {
  const float v[8][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0},
                         {0, 0, 1}, {1, 0, 1}, {0, 1, 1}, {1, 1, 1}};
  const int f[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                        {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  std::ofstream out(path, std::ios::binary);
  char header[80] = "binary cube";
  out.write(header, 80);
  const uint32_t count = 12;
  out.write(reinterpret_cast<const char*>(&count), 4);
  for (const auto& t : f) {
    const float normal[3] = {0, 0, 0};
    out.write(reinterpret_cast<const char*>(normal), 12);
    for (int k = 0; k < 3; ++k) out.write(reinterpret_cast<const char*>(v[t[k]]), 12);
    const uint16_t attributes = 0;
    out.write(reinterpret_cast<const char*>(&attributes), 2);
  }
}

TEST(MeshImport, StlCornersAreWeldedIntoOneComponent) {
  write_cube_stl(temp("cube.stl"));
  const TriangleSoup soup = load_mesh(temp("cube.stl"));
  EXPECT_EQ(soup.face_count(), 12u);
  EXPECT_EQ(soup.vertex_count(), 8u);  // 36 corners, 8 distinct points
  EXPECT_EQ(classify(soup).components.size(), 1u);
}

TEST(MeshImport, PlyWithFaceColours) {
  std::ofstream(temp("quad.ply")) << "ply\nformat ascii 1.0\nelement vertex 4\n"
                                     "property float x\nproperty float y\nproperty float z\n"
                                     "element face 1\nproperty list uchar int vertex_indices\n"
                                     "property uchar red\nproperty uchar green\nproperty uchar blue\n"
                                     "end_header\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3 255 0 51\n";
  const TriangleSoup soup = load_mesh(temp("quad.ply"));
  EXPECT_EQ(soup.face_count(), 2u);  // the quad, triangulated
  ASSERT_EQ(soup.face_colors.size(), 6u);
  // uchar colours are sRGB-encoded: 51/255 = 0.2 decodes to ((0.2 + 0.055) / 1.055)^2.4.
  const float blue = static_cast<float>(std::pow((0.2 + 0.055) / 1.055, 2.4));
  EXPECT_FLOAT_EQ(soup.face_colors[0], 1.0f);
  EXPECT_FLOAT_EQ(soup.face_colors[2], blue);
  EXPECT_FLOAT_EQ(soup.face_colors[5], blue);
}

TEST(MeshImport, PlyErrors) {
  std::ofstream(temp("huge.ply")) << "ply\nformat ascii 1.0\nelement vertex 999999999\n"
                                     "property float x\nproperty float y\nproperty float z\n"
                                     "end_header\n0 0 0\n";
  EXPECT_EQ(error_of(temp("huge.ply")),
            temp("huge.ply") + ":3: element 'vertex' count 999999999 does not fit in a file of 114 bytes");
  std::ofstream(temp("noheader.ply")) << "ply\nformat ascii 1.0\nelement vertex 1\n";
  EXPECT_EQ(error_of(temp("noheader.ply")), temp("noheader.ply") + ": PLY header has no end_header");
  std::ofstream(temp("notply.ply")) << "hello\n";
  EXPECT_EQ(error_of(temp("notply.ply")), temp("notply.ply") + ":1: not a PLY file (expected 'ply')");
  std::ofstream(temp("bad.stl")) << "solid x\n  facet normal 0 0 1\n   outer loop\n  vertex 0 0\n";
  EXPECT_NE(error_of(temp("bad.stl")).find("malformed or truncated STL"), std::string::npos);
}

TEST(Weld, MergesWithinTheRelativeToleranceOnly) {
  // Two triangles meant to share the edge (1,0,0)-(0,1,0); the second's copy of it is off by d.
  auto make = [](float d) {
    TriangleSoup soup;
    soup.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0,  //
                      1 + d, 0, 0, 1, 1, 0, 0, 1 + d, 0};
    soup.indices = {0, 1, 2, 3, 4, 5};
    return soup;
  };
  TriangleSoup close = make(1e-7f);  // 1e-7 of a diagonal of 1.4: within 1e-6
  EXPECT_EQ(weld_vertices(close), 2u);
  EXPECT_EQ(close.vertex_count(), 4u);
  EXPECT_EQ(classify(close).components.size(), 1u);
  TriangleSoup apart = make(1e-3f);  // far beyond the tolerance: stays two pieces
  EXPECT_EQ(weld_vertices(apart), 0u);
  EXPECT_EQ(classify(apart).components.size(), 2u);
}

TEST(Weld, DropsUnusedVerticesAndKeepsFaceOrder) {
  TriangleSoup soup;
  soup.positions = {5, 5, 5, 0, 0, 0, 1, 0, 0, 0, 1, 0};  // vertex 0 is used by no face
  soup.indices = {1, 2, 3};
  EXPECT_EQ(weld_vertices(soup), 1u);
  EXPECT_EQ(soup.indices, (std::vector<uint32_t>{0, 1, 2}));
  EXPECT_FLOAT_EQ(soup.positions[3], 1.0f);
}

}  // namespace
}  // namespace thicket::hybrid
