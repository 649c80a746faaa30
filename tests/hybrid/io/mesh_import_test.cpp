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

// Texture coordinates under an ST header without C: CGAL's scanner finds them from indices it
// sets only for C headers, so thicket reads such a file as STCOFF. Each vertex's (s, t) must be
// the one written on its line, with and without normals before them.
TEST(MeshImport, OffTextureCoordinatesWithoutColoursAreReadAsWritten) {
  for (const std::string header : {"STOFF", "STNOFF"}) {
    const bool normals = header == "STNOFF";
    std::ofstream out(temp(header + ".off"));
    out << header << "\n3 1 0\n";
    const float st[3][2] = {{0.25f, 0.5f}, {0.75f, 0.125f}, {0.0625f, 1.0f}};
    const float xyz[3][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    for (int v = 0; v < 3; ++v) {
      out << xyz[v][0] << " " << xyz[v][1] << " " << xyz[v][2];
      if (normals) out << " 0 0 1";
      out << " " << st[v][0] << " " << st[v][1] << "\n";
    }
    out << "3 0 1 2\n";
    out.close();
    const TriangleSoup soup = load_mesh(temp(header + ".off"));
    ASSERT_EQ(soup.face_count(), 1u) << header;
    ASSERT_EQ(soup.texcoord_indices.size(), 3u) << header;
    EXPECT_TRUE(soup.face_colors.empty() && soup.vertex_colors.empty()) << header;
    for (int c = 0; c < 3; ++c) {
      const uint32_t t = soup.texcoord_indices[c];
      const uint32_t p = soup.indices[c];
      // The corner's uv belongs to the corner's point (welding may reorder vertices).
      int v = 0;
      while (v < 3 && !(soup.positions[3 * p] == xyz[v][0] && soup.positions[3 * p + 1] == xyz[v][1])) ++v;
      ASSERT_LT(v, 3) << header;
      EXPECT_FLOAT_EQ(soup.texcoords[2 * t], st[v][0]) << header << " corner " << c;
      EXPECT_FLOAT_EQ(soup.texcoords[2 * t + 1], st[v][1]) << header << " corner " << c;
    }
  }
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
