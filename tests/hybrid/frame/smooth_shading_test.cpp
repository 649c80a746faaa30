// Smooth shading end to end: a coarse sphere from an OBJ file (with its exact normals, or with
// normals computed at import) against a fine one, a cube's hard edges, flat on request, and the
// scene keys.
//
// The spheres: latitude-longitude spheres of radius 1 with `stacks` bands and 2 * stacks
// sectors, 2 * sectors * (stacks - 1) triangles: 12 stacks give 528 triangles, 200 give 159,200.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "hybrid/frame/pipeline.h"
#include "hybrid/frame/prepared_object.h"
#include "hybrid/frame/scene_json.h"
#include "hybrid/frame/simplify_object.h"
#include "hybrid/input_error.h"

namespace thicket::hybrid {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct TempFolder {
  std::filesystem::path path;
  TempFolder() {
    std::string pattern = testing::TempDir() + "/smooth_shading_XXXXXX";
    path = mkdtemp(pattern.data());
  }
  ~TempFolder() { std::filesystem::remove_all(path); }
};

// The sphere as OBJ: poles, then rings from the north; `vn` (the exact normal, the position
// itself) on every corner when `normals`.
void write_sphere(const std::filesystem::path& path, int stacks, bool normals) {
  std::ofstream out(path);
  const int sectors = 2 * stacks;
  out.precision(9);
  auto vertex = [&](double x, double y, double z) {
    out << "v " << x << " " << y << " " << z << "\n";
    if (normals) out << "vn " << x << " " << y << " " << z << "\n";
  };
  vertex(0, 1, 0);
  vertex(0, -1, 0);
  for (int i = 1; i < stacks; ++i) {
    const double theta = kPi * i / stacks;
    for (int j = 0; j < sectors; ++j) {
      const double phi = 2 * kPi * j / sectors;
      vertex(std::sin(theta) * std::cos(phi), std::cos(theta), -std::sin(theta) * std::sin(phi));
    }
  }
  // OBJ indices from 1; vertex k's normal is normal k.
  auto ring = [&](int i, int j) { return 3 + (i - 1) * sectors + (j % sectors); };
  auto face = [&](int a, int b, int c) {
    if (normals) {
      out << "f " << a << "//" << a << " " << b << "//" << b << " " << c << "//" << c << "\n";
    } else {
      out << "f " << a << " " << b << " " << c << "\n";
    }
  };
  for (int j = 0; j < sectors; ++j) {
    face(1, ring(1, j), ring(1, j + 1));
    face(2, ring(stacks - 1, j + 1), ring(stacks - 1, j));
    for (int i = 1; i + 1 < stacks; ++i) {
      face(ring(i, j), ring(i + 1, j), ring(i + 1, j + 1));
      face(ring(i, j), ring(i + 1, j + 1), ring(i, j + 1));
    }
  }
}

// One object, the mesh at `path`, seen from 3.2 units with a sun from the side so that the
// terminator crosses the view; shadows and one sky ray per sample, as scenes have by default.
SceneDescription sphere_scene(const std::filesystem::path& path, const std::string& extra = "") {
  const std::string text = R"({"camera": {"eye": [0, 0, 3.2], "look_at": [0, 0, 0], "fov": 45},
    "render": {"width": 96, "height": 96, "spp": 16},
    "lights": {"sun": {"direction": [1, 0.4, 0.35], "irradiance": [3, 3, 3]},
               "sky": {"radiance": [0.25, 0.25, 0.25]}},
    "objects": [{"mesh": ")" +
                           path.string() + R"(", "color": [0.7, 0.7, 0.7])" + extra + "}]}";
  return parse_scene(nlohmann::json::parse(text), "sphere.json", ".");
}

render::Image render_scene(const SceneDescription& scene, uint64_t seed = 0, int threads = 0) {
  SceneDescription s = scene;
  s.render.seed = seed;
  s.render.threads = threads;
  s.render.progress = false;
  std::vector<PreparedObject> objects = prepare_scene(s);
  return render_frame(objects, s, false).image;
}

double luminance(const render::Image& im, size_t p) {
  return 0.2126 * im.rgb[3 * p] + 0.7152 * im.rgb[3 * p + 1] + 0.0722 * im.rgb[3 * p + 2];
}

// RMSE of luminance over the interior: pixels fully covered in both images, with every pixel
// within 2 of them covered too (the coarse sphere's polygonal outline lies up to half a pixel
// inside the fine one's; the comparison is of shading, not of silhouettes).
double interior_rmse(const render::Image& a, const render::Image& b) {
  const int w = a.width, h = a.height, margin = 2;
  double sum = 0;
  size_t n = 0;
  for (int y = margin; y < h - margin; ++y) {
    for (int x = margin; x < w - margin; ++x) {
      bool inside = true;
      for (int dy = -margin; dy <= margin && inside; ++dy) {
        for (int dx = -margin; dx <= margin && inside; ++dx) {
          const size_t q = static_cast<size_t>(y + dy) * w + (x + dx);
          inside = a.alpha[q] == 1.f && b.alpha[q] == 1.f;
        }
      }
      if (!inside) continue;
      const size_t p = static_cast<size_t>(y) * w + x;
      const double d = luminance(a, p) - luminance(b, p);
      sum += d * d;
      ++n;
    }
  }
  EXPECT_GT(n, 2000u) << "the sphere covers ~4,500 pixels";
  return n ? std::sqrt(sum / n) : 0.0;
}

class SmoothSphere : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    folder_ = new TempFolder;
    write_sphere(folder_->path / "fine.obj", 200, true);
    write_sphere(folder_->path / "coarse.obj", 12, true);
    write_sphere(folder_->path / "coarse-no-normals.obj", 12, false);
    reference_ = new render::Image(render_scene(sphere_scene(folder_->path / "fine.obj")));
  }
  static void TearDownTestSuite() {
    delete reference_;
    delete folder_;
  }
  static std::filesystem::path file(const char* name) { return folder_->path / name; }
  static TempFolder* folder_;
  static render::Image* reference_;
};
TempFolder* SmoothSphere::folder_ = nullptr;
render::Image* SmoothSphere::reference_ = nullptr;

// The renderer's own noise (another sampling seed of the fine sphere) is what any comparison
// includes; the coarse sphere's error is measured against the same reference.
TEST_F(SmoothSphere, CoarseSphereWithItsNormalsLooksLikeTheFineOne) {
  const double noise = interior_rmse(*reference_, render_scene(sphere_scene(file("fine.obj")), 1));
  const double smooth = interior_rmse(*reference_, render_scene(sphere_scene(file("coarse.obj"))));
  const double flat = interior_rmse(
      *reference_, render_scene(sphere_scene(file("coarse.obj"), R"(, "smooth": false)")));
  std::printf(
      "interior luminance RMSE vs the 159,200-triangle sphere: noise %.4f, 528 smooth "
      "(OBJ normals) %.4f, 528 flat %.4f\n",
      noise, smooth, flat);
  // The acceptance bound: a third of the flat render's error in the first measurement (0.034).
  EXPECT_LT(smooth, 0.012);
  // Flat shading shows every face: were the normals not interpolated, this fails.
  EXPECT_GT(flat, 2 * smooth);
}

TEST_F(SmoothSphere, ComputedNormalsLookLikeTheFileOnes) {
  const double computed =
      interior_rmse(*reference_, render_scene(sphere_scene(file("coarse-no-normals.obj"))));
  std::printf("interior luminance RMSE, 528 triangles with computed normals: %.4f\n", computed);
  EXPECT_LT(computed, 0.015);  // the acceptance bound for normals computed at import
}

// The cube [-1, 1]^3, each face cut into n x n squares (two triangles each), no normals.
void write_grid_cube(const std::filesystem::path& path, int n) {
  std::ofstream out(path);
  int count = 0;
  for (int axis = 0; axis < 3; ++axis) {
    for (int side = 0; side < 2; ++side) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      for (int i = 0; i <= n; ++i) {
        for (int j = 0; j <= n; ++j) {
          double p[3];
          p[axis] = side ? 1 : -1;
          p[u] = 2.0 * i / n - 1;
          p[v] = 2.0 * j / n - 1;
          out << "v " << p[0] << " " << p[1] << " " << p[2] << "\n";
        }
      }
      auto at = [&](int i, int j) { return count + i * (n + 1) + j + 1; };
      for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
          const int a = at(i, j), b = at(i + 1, j), c = at(i + 1, j + 1), d = at(i, j + 1);
          if (side) {
            out << "f " << a << " " << b << " " << c << "\nf " << a << " " << c << " " << d << "\n";
          } else {
            out << "f " << a << " " << c << " " << b << "\nf " << a << " " << d << " " << c << "\n";
          }
        }
      }
      count += (n + 1) * (n + 1);
    }
  }
}

SceneDescription cube_scene(const std::filesystem::path& path, const std::string& extra) {
  SceneDescription s = sphere_scene(path, extra);
  s.camera.eye = {2.6f, 2.1f, 3.2f};
  s.render.sky_samples = 0;  // no noise: every pixel is the shading formula of its samples
  return s;
}

float max_difference(const render::Image& a, const render::Image& b) {
  float d = 0.f;
  for (size_t i = 0; i < a.rgb.size(); ++i) d = std::max(d, std::fabs(a.rgb[i] - b.rgb[i]));
  return d;
}

// The cube's edges are 90 degrees, past the default crease angle: its computed normals are its
// faces' (welded grid vertices on an edge get one per face), so it renders as the flat cube. With
// a crease angle past 90 its edges are smoothed over, which the same comparison sees.
TEST_F(SmoothSphere, ACubeKeepsItsHardEdges) {
  write_grid_cube(file("cube.obj"), 32);
  const SceneDescription computed = cube_scene(file("cube.obj"), "");
  ASSERT_FALSE(prepare_scene(computed)[0].mesh.vertex_normals.empty())
      << "the crease seams are few enough (< 10 % of the vertices) to keep the normals";
  const render::Image flat = render_scene(cube_scene(file("cube.obj"), R"(, "smooth": false)"));
  // Each corner's normal is its face's up to float rounding (~1e-7): the same shading.
  EXPECT_LT(max_difference(render_scene(computed), flat), 1e-4f);
  const render::Image rounded =
      render_scene(cube_scene(file("cube.obj"), R"(, "crease_angle": 120)"));
  EXPECT_GT(max_difference(rounded, flat), 0.05f);
}

// "smooth": false renders what the renderer was given before smooth shading: the mesh without
// its normals (the file's normals still shape the import and decimation, as they always did).
TEST_F(SmoothSphere, FlatOnRequestIsTheRenderWithoutNormals) {
  const SceneDescription scene = sphere_scene(file("coarse.obj"), R"(, "smooth": false)");
  std::vector<PreparedObject> objects = prepare_scene(scene);
  ASSERT_FALSE(objects[0].mesh.vertex_normals.empty());
  render::Scene plain;
  render::TriangleMesh mesh;
  mesh.positions.reserve(objects[0].mesh.positions.size() + 1);
  mesh.positions = objects[0].mesh.positions;
  mesh.indices = objects[0].mesh.indices;
  mesh.color = objects[0].color;
  plain.meshes.push_back(mesh);
  render::RenderSettings settings = scene.render;
  settings.progress = false;
  const render::Image expected = render::render(plain, scene.camera, scene.lighting, settings);
  const render::Image flat = render_frame(objects, scene, false).image;
  EXPECT_EQ(flat.rgb, expected.rgb);
  EXPECT_EQ(flat.alpha, expected.alpha);
}

// A decimated level of a mesh whose normals were computed at import gets normals from its own
// surface (hybrid/assets/vertex_normals.h), not the input's carried along: with the input's
// normals replaced by garbage before decimation, the level's still point out of the sphere.
TEST_F(SmoothSphere, DecimatedLevelsOfComputedNormalsFollowTheirSurface) {
  write_sphere(file("medium.obj"), 40, false);  // 3,120 triangles
  SceneDescription scene = sphere_scene(file("medium.obj"));
  scene.camera.eye = {0.f, 0.f, 30.f};  // about 10 pixels wide: decimated to 64 faces
  std::vector<PreparedObject> objects = prepare_scene(scene);
  PreparedObject& o = objects[0];
  ASSERT_TRUE(o.normals_computed);
  o.progressive_cache_folder.clear();  // recorded from the mesh changed below, not cached
  for (size_t v = 0; v < o.mesh.vertex_count(); ++v) {
    o.mesh.vertex_normals[3 * v] = 1.f;  // all along +x
    o.mesh.vertex_normals[3 * v + 1] = o.mesh.vertex_normals[3 * v + 2] = 0.f;
  }
  const SimplifiedObject out = simplify_object(o, scene.camera, scene.simplification, 16);
  ASSERT_TRUE(out.plan.mesh && out.plan.mesh->decimated);
  const SimplifiedPart& part = out.parts.at(0);
  ASSERT_EQ(part.vertex_normals.size(), part.positions.size());
  for (size_t v = 0; v < part.positions.size() / 3; ++v) {
    const float* p = &part.positions[3 * v];
    const float* n = &part.vertex_normals[3 * v];
    const float r = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    // 64 faces of a unit sphere: neighbouring vertices ~35 degrees apart, so a normal from the
    // faces around a vertex is within ~20 degrees of the radial direction (cos > 0.9); garbage
    // along +x fails at every vertex off the x axis.
    EXPECT_GT((n[0] * p[0] + n[1] * p[1] + n[2] * p[2]) / r, 0.9f) << "vertex " << v;
  }
}

TEST_F(SmoothSphere, BitIdenticalAcrossThreadCounts) {
  const SceneDescription scene = sphere_scene(file("coarse-no-normals.obj"));
  EXPECT_EQ(render_scene(scene, 3, 1).rgb, render_scene(scene, 3, 2).rgb);
}

std::string scene_error(const std::string& object_keys) {
  try {
    parse_scene(nlohmann::json::parse(R"({"objects": [{"mesh": "a.obj")" + object_keys + "}]}"),
                "scene.json", ".");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(SmoothShadingKeys, BadValuesNameTheFileAndTheKey) {
  EXPECT_EQ(scene_error(R"(, "crease_angle": 200)"),
            "scene.json: objects[0].crease_angle must be in [0, 180] degrees");
  EXPECT_EQ(scene_error(R"(, "smooth": 1)"), "scene.json: objects[0].smooth must be true or false");
  EXPECT_EQ(scene_error(R"(, "crease_angel": 30)"),
            "scene.json: unknown key 'objects[0].crease_angel' (did you mean 'crease_angle'?)");
  // And the keys read back from a written scene.
  const SceneDescription s =
      parse_scene(nlohmann::json::parse(
                      R"({"objects": [{"mesh": "a.obj", "smooth": false, "crease_angle": 30}]})"),
                  "scene.json", ".");
  const SceneDescription again = parse_scene(to_json(s), "again.json", ".");
  EXPECT_FALSE(again.objects[0].smooth);
  EXPECT_EQ(again.objects[0].crease_angle, 30.0);
}

}  // namespace
}  // namespace thicket::hybrid
