// The image depends only on (scene, camera, lighting, settings): never on threads or tile order.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>

#include "render/renderer.h"
#include "test_scenes.h"

namespace thicket::render {
namespace {

// A floor, a cloud of small random triangles in several meshes (face colours, vertex colours,
// plain), so that shadows, sky rays, edges and object ids all vary across the image.
Scene cluttered_scene() {
  Scene scene;
  scene.meshes.push_back(testing::horizontal_quad(-10.f, 10.f, -10.f, 10.f, -1.f));
  scene.meshes.back().object_id = 100;
  std::mt19937 rng(1234);
  std::uniform_real_distribution<float> pos(-1.5f, 1.5f), off(-0.3f, 0.3f), col(0.f, 1.f);
  for (int m = 0; m < 3; ++m) {
    TriangleMesh mesh;
    mesh.object_id = static_cast<uint32_t>(m + 1);
    for (int t = 0; t < 200; ++t) {
      const float cx = pos(rng), cy = pos(rng), cz = pos(rng);
      for (int v = 0; v < 3; ++v) {
        mesh.positions.insert(mesh.positions.end(), {cx + off(rng), cy + off(rng), cz + off(rng)});
        mesh.indices.push_back(static_cast<uint32_t>(3 * t + v));
        if (m == 1)
          mesh.vertex_colors.insert(mesh.vertex_colors.end(), {col(rng), col(rng), col(rng)});
      }
      if (m == 0) mesh.face_colors.insert(mesh.face_colors.end(), {col(rng), col(rng), col(rng)});
    }
    scene.meshes.push_back(mesh);
  }
  return scene;
}

PinholeCamera test_camera() {
  PinholeCamera camera;
  camera.eye = {0.5f, 1.f, 5.f};
  camera.width = 45;  // not a multiple of any tile size used below
  camera.height = 37;
  return camera;
}

bool identical(const Image& a, const Image& b) {
  auto same = [](const auto& x, const auto& y) {
    return x.size() == y.size() && std::memcmp(x.data(), y.data(), x.size() * sizeof(x[0])) == 0;
  };
  return a.width == b.width && a.height == b.height && same(a.rgb, b.rgb) &&
         same(a.alpha, b.alpha) && same(a.depth, b.depth) && same(a.object_id, b.object_id);
}

TEST(Determinism, BitIdenticalForAnyThreadCountAndTileSize) {
  const Scene scene = cluttered_scene();
  RenderSettings settings;
  settings.samples_per_axis = 3;
  settings.sky_samples = 2;
  settings.threads = 1;
  RenderStats stats1, stats2;
  const Image one_thread = render(scene, test_camera(), Lighting{}, settings, &stats1);
  settings.threads = 2;
  const Image two_threads = render(scene, test_camera(), Lighting{}, settings, &stats2);
  settings.tile_size = 7;
  settings.threads = 0;
  const Image other_tiles = render(scene, test_camera(), Lighting{}, settings);
  EXPECT_TRUE(identical(one_thread, two_threads));
  EXPECT_TRUE(identical(one_thread, other_tiles));
  EXPECT_EQ(stats1.rays, stats2.rays);

  // The scene really exercises the renderer: several objects, partial coverage, shadows.
  int partial = 0, objects_seen[4] = {0, 0, 0, 0};
  for (size_t p = 0; p < one_thread.alpha.size(); ++p) {
    if (one_thread.alpha[p] > 0.f && one_thread.alpha[p] < 1.f) ++partial;
    if (one_thread.object_id[p] >= 1 && one_thread.object_id[p] <= 3) {
      ++objects_seen[one_thread.object_id[p]];
    }
  }
  EXPECT_GT(partial, 0);
  EXPECT_GT(objects_seen[1], 0);
  EXPECT_GT(objects_seen[2], 0);
  EXPECT_GT(objects_seen[3], 0);
}

// A device kept across frames (render/device.h, thicket render --frames) gives each frame the
// image a device of its own gives, and each frame its own Embree peak (not the run's).
TEST(Determinism, DeviceKeptAcrossFramesGivesTheSameImages) {
  const Scene scene = cluttered_scene();
  RenderSettings settings;
  settings.samples_per_axis = 2;
  settings.sky_samples = 1;
  Device device;
  for (int frame = 0; frame < 3; ++frame) {
    settings.seed = 7 + frame;
    RenderStats own_stats, kept_stats;
    const Image own = render(scene, test_camera(), Lighting{}, settings, &own_stats);
    const Image kept = render(scene, test_camera(), Lighting{}, settings, &kept_stats, &device);
    EXPECT_TRUE(identical(own, kept)) << frame;
    EXPECT_EQ(own_stats.rays, kept_stats.rays);
    EXPECT_GT(kept_stats.embree_peak_bytes, 0u) << frame;
    // The frame's own BVH: no more than twice a fresh device's peak (Embree may keep blocks
    // between scenes, which only lowers it).
    EXPECT_LE(kept_stats.embree_peak_bytes, 2 * own_stats.embree_peak_bytes) << frame;
  }
}

TEST(Determinism, SeedChangesTheImage) {
  const Scene scene = cluttered_scene();
  RenderSettings settings;
  settings.samples_per_axis = 2;
  const Image a = render(scene, test_camera(), Lighting{}, settings);
  const Image again = render(scene, test_camera(), Lighting{}, settings);
  settings.seed = 1;
  const Image b = render(scene, test_camera(), Lighting{}, settings);
  EXPECT_TRUE(identical(a, again));
  EXPECT_FALSE(identical(a, b));
  size_t differing = 0;
  for (size_t i = 0; i < a.rgb.size(); ++i) differing += a.rgb[i] != b.rgb[i];
  EXPECT_GT(differing, a.rgb.size() / 10);  // jitter and sky rays change most pixels
}

}  // namespace
}  // namespace thicket::render

namespace thicket::render {
namespace {

// Every primitive and camera effect at once (quads, flat and round curves, moving instances,
// deforming triangles, depth of field, a moving camera): still bit-identical for any thread count
// and tile size, because packets hold one pixel's samples and every random number is a hash.
TEST(Determinism, AllPrimitivesAndBlursBitIdentical) {
  Scene scene = cluttered_scene();
  scene.meshes[1].positions_end = scene.meshes[1].positions;
  for (float& v : scene.meshes[1].positions_end) v += 0.05f;
  QuadMesh quads;
  quads.positions = {-2.f, -0.5f, -1.f, -1.f, -0.5f, -1.f, -1.f, 0.5f, -1.f, -2.f, 0.5f, -1.f};
  quads.indices = {0, 1, 2, 3};
  quads.object_id = 7;
  scene.quads.push_back(quads);
  for (CurveShape shape : {CurveShape::kFlat, CurveShape::kRound}) {
    CurveSet curves;
    curves.basis = CurveBasis::kBezier;
    curves.shape = shape;
    const float x = shape == CurveShape::kFlat ? 1.f : 1.5f;
    curves.points = {x,        -1.f, 0.f,  0.05f,  x + 0.2f, -0.3f, 0.f, 0.04f,
                     x - 0.2f, 0.3f, 0.2f, 0.025f, x,        1.f,   0.f, 0.01f};
    curves.indices = {0};
    curves.object_id = 8;
    scene.curves.push_back(curves);
  }
  scene.prototypes.push_back(Prototype{{scene.meshes[2]}, {}, {}});
  Instance moving;
  moving.transform[3] = 0.7f;
  Transform3x4 end = moving.transform;
  end[7] = 0.3f;
  moving.transform_end = end;
  moving.object_id = 20;
  scene.instances.push_back(moving);

  ThinLensCamera camera;
  camera.pinhole = test_camera();
  camera.lens_radius = 0.05f;
  camera.shutter_open = 0.1f;
  camera.shutter_close = 0.6f;
  camera.velocity = {0.1f, 0.f, 0.f};
  RenderSettings settings;
  settings.samples_per_axis = 5;  // 25 samples: two packets per pixel, the second part-filled
  settings.sky_samples = 2;
  settings.threads = 1;
  const Image one_thread = render(scene, camera, Lighting{}, settings);
  settings.threads = 2;
  const Image two_threads = render(scene, camera, Lighting{}, settings);
  settings.tile_size = 5;
  const Image other_tiles = render(scene, camera, Lighting{}, settings);
  EXPECT_TRUE(identical(one_thread, two_threads));
  EXPECT_TRUE(identical(one_thread, other_tiles));
  EXPECT_EQ(one_thread.lambda, other_tiles.lambda);
  int seen[3] = {0, 0, 0};
  for (uint32_t id : one_thread.object_id) {
    seen[0] += id == 7;
    seen[1] += id == 8;
    seen[2] += id == 20;
  }
  EXPECT_GT(seen[0], 0);  // the test sees quads, curves and the instance
  EXPECT_GT(seen[1], 0);
  EXPECT_GT(seen[2], 0);
}

}  // namespace
}  // namespace thicket::render

namespace thicket::render {
namespace {

// The pixels of a region's image (Image::x, y say where) not bit for bit the whole frame's there,
// in any channel.
size_t pixels_unlike_the_whole(const Image& part, const Image& whole) {
  size_t differing = 0;
  for (int y = 0; y < part.height; ++y) {
    for (int x = 0; x < part.width; ++x) {
      const size_t p = size_t(y) * part.width + x;
      const size_t q = size_t(y + part.y) * whole.width + (x + part.x);
      differing += std::memcmp(&part.rgb[3 * p], &whole.rgb[3 * q], 3 * sizeof(float)) != 0 ||
                   std::memcmp(&part.alpha[p], &whole.alpha[q], sizeof(float)) != 0 ||
                   std::memcmp(&part.depth[p], &whole.depth[q], sizeof(float)) != 0 ||
                   std::memcmp(&part.lambda[p], &whole.lambda[q], sizeof(float)) != 0 ||
                   part.object_id[p] != whole.object_id[q];
    }
  }
  return differing;
}

// A region (thicket render --tile) is the whole frame's pixels there, bit for bit, for any
// thread count and region, including regions that start inside a 16-pixel tile; the image says
// where it goes.
TEST(Determinism, RegionIsTheWholeFramesPixels) {
  const Scene scene = cluttered_scene();
  RenderSettings settings;
  settings.samples_per_axis = 3;
  settings.sky_samples = 1;
  settings.threads = 2;
  const Image whole = render(scene, test_camera(), Lighting{}, settings);
  settings.threads = 1;
  for (const PixelRegion& r :
       {PixelRegion{0, 0, 45, 16}, PixelRegion{3, 17, 40, 37}, PixelRegion{44, 36, 45, 37}}) {
    settings.region = r;
    RenderStats stats;
    const Image part = render(scene, test_camera(), Lighting{}, settings, &stats);
    ASSERT_EQ(part.width, r.x1 - r.x0);
    ASSERT_EQ(part.height, r.y1 - r.y0);
    EXPECT_EQ(part.x, r.x0);
    EXPECT_EQ(part.y, r.y0);
    EXPECT_EQ(part.full_width, 45);
    EXPECT_EQ(part.full_height, 37);
    EXPECT_EQ(stats.primary_rays, uint64_t(part.width) * part.height * 9);
    EXPECT_EQ(pixels_unlike_the_whole(part, whole), 0u)
        << r.x0 << "," << r.y0 << "," << r.x1 << "," << r.y1;
  }
  settings.region = PixelRegion{0, 0, 46, 37};  // one column past the frame
  EXPECT_THROW(render(scene, test_camera(), Lighting{}, settings), std::invalid_argument);
}

}  // namespace
}  // namespace thicket::render

namespace thicket::render {
namespace {

// Embree's build is chosen per frame (bvh_quality.h): each quality is bit-identical on any thread
// count, and kAuto decides by the whole frame, so a region of the frame builds what the whole
// frame builds and its pixels are the whole frame's.
TEST(Determinism, EveryBvhQualityIsBitIdenticalForAnyThreadCountAndRegion) {
  const Scene scene = cluttered_scene();
  RenderSettings settings;
  settings.samples_per_axis = 2;
  settings.sky_samples = 1;
  for (BvhQuality q : {BvhQuality::kLow, BvhQuality::kMedium, BvhQuality::kHigh}) {
    settings.bvh_quality = q;
    settings.threads = 1;
    RenderStats stats;
    const Image one = render(scene, test_camera(), Lighting{}, settings, &stats);
    EXPECT_EQ(stats.bvh_quality, q);
    settings.threads = 2;
    settings.tile_size = 5;
    EXPECT_TRUE(identical(one, render(scene, test_camera(), Lighting{}, settings)))
        << bvh_quality_name(q);
    settings.tile_size = 16;
  }
}

TEST(Determinism, AutoBvhQualityIsTheWholeFramesChoiceInARegion) {
  const Scene scene = cluttered_scene();  // 600 loose triangles and a floor of 2
  RenderSettings settings;
  settings.samples_per_axis = 1;
  settings.shadows = false;
  settings.sky_samples = 0;
  PinholeCamera camera = test_camera();
  camera.width = 40;  // 40 x 37 camera rays: 2.5 per loose triangle, below kLowBreakEvenLoose
  RenderStats whole_stats, region_stats;
  const Image whole = render(scene, camera, Lighting{}, settings, &whole_stats);
  EXPECT_EQ(whole_stats.bvh_quality, BvhQuality::kLow);
  settings.region = {8, 4, 20, 30};  // 312 rays of its own: still the frame's choice
  const Image region = render(scene, camera, Lighting{}, settings, &region_stats);
  EXPECT_EQ(region_stats.bvh_quality, BvhQuality::kLow);
  EXPECT_EQ(pixels_unlike_the_whole(region, whole), 0u);
  // Four times the samples and shadow and sky rays: 12 x 2.5 rays per triangle, MEDIUM.
  static_assert(12 * 2.5 > kLowBreakEvenLoose && 2.5 < kLowBreakEvenLoose);
  settings.region = {};
  settings.samples_per_axis = 2;
  settings.shadows = true;
  settings.sky_samples = 1;
  render(scene, camera, Lighting{}, settings, &whole_stats);
  EXPECT_EQ(whole_stats.bvh_quality, BvhQuality::kMedium);
}

// The qualities trace the same surfaces: the tree changes only which of two surfaces at exactly
// the same distance a ray meets first, and these loose triangles share no edge, so the images
// are the same (a tolerance of 1e-3 leaves room for a tie on the floor's diagonal).
TEST(Determinism, BvhQualitiesSeeTheSameSurfaces) {
  const Scene scene = cluttered_scene();
  RenderSettings settings;
  settings.samples_per_axis = 3;
  settings.sky_samples = 1;
  settings.bvh_quality = BvhQuality::kLow;
  const Image low = render(scene, test_camera(), Lighting{}, settings);
  settings.bvh_quality = BvhQuality::kMedium;
  const Image medium = render(scene, test_camera(), Lighting{}, settings);
  ASSERT_EQ(low.object_id.size(), medium.object_id.size());
  size_t same_object = 0;
  double largest = 0;
  for (size_t p = 0; p < low.object_id.size(); ++p) same_object += low.object_id[p] == medium.object_id[p];
  for (size_t i = 0; i < low.rgb.size(); ++i) {
    largest = std::max(largest, static_cast<double>(std::abs(low.rgb[i] - medium.rgb[i])));
  }
  EXPECT_EQ(same_object, low.object_id.size());
  EXPECT_LT(largest, 1e-3);
}

}  // namespace
}  // namespace thicket::render
