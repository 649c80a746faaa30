// Quads against the same quads split into triangles, and the lambda channel: the coverage-weighted
// detail level of each pixel's hits (the paper's Figure 14 heat map), through EXR and back.

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "render/heat_map.h"
#include "render/image_io.h"
#include "render/renderer.h"
#include "test_scenes.h"

namespace thicket::render {
namespace {

using testing::on_plane_z;

PinholeCamera square_camera() {
  PinholeCamera camera;
  camera.width = camera.height = 16;
  return camera;
}

RenderSettings flat_settings() {
  RenderSettings s;
  s.samples_per_axis = 4;
  s.sky_samples = 0;
  s.shadows = false;
  return s;
}

// Pixel-aligned quads [x0, x1) x [y0, y1) on the plane z = 0.
void add_pixel_quad(QuadMesh& q, const PinholeCamera& c, float x0, float y0, float x1, float y1,
                    Vec3f color) {
  const uint32_t base = static_cast<uint32_t>(q.positions.size() / 3);
  for (const Vec3f& p : {on_plane_z(c, x0, y1, 0.f), on_plane_z(c, x1, y1, 0.f),
                         on_plane_z(c, x1, y0, 0.f), on_plane_z(c, x0, y0, 0.f)}) {
    q.positions.insert(q.positions.end(), p.begin(), p.end());
  }
  for (uint32_t i = 0; i < 4; ++i) q.indices.push_back(base + i);
  q.face_colors.insert(q.face_colors.end(), color.begin(), color.end());
}

TEST(Quads, QuadsCoverWhatTheirTwoTrianglesCover) {
  const PinholeCamera camera = square_camera();
  QuadMesh quads;
  add_pixel_quad(quads, camera, 2, 2, 7, 9, {1.f, 0.f, 0.f});
  add_pixel_quad(quads, camera, 9, 3, 14, 14, {0.f, 1.f, 0.f});
  quads.object_id = 4;
  Scene scene;
  scene.quads.push_back(quads);
  const Image image = render(scene, camera, Lighting{}, flat_settings());
  for (int y = 0; y < 16; ++y) {
    for (int x = 0; x < 16; ++x) {
      const size_t p = y * 16 + x;
      const bool first = x >= 2 && x < 7 && y >= 2 && y < 9;
      const bool second = x >= 9 && x < 14 && y >= 3 && y < 14;
      // Pixel-aligned edges: each pixel is fully in or out (a sample lands on an edge with
      // probability ~2^-24 per sample).
      EXPECT_EQ(image.alpha[p], first || second ? 1.f : 0.f) << x << "," << y;
      if (first) {
        EXPECT_GT(image.rgb[3 * p], 0.f);
        EXPECT_EQ(image.rgb[3 * p + 1], 0.f);  // face colour 0: no green
      }
      if (second) {
        EXPECT_EQ(image.rgb[3 * p], 0.f);
      }
      EXPECT_EQ(image.object_id[p], first || second ? 4u : kNoObject);
    }
  }
  RenderStats stats;
  render(scene, camera, Lighting{}, flat_settings(), &stats);
  EXPECT_EQ(stats.quads, 2u);
}

// Two meshes each covering half of every pixel in columns 4..11 (left halves at lambda 0.2,
// right halves at lambda 1): every such pixel's lambda is the coverage-weighted mean, 0.6.
TEST(LambdaChannel, CoverageWeightedMeanOfTheHits) {
  const PinholeCamera camera = square_camera();
  TriangleMesh left, right;
  for (int x = 4; x < 12; ++x) {
    const float fx = static_cast<float>(x);
    testing::add_quad(left, on_plane_z(camera, fx, 16, 0.f), on_plane_z(camera, fx + 0.5f, 16, 0.f),
                      on_plane_z(camera, fx + 0.5f, 0, 0.f), on_plane_z(camera, fx, 0, 0.f));
    testing::add_quad(right, on_plane_z(camera, fx + 0.5f, 16, 0.f),
                      on_plane_z(camera, fx + 1.f, 16, 0.f), on_plane_z(camera, fx + 1.f, 0, 0.f),
                      on_plane_z(camera, fx + 0.5f, 0, 0.f));
  }
  left.lambda = 0.2f;
  right.lambda = 1.f;
  Scene scene;
  scene.meshes = {left, right};
  const Image image = render(scene, camera, Lighting{}, flat_settings());
  for (int y = 0; y < 16; ++y) {
    for (int x = 0; x < 16; ++x) {
      const size_t p = y * 16 + x;
      if (x >= 4 && x < 12) {
        // 4 x 4 stratified samples: the half-pixel boundary falls between sample columns, so
        // exactly 8 samples land on each side, and the mean is exactly (8 * 0.2 + 8 * 1) / 16
        // (up to float rounding of 0.2 accumulated in double: 1e-6).
        EXPECT_NEAR(image.lambda[p], 0.6f, 1e-6f) << x << "," << y;
        EXPECT_EQ(image.alpha[p], 1.f);
      } else {
        EXPECT_EQ(image.lambda[p], 0.f);  // no hit
      }
    }
  }
  // The channel survives EXR exactly, and the heat map is black where nothing was hit.
  const std::string path =
      (std::filesystem::temp_directory_path() / "thicket_lambda_test.exr").string();
  write_image(path, image);
  const Image back = read_image(path);
  std::filesystem::remove(path);
  EXPECT_EQ(back.lambda, image.lambda);
  const Image heat = lambda_heat_map(image);
  EXPECT_EQ(heat.rgb[0], 0.f);
  const Vec3f mid = heat_color(0.6f);
  EXPECT_EQ(heat.rgb[3 * (5 * 16 + 6) + 0], mid[0]);
  EXPECT_LT(heat_color(0.f)[0] + heat_color(0.f)[1], heat_color(1.f)[0] + heat_color(1.f)[1]);
}

}  // namespace
}  // namespace thicket::render
