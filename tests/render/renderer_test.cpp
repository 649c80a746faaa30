// render()'s contract beyond shading: statistics, buffer sharing and errors for invalid input.

#include "render/renderer.h"

#include <gtest/gtest.h>

#include <string>

#include "test_scenes.h"

namespace thicket::render {
namespace {

Scene one_quad() {
  Scene scene;
  scene.meshes.push_back(testing::horizontal_quad(-100.f, 100.f, -100.f, 100.f, 0.f));
  return scene;
}

// Every camera ray hits the floor and the sun is above it, so each camera sample traces exactly
// 1 camera + 1 shadow + sky_samples rays.
TEST(Renderer, StatsCountEveryRay) {
  Scene scene = one_quad();
  scene.meshes[0].positions.reserve(scene.meshes[0].positions.size() + 1);
  const PinholeCamera camera = testing::looking_down(5.f, 10, 40.f);
  RenderSettings settings;
  settings.samples_per_axis = 3;
  settings.sky_samples = 2;
  RenderStats stats;
  render(scene, camera, Lighting{}, settings, &stats);
  EXPECT_EQ(stats.rays, 100u * 9u * (1u + 1u + 2u));
  EXPECT_EQ(stats.triangles, 2u);
  EXPECT_EQ(stats.geometry_bytes, 4 * 3 * sizeof(float) + 6 * sizeof(uint32_t));
  EXPECT_EQ(stats.copied_geometry_bytes, 0u);  // spare capacity: shared, not copied
  EXPECT_GT(stats.embree_peak_bytes, 0u);
  EXPECT_GT(stats.rays_per_second, 0.0);
  EXPECT_GE(stats.build_seconds, 0.0);
  EXPECT_GT(stats.trace_seconds, 0.0);

  settings.shadows = false;
  settings.sky_samples = 0;
  render(scene, camera, Lighting{}, settings, &stats);
  EXPECT_EQ(stats.rays, 100u * 9u);
}

// Without spare capacity Embree's 16-byte read of the last vertex would leave the allocation, so
// the positions are copied into a padded buffer and the image is the same.
TEST(Renderer, UnpaddedPositionsAreCopied) {
  Scene padded = one_quad();
  padded.meshes[0].positions.reserve(padded.meshes[0].positions.size() + 1);
  Scene tight = one_quad();
  tight.meshes[0].positions.shrink_to_fit();
  if (tight.meshes[0].positions.capacity() != tight.meshes[0].positions.size()) {
    GTEST_SKIP() << "shrink_to_fit kept spare capacity";
  }
  const PinholeCamera camera = testing::looking_down(5.f, 8, 40.f);
  RenderStats stats_padded, stats_tight;
  const Image a = render(padded, camera, Lighting{}, RenderSettings{}, &stats_padded);
  const Image b = render(tight, camera, Lighting{}, RenderSettings{}, &stats_tight);
  EXPECT_EQ(stats_padded.copied_geometry_bytes, 0u);
  EXPECT_EQ(stats_tight.copied_geometry_bytes, 12 * sizeof(float));
  EXPECT_EQ(a.rgb, b.rgb);
}

TEST(Renderer, EmptyMeshesAreSkipped) {
  Scene scene;
  scene.meshes.resize(1);  // empty mesh 0
  scene.meshes.push_back(testing::horizontal_quad(-100.f, 100.f, -100.f, 100.f, 0.f));
  scene.meshes[1].object_id = 5;
  RenderStats stats;
  const Image image =
      render(scene, testing::looking_down(5.f, 4, 40.f), Lighting{}, RenderSettings{}, &stats);
  EXPECT_EQ(stats.triangles, 2u);
  EXPECT_EQ(image.object_id[0], 5u);  // geometry ids follow mesh indices
}

void expect_invalid(const Scene& scene, const RenderSettings& settings, const std::string& part,
                    const PinholeCamera& camera = testing::looking_down(5.f, 4, 40.f)) {
  try {
    render(scene, camera, Lighting{}, settings);
    ADD_FAILURE() << "expected std::invalid_argument mentioning '" << part << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

TEST(Renderer, InvalidInputIsReported) {
  Scene scene = one_quad();
  scene.meshes.push_back(scene.meshes[0]);
  scene.meshes[1].indices[4] = 4;  // only 4 vertices
  expect_invalid(scene, RenderSettings{}, "mesh 1");

  scene = one_quad();
  scene.meshes[0].face_colors = {1.f, 0.f, 0.f};  // 2 triangles need 6 floats
  expect_invalid(scene, RenderSettings{}, "face_colors");
  scene = one_quad();
  scene.meshes[0].vertex_colors = {1.f};
  expect_invalid(scene, RenderSettings{}, "vertex_colors");
  scene = one_quad();
  scene.meshes[0].indices.pop_back();
  expect_invalid(scene, RenderSettings{}, "indices");

  scene = one_quad();
  RenderSettings settings;
  settings.samples_per_axis = 0;
  expect_invalid(scene, settings, "samples_per_axis");
  settings = RenderSettings{};
  settings.sky_samples = -1;
  expect_invalid(scene, settings, "sky_samples");
  settings = RenderSettings{};
  settings.tile_size = 0;
  expect_invalid(scene, settings, "tile_size");
  PinholeCamera camera = testing::looking_down(5.f, 4, 40.f);
  camera.width = 0;
  expect_invalid(scene, RenderSettings{}, "width", camera);
  camera = testing::looking_down(5.f, 4, 180.f);
  expect_invalid(scene, RenderSettings{}, "fov", camera);
}

}  // namespace
}  // namespace thicket::render
