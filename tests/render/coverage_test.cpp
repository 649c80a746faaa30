// Coverage (alpha), depth and object id per pixel.

#include <gtest/gtest.h>

#include <cmath>

#include "render/renderer.h"
#include "test_scenes.h"

namespace thicket::render {
namespace {

using testing::on_plane_z;

// The default camera looks down -z at the plane z = 0; image points are lifted onto that plane.
PinholeCamera square_camera() {
  PinholeCamera camera;
  camera.width = camera.height = 16;
  return camera;
}

Vec3f lift(const PinholeCamera& camera, float px, float py) {
  return on_plane_z(camera, px, py, 0.f);
}

// A triangle covering exactly the lower-left half of the pixel-aligned square [4, 12)^2:
//
//   (4,4)
//     |\  .         pixels (i, i) on the diagonal are cut in half;
//     |  \   .      pixels below it (y > x) are covered, above it empty.
//     |____\___.
//   (4,12)   (12,12)
//
// With 8 x 8 stratified samples the diagonal crosses exactly 8 sub-cells of a diagonal pixel: 28
// sub-cells are inside, 28 outside, and the 8 cut ones each land inside or not. So alpha is in
// [28/64, 36/64] for any seed; unstratified sampling would stray outside that often.
TEST(Coverage, HalfCoveredDiagonalPixels) {
  const PinholeCamera camera = square_camera();
  TriangleMesh triangle;
  for (const Vec3f& p : {lift(camera, 4, 4), lift(camera, 4, 12), lift(camera, 12, 12)}) {
    triangle.positions.insert(triangle.positions.end(), p.begin(), p.end());
  }
  triangle.indices = {0, 1, 2};
  triangle.object_id = 3;
  Scene scene;
  scene.meshes.push_back(triangle);
  RenderSettings settings;
  settings.samples_per_axis = 8;
  settings.sky_samples = 0;
  for (uint64_t seed : {0u, 5u}) {
    settings.seed = seed;
    const Image image = render(scene, camera, Lighting{}, settings);
    double diagonal_sum = 0;
    for (int y = 0; y < 16; ++y) {
      for (int x = 0; x < 16; ++x) {
        const float alpha = image.alpha[y * 16 + x];
        const bool in_square = x >= 4 && x < 12 && y >= 4 && y < 12;
        if (in_square && x == y) {
          EXPECT_GE(alpha, 28.f / 64.f) << x << "," << y;
          EXPECT_LE(alpha, 36.f / 64.f) << x << "," << y;
          diagonal_sum += alpha;
          EXPECT_EQ(image.object_id[y * 16 + x], 3u);  // misses do not count as an object
        } else if (in_square && y > x) {
          EXPECT_EQ(alpha, 1.f) << x << "," << y;
          EXPECT_EQ(image.object_id[y * 16 + x], 3u);
        } else {
          EXPECT_EQ(alpha, 0.f) << x << "," << y;
          EXPECT_EQ(image.object_id[y * 16 + x], kNoObject);
          EXPECT_TRUE(std::isinf(image.depth[y * 16 + x]));
        }
      }
    }
    // 8 diagonal pixels x 8 cut sub-cells, each a fair coin: mean 0.5, sd 0.0078 of the average.
    EXPECT_NEAR(diagonal_sum / 8, 0.5, 4 * 0.0078);
  }
}

// Two triangles sharing a diagonal that crosses the whole view: alpha is exactly 1 everywhere
// (Embree's robust mode is watertight), depth is the ray distance to the plane.
TEST(Coverage, MeshFillingTheViewIsOpaque) {
  const PinholeCamera camera = square_camera();
  Scene scene;
  scene.meshes.push_back(TriangleMesh{});
  testing::add_quad(scene.meshes[0], {-10, -10, 0}, {10, -10, 0}, {10, 10, 0}, {-10, 10, 0});
  scene.meshes[0].object_id = 42;
  RenderSettings settings;
  settings.samples_per_axis = 8;
  const Image image = render(scene, camera, Lighting{}, settings);
  for (int p = 0; p < 256; ++p) {
    ASSERT_EQ(image.alpha[p], 1.f) << p;
    ASSERT_EQ(image.object_id[p], 42u) << p;
  }
  // Pixel (8, 8) touches the centre: distances 5 to 5 / cos(1 pixel) ~ 5.0033 (1 pixel = 2.5 deg).
  const float centre = image.depth[8 * 16 + 8];
  EXPECT_GT(centre, 5.f);
  EXPECT_LT(centre, 5.005f);
  // A corner pixel: distance to the plane along rays ~ 5 / cos(~25.6 deg) = 5.55.
  const Vec3f corner = lift(camera, 0.5f, 0.5f);
  const float expected = std::sqrt(corner[0] * corner[0] + corner[1] * corner[1] + 25.f);
  EXPECT_NEAR(image.depth[0], expected, 0.02f);  // the footprint spans ~0.03 in distance
}

// The object id is the most frequent one in the pixel. The boundary between two quads runs a
// quarter into pixel column 8: 2 of its 8 sub-columns see object 7, 6 see object 9.
TEST(Coverage, MostFrequentObjectId) {
  const PinholeCamera camera = square_camera();
  const float xb = lift(camera, 8.25f, 8.f)[0];
  Scene scene;
  scene.meshes.resize(2);
  testing::add_quad(scene.meshes[0], {-10, -10, 0}, {xb, -10, 0}, {xb, 10, 0}, {-10, 10, 0});
  testing::add_quad(scene.meshes[1], {xb, -10, 0}, {10, -10, 0}, {10, 10, 0}, {xb, 10, 0});
  scene.meshes[0].object_id = 7;
  scene.meshes[1].object_id = 9;
  RenderSettings settings;
  settings.samples_per_axis = 8;
  const Image image = render(scene, camera, Lighting{}, settings);
  for (int y = 0; y < 16; ++y) {
    EXPECT_EQ(image.object_id[y * 16 + 7], 7u);
    EXPECT_EQ(image.object_id[y * 16 + 8], 9u);
    EXPECT_EQ(image.alpha[y * 16 + 8], 1.f);
  }
}

}  // namespace
}  // namespace thicket::render
