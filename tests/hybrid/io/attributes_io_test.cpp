// Normals and texture coordinates from OBJ and PLY files into the element-detail mesh (welded for
// classification, split again at UV seams), and out again through the PLY and OBJ writers and
// `thicket simplify`.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "hybrid/assets/classify.h"
#include "hybrid/input_error.h"
#include "hybrid/io/mesh_export.h"
#include "hybrid/io/mesh_import.h"
#include "hybrid/frame/prepared_object.h"
#include "hybrid/frame/simplify_object.h"
#include "../run_thicket.h"

namespace thicket::hybrid {
namespace {

std::string temp(const std::string& name) {
  return testing::TempDir() + "/attributes_io_" +
         ::testing::UnitTest::GetInstance()->current_test_info()->name() + "_" + name;
}

std::string read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// An n x n grid of quads in the plane y = 0 as OBJ, x and z in [0, n]: one vt per vertex,
// u = x / n, v = z / n, and one vn (0, 1, 0) shared by every corner ("f v/vt/vn").
void write_textured_grid(const std::string& path, int n) {
  std::ofstream obj(path);
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) obj << "v " << i << " 0 " << j << "\n";
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) obj << "vt " << double(i) / n << " " << double(j) / n << "\n";
  obj << "vn 0 1 0\n";
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i + 1, b = a + 1, c = a + n + 2, d = a + n + 1;
      obj << "f " << a << "/" << a << "/1 " << d << "/" << d << "/1 " << c << "/" << c << "/1 " << b
          << "/" << b << "/1\n";
    }
}

meshlod::Mesh element_detail(const TriangleSoup& soup, std::vector<std::string>* notes = nullptr) {
  return extract_element_detail(soup, classify(soup), notes);
}

TEST(AttributesImport, ObjNormalsAndTexcoordsReachTheMesh) {
  write_textured_grid(temp("grid.obj"), 4);
  const TriangleSoup soup = load_mesh(temp("grid.obj"));
  EXPECT_EQ(soup.face_count(), 32u);
  EXPECT_EQ(soup.texcoord_indices.size(), 3 * soup.face_count());
  EXPECT_EQ(soup.normal_indices.size(), 3 * soup.face_count());
  std::vector<std::string> notes;
  const meshlod::Mesh m = element_detail(soup, &notes);
  EXPECT_EQ(m.vertex_count(), 25u);  // no seam: one vertex per position
  ASSERT_EQ(m.texcoords.size(), 2 * m.vertex_count());
  ASSERT_EQ(m.vertex_normals.size(), 3 * m.vertex_count());
  for (size_t v = 0; v < m.vertex_count(); ++v) {
    EXPECT_FLOAT_EQ(m.texcoords[2 * v], m.positions[3 * v] / 4) << v;
    EXPECT_FLOAT_EQ(m.texcoords[2 * v + 1], m.positions[3 * v + 2] / 4) << v;
    EXPECT_EQ(m.vertex_normals[3 * v + 1], 1.0f) << v;
  }
  EXPECT_TRUE(notes.empty());
}

//   2 --- 3 --- 6     Two quads sharing the edge 4-3 (OBJ's 1-based vertices), whose corners
//   |  A  |  B  |     have u = 1 on A's side and u = 0 on B's: a UV seam. One position each,
//   1 --- 4 --- 5     they are one component; in the mesh the seam's two vertices are doubled.
TEST(AttributesImport, AUvSeamIsOneComponentAndTwoVerticesPerSeamPoint) {
  std::ofstream(temp("seam.obj")) << "v 0 0 0\nv 0 1 0\nv 1 1 0\nv 1 0 0\nv 2 0 0\nv 2 1 0\n"
                                     "vt 0 0\nvt 0 1\nvt 1 1\nvt 1 0\nvt 0 1\nvt 0 0\nvt 1 0\n"
                                     "vt 1 1\n"
                                     "f 1/1 4/4 3/3 2/2\nf 4/6 5/7 6/8 3/5\n";
  const TriangleSoup soup = load_mesh(temp("seam.obj"));
  EXPECT_TRUE(soup.normal_indices.empty());
  const Classification c = classify(soup);
  EXPECT_EQ(c.components.size(), 1u);
  std::vector<std::string> notes;
  const meshlod::Mesh m = extract_element_detail(soup, c, &notes);
  EXPECT_EQ(m.vertex_count(), 8u);
  EXPECT_TRUE(m.vertex_normals.empty());
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_EQ(notes[0], "2 vertex copies along UV seams (kept in place when decimating)");
}

TEST(AttributesImport, FacetedNormalsAreDroppedAndPartialOnesIgnored) {
  // The 4 x 4 grid with one vn per face: every inner vertex has several normals.
  std::ofstream obj(temp("faceted.obj"));
  for (int j = 0; j <= 4; ++j)
    for (int i = 0; i <= 4; ++i) obj << "v " << i << " 0 " << j << "\n";
  for (int f = 0; f < 16; ++f) obj << "vn " << 0.01 * f << " 1 0\n";
  for (int j = 0, f = 1; j < 4; ++j)
    for (int i = 0; i < 4; ++i, ++f) {
      const int a = j * 5 + i + 1;
      obj << "f " << a << "//" << f << " " << a + 5 << "//" << f << " " << a + 6 << "//" << f << " "
          << a + 1 << "//" << f << "\n";
    }
  obj.close();
  std::vector<std::string> notes;
  const meshlod::Mesh m = element_detail(load_mesh(temp("faceted.obj")), &notes);
  EXPECT_TRUE(m.vertex_normals.empty());
  EXPECT_EQ(m.vertex_count(), 25u);
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_NE(notes[0].find("normals dropped: 21 of 25 vertices"), std::string::npos) << notes[0];

  // Normals on one face only: not a per-vertex attribute of the mesh.
  std::ofstream(temp("partial.obj")) << "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 1\n"
                                        "f 1//1 2//1 3//1\nf 1 3 4\n";
  const TriangleSoup partial = load_mesh(temp("partial.obj"));
  EXPECT_TRUE(partial.normal_indices.empty());
  EXPECT_TRUE(partial.normals.empty());
}

TEST(AttributesImport, PlyNormalsAndTexcoordsUnderEitherName) {
  for (const char* uv : {"s t", "u v", "texture_u texture_v"}) {
    std::istringstream names(uv);
    std::string u, v;
    names >> u >> v;
    for (const char* type : {"float", "double"}) {
      const std::string path = temp(u + "_" + type + ".ply");
      std::ofstream(path) << "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\n"
                             "property float y\nproperty float z\nproperty "
                          << type << " nx\nproperty " << type << " ny\nproperty " << type
                          << " nz\nproperty " << type << " " << u << "\nproperty " << type << " "
                          << v
                          << "\nelement face 1\nproperty list uchar int vertex_indices\n"
                             "end_header\n0 0 0 0 0 1 0 0\n1 0 0 0 0 1 0.5 0\n1 1 0 0 0 1 0.5 "
                             "0.25\n0 1 0 0 0 1 0 0.25\n4 0 1 2 3\n";
      const TriangleSoup soup = load_mesh(path);
      ASSERT_EQ(soup.face_count(), 2u) << path;
      ASSERT_EQ(soup.texcoord_indices.size(), 6u) << path;
      ASSERT_EQ(soup.normal_indices.size(), 6u) << path;
      const meshlod::Mesh m = element_detail(soup);
      ASSERT_EQ(m.texcoords.size(), 8u) << path;
      for (size_t k = 0; k < 4; ++k) {
        EXPECT_FLOAT_EQ(m.texcoords[2 * k], 0.5f * m.positions[3 * k]) << path;
        EXPECT_FLOAT_EQ(m.texcoords[2 * k + 1], 0.25f * m.positions[3 * k + 1]) << path;
        EXPECT_EQ(m.vertex_normals[3 * k + 2], 1.0f) << path;
      }
    }
  }
  // A non-finite normal is the file's fault (binary: ASCII PLY cannot spell NaN).
  {
    std::ofstream out(temp("nan.ply"), std::ios::binary);
    out << "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
           "property float y\nproperty float z\nproperty float nx\nproperty float ny\n"
           "property float nz\nelement face 1\nproperty list uchar int vertex_indices\n"
           "end_header\n";
    const float vertices[3][6] = {{0, 0, 0, 0, 0, 1}, {1, 0, 0, 0, NAN, 1}, {0, 1, 0, 0, 0, 1}};
    out.write(reinterpret_cast<const char*>(vertices), sizeof vertices);
    const unsigned char count = 3;
    const int32_t face[3] = {0, 1, 2};
    out.write(reinterpret_cast<const char*>(&count), 1);
    out.write(reinterpret_cast<const char*>(face), sizeof face);
  }
  try {
    load_mesh(temp("nan.ply"));
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("normal 2 has a non-finite value"), std::string::npos)
        << e.what();
  }
}

SimplifiedPart textured_part() {
  SimplifiedPart p;  // element detail
  p.positions = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
  p.indices = {0, 1, 2, 0, 2, 3};
  p.vertex_normals = {0, 0, 1, 0, 0.6f, 0.8f, 0, 0, 1, 0.6f, 0, 0.8f};
  p.texcoords = {0, 0, 0.5f, 0, 0.5f, 0.5f, 0, 0.5f};
  return p;
}

// Written, then read back by load_mesh: the same normal and uv at every corner.
void expect_round_trip(const std::string& path, const SimplifiedPart& p) {
  const TriangleSoup soup = load_mesh(path);
  ASSERT_EQ(soup.face_count(), 2u) << path;
  ASSERT_EQ(soup.normal_indices.size(), 6u) << path;
  ASSERT_EQ(soup.texcoord_indices.size(), 6u) << path;
  for (size_t c = 0; c < 6; ++c) {
    const uint32_t v = p.indices[c];
    for (int a = 0; a < 3; ++a) {
      EXPECT_EQ(soup.positions[3 * soup.indices[c] + a], p.positions[3 * v + a]) << path;
      EXPECT_FLOAT_EQ(soup.normals[3 * soup.normal_indices[c] + a], p.vertex_normals[3 * v + a])
          << path;
    }
    for (int a = 0; a < 2; ++a) {
      EXPECT_FLOAT_EQ(soup.texcoords[2 * soup.texcoord_indices[c] + a], p.texcoords[2 * v + a])
          << path;
    }
  }
}

TEST(AttributesExport, PlyAndObjWriteThemAndReadBack) {
  const SimplifiedPart p = textured_part();
  write_parts(temp("out.ply"), {&p});
  write_parts(temp("out.obj"), {&p});
  const std::string ply = read(temp("out.ply"));
  EXPECT_NE(ply.find("property float nx\nproperty float ny\nproperty float nz\n"
                     "property float s\nproperty float t\n"),
            std::string::npos);
  const std::string obj = read(temp("out.obj"));
  EXPECT_NE(obj.find("vt 0.5 0.5\n"), std::string::npos) << obj;
  EXPECT_NE(obj.find("vn 0.600000024 0 0.800000012\n"), std::string::npos) << obj;
  EXPECT_NE(obj.find("f 1/1/1 2/2/2 3/3/3\n"), std::string::npos) << obj;
  expect_round_trip(temp("out.ply"), p);
  expect_round_trip(temp("out.obj"), p);

  // With a part that has neither (an aggregate): PLY leaves both out, OBJ indexes them only on
  // the faces of the part that has them.
  SimplifiedPart bare = textured_part();
  bare.vertex_normals.clear();
  bare.texcoords.clear();
  write_parts(temp("mixed.ply"), {&p, &bare});
  write_parts(temp("mixed.obj"), {&bare, &p});
  EXPECT_EQ(read(temp("mixed.ply")).find("property float nx"), std::string::npos);
  const std::string mixed = read(temp("mixed.obj"));
  EXPECT_NE(mixed.find("f 1 2 3\n"), std::string::npos) << mixed;
  EXPECT_NE(mixed.find("f 5/1/1 6/2/2 7/3/3\n"), std::string::npos) << mixed;
  // COFF has no place for them: left out, and said.
  const std::vector<std::string> dropped = write_parts(temp("out.off"), {&p});
  EXPECT_EQ(read(temp("out.off")).rfind("COFF\n4 2 0\n", 0), 0u);
  ASSERT_EQ(dropped.size(), 2u);
  EXPECT_NE(dropped[1].find("texture coordinates not written"), std::string::npos);
}

// thicket simplify on a textured OBJ grid: the output OBJ has vt and vn, and since the grid is
// flat every decimated vertex lies on the input plane, where u = x / 20 and v = z / 20 exactly;
// the kept uvs match to float rounding (an uninterpolated uv would be off by up to an edge).
TEST(AttributesCli, SimplifyKeepsTexcoordsOnAFunctionOfPosition) {
  write_textured_grid(temp("grid.obj"), 20);
  const test::Outcome r =
      test::run_thicket("simplify " + temp("grid.obj") + " -o " + temp("out.obj") + " --faces 80");
  ASSERT_EQ(r.code, 0) << r.output;
  const TriangleSoup out = load_mesh(temp("out.obj"));
  EXPECT_LE(out.face_count(), 80u);
  EXPECT_GE(out.face_count(), 40u);
  ASSERT_EQ(out.texcoord_indices.size(), 3 * out.face_count());
  ASSERT_EQ(out.normal_indices.size(), 3 * out.face_count());
  double worst = 0;
  for (size_t c = 0; c < out.indices.size(); ++c) {
    const float* p = &out.positions[3 * out.indices[c]];
    const float* uv = &out.texcoords[2 * out.texcoord_indices[c]];
    worst = std::max({worst, std::fabs(uv[0] - p[0] / 20.0), std::fabs(uv[1] - p[2] / 20.0)});
    EXPECT_FLOAT_EQ(out.normals[3 * out.normal_indices[c] + 1], 1.0f);
  }
  EXPECT_LT(worst, 1e-5);  // 9 significant digits written; interpolation in double
  // The same through a PLY.
  ASSERT_EQ(
      test::run_thicket("simplify " + temp("grid.obj") + " -o " + temp("out.ply") + " --faces 80")
          .code,
      0);
  const TriangleSoup ply = load_mesh(temp("out.ply"));
  ASSERT_EQ(ply.texcoord_indices.size(), 3 * ply.face_count());
  ASSERT_EQ(ply.normal_indices.size(), 3 * ply.face_count());
}

// A latitude-longitude sphere of radius 1 as OBJ: `rings` x `segments` quads, one position per
// point (the poles one each) but uvs on the (rings + 1) x (segments + 1) grid, so the meridian
// u = 0 / 1 and the pole rows are UV seams.
void write_seamed_sphere(const std::string& path, int rings, int segments) {
  std::ofstream obj(path);
  const double pi = std::acos(-1.0);
  obj << "v 0 1 0\n";  // 1: north pole
  for (int j = 1; j < rings; ++j) {
    for (int i = 0; i < segments; ++i) {
      const double theta = pi * j / rings, phi = 2 * pi * i / segments;
      obj << "v " << std::sin(theta) * std::cos(phi) << " " << std::cos(theta) << " "
          << std::sin(theta) * std::sin(phi) << "\n";
    }
  }
  obj << "v 0 -1 0\n";  // last: south pole
  const int south = 2 + (rings - 1) * segments;
  const auto position = [&](int j, int i) {
    if (j == 0) return 1;
    if (j == rings) return south;
    return 2 + (j - 1) * segments + i % segments;
  };
  for (int j = 0; j <= rings; ++j) {
    for (int i = 0; i <= segments; ++i) obj << "vt " << double(i) / segments << " " << 1.0 - double(j) / rings << "\n";
  }
  const auto uv = [&](int j, int i) { return 1 + j * (segments + 1) + i; };
  for (int j = 0; j < rings; ++j) {
    for (int i = 0; i < segments; ++i) {
      const int corners[4][2] = {{j, i}, {j + 1, i}, {j + 1, i + 1}, {j, i + 1}};
      // A pole quad is the triangle without its repeated pole corner.
      obj << "f";
      for (int k = 0; k < 4; ++k) {
        const auto [a, b] = std::pair{corners[k][0], corners[k][1]};
        if ((a == 0 && k == 3) || (a == rings && k == 2)) continue;
        obj << " " << position(a, b) << "/" << uv(a, b);
      }
      obj << "\n";
    }
  }
}

// Rendering needs no uvs: prepared for it, the sphere's seams weld and it decimates to its
// screen budget; prepared with them (for export), the locked seams stop it far above.
TEST(AttributesRender, PreparedWithoutUvsASeamedMeshDecimatesToItsBudget) {
  const std::string path = temp("sphere.obj");
  write_seamed_sphere(path, 30, 60);
  SceneDescription scene;
  scene.source = "<test>";
  ObjectDescription d;
  d.name = "sphere";
  d.source = MeshSource{path};
  scene.objects = {d};
  // Far enough that the budget (faces_per_pixel x projected pixels) is about 100 faces, well
  // under the 844 faces the seams hold at the coarsest level (bench/meshlod.md).
  scene.camera.width = 200;
  scene.camera.height = 200;
  scene.camera.eye = {0.f, 0.f, 50.f};
  scene.camera.look_at = {0.f, 0.f, 0.f};
  PrepareOptions render;
  render.texcoords = false;
  render.cache_folder.clear();  // the test's levels are recorded, not read from a cache
  PrepareOptions keep_uvs;
  keep_uvs.cache_folder.clear();
  std::vector<PreparedObject> textured = prepare_scene(scene, keep_uvs);
  std::vector<PreparedObject> untextured = prepare_scene(scene, render);
  ASSERT_FALSE(textured[0].mesh.texcoords.empty());
  EXPECT_TRUE(untextured[0].mesh.texcoords.empty());
  EXPECT_EQ(untextured[0].mesh.vertex_count(), 2u + 29u * 60u);  // one vertex per point
  EXPECT_GT(textured[0].mesh.vertex_count(), untextured[0].mesh.vertex_count());  // seams split

  const SimplifiedObject a = simplify_object(untextured[0], scene.camera, scene.simplification, 1);
  const SimplifiedObject b = simplify_object(textured[0], scene.camera, scene.simplification, 1);
  ASSERT_TRUE(a.plan.mesh && b.plan.mesh);
  const size_t budget = a.plan.mesh->face_budget;
  ASSERT_GT(budget, 20u);
  ASSERT_LT(budget, 400u);
  // The level extracted is the progressive mesh's first at or under the budget.
  EXPECT_LE(a.plan.mesh->faces_rendered, budget);
  EXPECT_GT(a.plan.mesh->faces_rendered, budget / 2);
  EXPECT_GT(b.plan.mesh->faces_rendered, 2 * budget);  // what the uvs cost: why render drops them
}

}  // namespace
}  // namespace thicket::hybrid
