// Throughput measurement, disabled by default (timings are not pass/fail on a shared machine).
// Run: thicket_render_tests --gtest_also_run_disabled_tests --gtest_filter='*Throughput*'

#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "render/renderer.h"
#include "test_scenes.h"

namespace thicket::render {
namespace {

// A floor under a cloud of 200k small random triangles (an "aggregate detail" stand-in).
Scene leaf_cloud(int triangles) {
  Scene scene;
  scene.meshes.push_back(testing::horizontal_quad(-20.f, 20.f, -20.f, 20.f, -2.f));
  TriangleMesh leaves;
  leaves.positions.reserve(9 * static_cast<size_t>(triangles) + 1);  // +1: shared, not copied
  std::mt19937 rng(99);
  std::uniform_real_distribution<float> pos(-2.f, 2.f), off(-0.03f, 0.03f), col(0.1f, 0.6f);
  for (int t = 0; t < triangles; ++t) {
    const float cx = pos(rng), cy = pos(rng) * 0.5f, cz = pos(rng);
    for (int v = 0; v < 3; ++v) {
      leaves.positions.insert(leaves.positions.end(),
                              {cx + off(rng), cy + off(rng), cz + off(rng)});
      leaves.indices.push_back(static_cast<uint32_t>(3 * t + v));
    }
    leaves.face_colors.insert(leaves.face_colors.end(),
                              {col(rng) * 0.5f, col(rng), col(rng) * 0.3f});
  }
  leaves.object_id = 1;
  scene.meshes.push_back(std::move(leaves));
  return scene;
}

TEST(RenderThroughput, DISABLED_LeafCloud) {
  const Scene scene = leaf_cloud(200000);
  PinholeCamera camera;
  camera.eye = {0.f, 1.5f, 7.f};
  camera.width = 320;
  camera.height = 240;
  RenderSettings settings;  // 4 x 4 samples, shadows, 1 sky ray
  for (int threads : {1, 2}) {
    settings.threads = threads;
    RenderStats stats;
    render(scene, camera, Lighting{}, settings, &stats);
    std::printf(
        "threads %d: %zu triangles, build %.3f s, trace %.3f s, %llu rays, %.2f Mrays/s, "
        "geometry %.1f MB, Embree peak %.1f MB\n",
        threads, stats.triangles, stats.build_seconds, stats.trace_seconds,
        static_cast<unsigned long long>(stats.rays), stats.rays_per_second * 1e-6,
        stats.geometry_bytes / 1e6, stats.embree_peak_bytes / 1e6);
  }
}

}  // namespace
}  // namespace thicket::render
