// Nothing runs that a scene does not need.
#include "hybrid/frame/pipeline.h"

#include <gtest/gtest.h>

#include "../small_scene.h"

#include "bench/demo.h"
#include "hybrid/input_error.h"
#include "stochastic/element_file.h"
#include "stochastic/transition.h"

namespace thicket::hybrid {
namespace {

SceneDescription small_scene(double distance) {
  SceneDescription s = thicket::test::small_demo_scene(distance);
  s.objects[0].get<SagebrushSettings>()->leaves = 3000;
  s.objects[1].get<RockSettings>()->segments = 96;
  s.objects[1].get<RockSettings>()->rings = 64;
  s.objects[2].get<TerrainSettings>()->resolution = 64;
  s.camera.width = 64;
  s.camera.height = 48;
  s.render.samples_per_axis = 1;
  return s;
}

TEST(Pipeline, SceneWithoutAggregatesNeverTouchesTheStochasticPath) {
  SceneDescription s = small_scene(40.0);
  s.objects.erase(s.objects.begin());  // rock and terrain only
  std::vector<PreparedObject> objects = prepare_scene(s);
  const FrameResult f = render_frame(objects, s, true);
  EXPECT_EQ(f.stochastic_objects, 0u);
  for (const ObjectPlan& p : f.plans) EXPECT_FALSE(p.aggregate);
}

TEST(Pipeline, MeshLargeOnScreenIsNotDecimatedAndFarOneIs) {
  SceneDescription near = small_scene(1.0);
  near.objects = {near.objects[1]};  // the rock alone, filling the view
  near.camera.look_at = {-1.2f, 0.3f, -0.3f};
  near.camera.eye = {-1.2f, 0.6f, 1.0f};
  // 320 x 240 pixels: the rock's 12,096 faces are fewer than its budget of half a face per pixel
  // of its projected area, so it needs them all.
  near.camera.width = 320;
  near.camera.height = 240;
  std::vector<PreparedObject> objects = prepare_scene(near);
  const FrameResult close = render_frame(objects, near, true);
  EXPECT_EQ(close.decimated_objects, 0u);
  EXPECT_EQ(objects[0].progressive, nullptr);  // no decimation ran at all
  EXPECT_EQ(close.triangles, objects[0].mesh.face_count());

  SceneDescription far = near;
  far.camera.eye = {-1.2f, 10.f, 200.f};
  const FrameResult distant = render_frame(objects, far, true);
  EXPECT_EQ(distant.decimated_objects, 1u);
  EXPECT_LT(distant.triangles, objects[0].mesh.face_count() / 4);
}

TEST(Pipeline, UnsimplifiedRenderReadsEverything) {
  SceneDescription s = small_scene(120.0);
  std::vector<PreparedObject> objects = prepare_scene(s);
  const FrameResult full = render_frame(objects, s, false);
  const FrameResult simple = render_frame(objects, s, true);
  EXPECT_EQ(full.plans[0].aggregate->elements_read, 3000u);
  EXPECT_LT(simple.plans[0].aggregate->elements_read, 3000u);
  EXPECT_EQ(simple.plans[0].aggregate->elements_read,
            stochastic::TransitionBand(simple.plans[0].aggregate->lambda, 0.1).elements_read(3000));
}

}  // namespace
}  // namespace thicket::hybrid

namespace thicket::hybrid {
namespace {

TEST(Pipeline, MemoryBudgetIsRespectedBySimplifyingHarderOrRefused) {
  SceneDescription s = small_scene(3.0);  // near: nothing needs simplifying for its size
  s.objects[0].get<SagebrushSettings>()->leaves = 40000;
  std::vector<PreparedObject> objects = prepare_scene(s);
  const FrameResult unlimited = render_frame(objects, s, true);
  EXPECT_EQ(unlimited.detail_scale, 1.0);
  const size_t budget = unlimited.scene_bytes / 3;
  const FrameResult limited = render_frame(objects, s, true, budget);
  EXPECT_LT(limited.detail_scale, 1.0);
  // The promise: what Embree and the geometry buffers really took stays within the budget.
  EXPECT_LE(limited.scene_bytes, budget);
  EXPECT_LT(limited.triangles, unlimited.triangles);
  EXPECT_NE(limited.plans[0].aggregate->decision.find("memory budget"), std::string::npos);
  // A budget below the coarsest plan (one leaf, 64-face meshes) is refused, with the need.
  try {
    render_frame(objects, s, true, 1000);
    FAIL() << "a 1000-byte budget was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("at its coarsest, more than the memory budget"),
              std::string::npos);
  }
}

}  // namespace
}  // namespace thicket::hybrid

namespace thicket::hybrid {
namespace {

TEST(Pipeline, LambdaChannelShowsEachPixelsDetailLevel) {
  SceneDescription s = small_scene(20.0);
  s.objects.resize(1);  // the plant alone: every covered pixel is plant
  s.camera.width = 160;
  s.camera.height = 120;
  s.camera.eye = {3.f, 2.f, 9.f};  // the plant ~60 px across, at b < 1
  std::vector<PreparedObject> objects = prepare_scene(s);
  const FrameResult f = render_frame(objects, s, true);
  const double lambda = f.plans[0].aggregate->lambda;
  ASSERT_LT(lambda, 1.0);
  size_t checked = 0;
  for (size_t i = 0; i < f.image.alpha.size(); ++i) {
    if (f.image.alpha[i] > 0.f) {  // every hit is the plant: the average of its hits is lambda
      EXPECT_FLOAT_EQ(f.image.lambda[i], static_cast<float>(lambda));
      ++checked;
    }
  }
  EXPECT_GT(checked, 10u);
}

}  // namespace
}  // namespace thicket::hybrid

namespace thicket::hybrid {
namespace {

TEST(Pipeline, ElementFileObjectsReadOnlyThePrefixEachFrameNeeds) {
  // Pack the plant (elements in priority order, with its statistics) and use it from a scene.
  // Its statistics are the scene import's (with the escape weights it measures by default), so
  // that the frame from the file can be compared with the in-memory one.
  SceneDescription s = small_scene(60.0);
  s.objects[0].get<SagebrushSettings>()->leaves = 20000;
  const SceneDescription in_memory = s;
  std::vector<PreparedObject> memory_objects = prepare_scene(in_memory);
  ASSERT_FALSE(memory_objects[0].statistics.escape_weights.empty());
  const std::string path = testing::TempDir() + "/pipeline_plant.elements";
  stochastic::ElementFileSettings chunks;
  chunks.chunk_elements = 256;
  stochastic::write_element_file(path, memory_objects[0].aggregate, memory_objects[0].statistics,
                                 chunks);
  s.objects[0].source = ElementsSource{path};
  std::vector<PreparedObject> objects = prepare_scene(s);
  ASSERT_TRUE(objects[0].element_file);
  EXPECT_EQ(objects[0].element_file->counters().elements_verified, 0u);  // nothing read at import

  const FrameResult far = render_frame(objects, s, true);
  const AggregatePlan& a = *far.plans[0].aggregate;
  ASSERT_LT(a.lambda, 0.5);
  // What was read is the (lambda + t) N prefix rounded up to whole 256-element chunks (with
  // occluders, off by default, their far end too: tests/hybrid/frame/occluders_test.cpp).
  ASSERT_EQ(a.occluder_elements, 0u);
  const size_t verified = objects[0].element_file->counters().elements_verified;
  EXPECT_EQ(verified, std::min<size_t>(20000, (a.elements_read + 255) / 256 * 256));
  EXPECT_LT(verified, 20000u);
  // And the frame is the same as from the in-memory aggregate.
  EXPECT_EQ(render_frame(memory_objects, in_memory, true).image.rgb, far.image.rgb);
}

// elements_per_pixel is measured on the frame: the kept elements over the pixels whose object id
// is the aggregate's. Unsimplified, elements times pixels gives back N; and the pixels are the
// image's, so they shrink as the plant recedes (about as 1/distance^2).
TEST(Pipeline, ElementsPerPixelIsMeasuredFromTheRenderedObjectIds) {
  size_t pixels_near = 0, pixels_far = 0;
  for (double distance : {6.0, 12.0}) {
    SceneDescription s = small_scene(distance);
    s.camera.width = 160, s.camera.height = 120;
    std::vector<PreparedObject> objects = prepare_scene(s);
    const FrameResult f = render_frame(objects, s, /*simplify=*/false);
    const AggregatePlan& a = *f.plans.at(0).aggregate;
    size_t showing = 0;
    for (uint32_t id : f.image.object_id) showing += id == f.plans[0].id;
    ASSERT_GT(showing, 20u);
    EXPECT_EQ(a.covered_pixels, showing);
    EXPECT_EQ(a.elements_rendered, a.elements);
    EXPECT_NEAR(a.elements_per_pixel * double(showing), double(a.elements), 1e-6 * a.elements);
    (distance < 10 ? pixels_near : pixels_far) = showing;
  }
  // Twice as far: a quarter of the pixels, within the jaggedness of a small silhouette.
  EXPECT_NEAR(double(pixels_far) / double(pixels_near), 0.25, 0.08);
}

TEST(Pipeline, SmallMemoryBudgetsAreMetAsMeasuredNotOnlyAsEstimated) {
  // Small frames are where the per-primitive estimate missed most (Embree's fixed costs):
  // 17 % over 2 MB and 74 % over 64 KB before frames were measured and planned again.
  SceneDescription s = small_scene(3.0);
  s.objects[0].get<SagebrushSettings>()->leaves = 40000;
  std::vector<PreparedObject> objects = prepare_scene(s);
  for (const size_t budget : {size_t{2} << 20, size_t{64} << 10}) {
    try {
      const FrameResult limited = render_frame(objects, s, true, budget);
      EXPECT_LE(limited.scene_bytes, budget) << budget;
    } catch (const InputError& e) {
      // Refused is allowed, saying why.
      EXPECT_NE(std::string(e.what()).find("memory budget"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace thicket::hybrid
