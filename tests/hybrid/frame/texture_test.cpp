// Textures end to end: an OBJ whose .mtl names map_Kd and map_d renders textured and alpha-masked,
// decimated or not (texture coordinates survive decimation), and a missing texture is bad input
// naming the file.
#include <OpenImageIO/imagebuf.h>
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
#include "hybrid/input_error.h"
#include "hybrid/io/mesh_import.h"

namespace thicket::hybrid {
namespace {

struct TempFolder {
  std::filesystem::path path;
  TempFolder() {
    std::string pattern = testing::TempDir() + "/texture_XXXXXX";
    path = mkdtemp(pattern.data());
  }
  ~TempFolder() { std::filesystem::remove_all(path); }
};

// A 128 x 128 RGBA PNG: colour bands (red to green across u, stripes across v), alpha 0 in a
// disk of radius 0.2 (uv units) at the centre and opaque elsewhere.
void write_texture(const std::filesystem::path& path) {
  const int size = 128;
  OIIO::ImageSpec spec(size, size, 4, OIIO::TypeDesc::UINT8);
  spec.alpha_channel = 3;
  OIIO::ImageBuf buf(spec);
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const float s = (x + 0.5f) / size, t = (y + 0.5f) / size;
      const float r = std::hypot(s - 0.5f, t - 0.5f);
      const float px[4] = {s, 1.f - s, (y / 16) % 2 ? 0.9f : 0.1f, r < 0.2f ? 0.f : 1.f};
      buf.setpixel(x, y, px);
    }
  }
  ASSERT_TRUE(buf.write(path.string())) << buf.geterror();
}

// An n x n grid over [-1, 1]^2 in z = 0 with a gentle wave in z (so decimation moves vertices),
// uv (0, 0)..(1, 1), material "leafy" from grid.mtl.
void write_grid(const std::filesystem::path& folder, int n, const std::string& mtl_body) {
  std::ofstream mtl(folder / "grid.mtl");
  mtl << "newmtl leafy\nKd 1 1 1\n" << mtl_body;
  std::ofstream out(folder / "grid.obj");
  out << "mtllib grid.mtl\nusemtl leafy\n";
  for (int i = 0; i <= n; ++i) {
    for (int j = 0; j <= n; ++j) {
      const double x = 2.0 * j / n - 1, y = 2.0 * i / n - 1;
      out << "v " << x << " " << y << " " << 0.05 * std::sin(3 * x) * std::cos(2 * y) << "\n";
      out << "vt " << double(j) / n << " " << double(i) / n << "\n";
    }
  }
  auto at = [&](int i, int j) { return i * (n + 1) + j + 1; };
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const int a = at(i, j), b = at(i, j + 1), c = at(i + 1, j + 1), d = at(i + 1, j);
      out << "f " << a << "/" << a << " " << b << "/" << b << " " << c << "/" << c << "\n";
      out << "f " << a << "/" << a << " " << c << "/" << c << " " << d << "/" << d << "\n";
    }
  }
}

SceneDescription grid_scene(const std::filesystem::path& obj, const std::string& extra = "") {
  const std::string text = R"({"camera": {"eye": [0, 0, 4], "look_at": [0, 0, 0], "fov": 40},
    "render": {"width": 96, "height": 96, "spp": 16},
    "lights": {"sun": {"direction": [0.3, 0.4, 1], "irradiance": [3, 3, 3]},
               "sky": {"radiance": [0.25, 0.25, 0.25]}},
    "objects": [{"mesh": ")" +
                           obj.string() + R"("}]})";
  nlohmann::json j = nlohmann::json::parse(text);
  if (!extra.empty()) j["simplification"] = nlohmann::json::parse(extra);
  return parse_scene(j, "grid.json", ".");
}

struct Rendered {
  render::Image image;
  size_t faces = 0, faces_rendered = 0;
};

Rendered render_scene(const SceneDescription& scene, bool simplify, uint64_t seed = 0) {
  SceneDescription s = scene;
  s.render.seed = seed;
  s.render.progress = false;
  std::vector<PreparedObject> objects = prepare_scene(s);
  FrameResult frame = render_frame(objects, s, simplify);
  Rendered r;
  r.image = std::move(frame.image);
  if (frame.plans[0].mesh) {
    r.faces = frame.plans[0].mesh->faces;
    r.faces_rendered = frame.plans[0].mesh->faces_rendered;
  }
  return r;
}

double rgb_rmse(const render::Image& a, const render::Image& b) {
  double sum = 0;
  for (size_t i = 0; i < a.rgb.size(); ++i) sum += (a.rgb[i] - b.rgb[i]) * (a.rgb[i] - b.rgb[i]);
  return std::sqrt(sum / static_cast<double>(a.rgb.size()));
}

double covered(const render::Image& im) {
  double s = 0;
  for (float a : im.alpha) s += a;
  return s;
}

constexpr double kPi = 3.14159265358979323846;

class TexturedGrid : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    folder_ = new TempFolder;
    write_texture(folder_->path / "leaf.png");
    write_grid(folder_->path, 60, "map_Kd leaf.png\nmap_d leaf.png\n");
  }
  static void TearDownTestSuite() { delete folder_; }
  static TempFolder* folder_;
};
TempFolder* TexturedGrid::folder_ = nullptr;

TEST_F(TexturedGrid, ObjMaterialTexturesAreImported) {
  const TriangleSoup soup = load_mesh((folder_->path / "grid.obj").string());
  ASSERT_EQ(soup.group_textures.size(), soup.group_names.size());
  EXPECT_EQ(soup.group_textures[0].albedo, (folder_->path / "leaf.png").string());
  EXPECT_EQ(soup.group_textures[0].alpha, (folder_->path / "leaf.png").string());
  EXPECT_TRUE(soup.group_textures[1].empty());  // "(no material)"
}

// The mask's hole: a disk of radius 0.2 uv = 0.4 world units in the middle of the grid, which
// covers [-1, 1]^2 (the wave moves it by at most 0.05 in depth, 1.3 % of the distance).
TEST_F(TexturedGrid, RendersTexturedWithItsHole) {
  const SceneDescription scene = grid_scene(folder_->path / "grid.obj");
  const Rendered full = render_scene(scene, false);
  const double focal = 96 / (2 * std::tan(20 * kPi / 180));
  const double px = focal / 4;  // pixels per world unit at depth 4
  const double expected = (4.0 - kPi * 0.4 * 0.4) * px * px;
  // 2 %: the wave's depth changes the grid's projected area by up to +-2.6 % locally but
  // averages out to under 1 %; a render without the mask covers 4 / (4 - 0.5) = 14 % more.
  EXPECT_NEAR(covered(full.image) / expected, 1.0, 0.02);
  // The colours are the texture's: red grows left to right (u), green falls.
  const auto& im = full.image;
  const size_t row = 48 * 96;
  EXPECT_GT(im.rgb[3 * (row + 80)], 2 * im.rgb[3 * (row + 16)]);
  EXPECT_LT(im.rgb[3 * (row + 80) + 1], 0.5 * im.rgb[3 * (row + 16) + 1]);
}

// Decimated to ~1/20 of its faces, the textured grid looks like the undecimated one (its
// texture coordinates followed the collapses) within a little more than the renderer's own
// noise; rendered without textures it does not.
TEST_F(TexturedGrid, DecimatedMeshKeepsItsTexture) {
  const SceneDescription scene =
      grid_scene(folder_->path / "grid.obj", R"({"faces_per_pixel": 0.05})");
  const Rendered full = render_scene(scene, false);
  const Rendered decimated = render_scene(scene, true);
  ASSERT_GT(decimated.faces, 0u);
  EXPECT_LT(decimated.faces_rendered, decimated.faces / 4) << "not decimated";
  const Rendered noise = render_scene(scene, false, 1);
  const double e_noise = rgb_rmse(full.image, noise.image);
  const double e_decimated = rgb_rmse(full.image, decimated.image);
  // The untextured grid, for scale: what losing the texture would cost.
  const std::filesystem::path plain = folder_->path / "plain";
  std::filesystem::create_directories(plain);
  write_grid(plain, 60, "");
  const double e_plain =
      rgb_rmse(full.image, render_scene(grid_scene(plain / "grid.obj"), true).image);
  std::printf(
      "RGB RMSE vs the undecimated textured grid: noise %.4f, decimated %.4f "
      "(%zu of %zu faces), untextured %.4f\n",
      e_noise, e_decimated, decimated.faces_rendered, decimated.faces, e_plain);
  // 2x the noise: decimation moves the silhouette of the hole and the wave's shading by up to
  // half a pixel on some edges; a texture lost or misplaced by the collapses costs e_plain.
  EXPECT_LT(e_decimated, 2.0 * e_noise + 0.01);
  EXPECT_GT(e_plain, 4.0 * e_decimated);
}

TEST(Texture, MissingMapKdIsBadInputNamingTheFile) {
  TempFolder folder;
  write_grid(folder.path, 2, "map_Kd missing.png\n");
  try {
    load_mesh((folder.path / "grid.obj").string());
    FAIL() << "loaded a missing texture";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("missing.png"), std::string::npos) << e.what();
  }
}

// A texture found at import whose pixels cannot be read (a PNG cut short) fails the frame as bad
// input (the CLI's exit 2), naming the scene and the texture.
TEST(Texture, TextureCutShortIsBadInputNamingTheFile) {
  TempFolder folder;
  write_texture(folder.path / "cut.png");
  std::filesystem::resize_file(folder.path / "cut.png",
                               std::filesystem::file_size(folder.path / "cut.png") / 2);
  write_grid(folder.path, 4, "map_Kd cut.png\n");
  SceneDescription scene = grid_scene(folder.path / "grid.obj");
  scene.render.progress = false;
  std::vector<PreparedObject> objects = prepare_scene(scene);
  try {
    render_frame(objects, scene, false);
    FAIL() << "rendered a texture cut short";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("grid.json"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("cut.png"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace thicket::hybrid
