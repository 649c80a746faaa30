// The occluder set through the frame pipeline (SimplificationSettings::occluders,
// stochastic/occluders.h): built when the kept set leaves room, seen by shadow and sky rays only
// (a camera-only frame is the same with and without it), disjoint from the kept elements, read
// from the far end of an element file, and planned into the memory estimate.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "../small_scene.h"
#include "hybrid/frame/frame_plan.h"
#include "hybrid/frame/pipeline.h"
#include "hybrid/frame/simplify_object.h"
#include "render/ray_visibility.h"
#include "stochastic/coverage_table.h"
#include "stochastic/element_file.h"
#include "stochastic/occluders.h"

namespace thicket::hybrid {
namespace {

// The small demo plant alone on its terrain, far enough for lambda well below 0.4.
SceneDescription plant_scene(double distance, bool occluders) {
  SceneDescription s = thicket::test::small_demo_scene(distance);
  s.objects = {s.objects[0], s.objects[2]};
  s.camera.width = 128;
  s.camera.height = 96;
  s.simplification.occluders = occluders;
  return s;
}

const AggregatePlan& plant(const FrameResult& f) { return *f.plans.at(0).aggregate; }

TEST(Occluders, BuiltForAFarAggregateWithTheShareOfItsLambda) {
  SceneDescription s = plant_scene(25.0, true);
  std::vector<PreparedObject> objects = prepare_scene(s);
  const FrameResult f = render_frame(objects, s, true);
  const AggregatePlan& a = plant(f);
  ASSERT_LT(a.lambda, 0.3);
  // The share is the plant's own, measured when it was prepared (occluder_calibration.h).
  ASSERT_EQ(objects[0].statistics.kept_shares.size(), size_t(stochastic::kCoverageLevels));
  const double share = stochastic::calibrated_share(objects[0].statistics.kept_shares, a.lambda);
  EXPECT_EQ(a.occluder_elements,
            stochastic::occluder_elements_read(a.elements, a.lambda, s.simplification.transition,
                                               share));
  const int slots = static_cast<int>(std::lround(
      stochastic::occluder_level(a.lambda, s.simplification.transition, 0.0, share).weight *
      render::kSecondarySlots));
  EXPECT_DOUBLE_EQ(a.occluder_weight, double(slots) / render::kSecondarySlots);
  // The kept set and the occluders together never hold more elements than the aggregate.
  EXPECT_LE(a.elements_read + a.occluder_elements, a.elements);

  // Off: none, and the same kept elements.
  SceneDescription off = plant_scene(25.0, false);
  const FrameResult g = render_frame(objects, off, true);
  EXPECT_EQ(plant(g).occluder_elements, 0u);
  EXPECT_EQ(plant(g).occluder_weight, 0.0);
  EXPECT_EQ(plant(g).elements_rendered, a.elements_rendered);
  // Unsimplified: nothing to stand in for.
  const FrameResult full = render_frame(objects, s, false);
  EXPECT_EQ(plant(full).occluder_elements, 0u);
}

TEST(Occluders, CameraRaysNeverSeeThem) {
  // Without shadow and sky rays there are none to make, and the frame is exactly the frame
  // without occluders. With shadows the images differ (the occluders shadow for their share of
  // the rays) but every camera ray hits what it hit without them: the same object ids and
  // coverage.
  SceneDescription on = plant_scene(25.0, true), off = plant_scene(25.0, false);
  for (SceneDescription* s : {&on, &off}) {
    s->render.shadows = false;
    s->render.sky_samples = 0;
  }
  std::vector<PreparedObject> objects = prepare_scene(on);
  const FrameResult a = render_frame(objects, on, true), b = render_frame(objects, off, true);
  // A frame without secondary rays makes no occluders at all.
  EXPECT_EQ(plant(a).occluder_elements, 0u);
  EXPECT_EQ(a.render_stats.geometry_bytes, b.render_stats.geometry_bytes);
  EXPECT_EQ(a.image.rgb, b.image.rgb);
  EXPECT_EQ(a.image.object_id, b.image.object_id);
  EXPECT_EQ(a.image.alpha, b.image.alpha);
  on.render.shadows = off.render.shadows = true;
  const FrameResult c = render_frame(objects, on, true), d = render_frame(objects, off, true);
  ASSERT_GT(plant(c).occluder_elements, 0u);
  EXPECT_NE(c.image.rgb, d.image.rgb);
  EXPECT_EQ(c.image.object_id, d.image.object_id);
  EXPECT_EQ(c.image.alpha, d.image.alpha);
  EXPECT_EQ(c.image.depth, d.image.depth);
}

TEST(Occluders, ExportsHoldTheObjectsGeometryOnly) {
  SceneDescription s = plant_scene(25.0, true);
  std::vector<PreparedObject> objects = prepare_scene(s);
  const FramePlan plan = plan_frame(objects, s, true);
  const SimplifiedObject with = simplify_as_planned(objects[0], plan.objects[0], plan.settings[0]);
  ASSERT_EQ(with.occluders.size(), 1u);
  EXPECT_EQ(with.occluders[0].kind, SimplifiedPart::Kind::kOccluders);
  EXPECT_GT(with.occluders[0].occluder_slots, 0);
  ASSERT_EQ(with.parts.size(), 1u);
  EXPECT_EQ(with.parts[0].occluder_slots, with.occluders[0].occluder_slots);
  SimplificationSettings off = plan.settings[0];
  off.occluders = false;
  const SimplifiedObject without = simplify_as_planned(objects[0], plan.objects[0], off);
  EXPECT_TRUE(without.occluders.empty());
  EXPECT_EQ(without.parts[0].positions, with.parts[0].positions);
  EXPECT_EQ(without.parts[0].indices, with.parts[0].indices);
}

TEST(Occluders, AnElementFileReadsItsPrefixAndItsFarEndOnly) {
  // The plant packed into an element file: a far frame verifies the chunks of the kept prefix
  // and of the occluders' far end, never the middle.
  SceneDescription s = plant_scene(25.0, true);
  s.objects[0].get<SagebrushSettings>()->leaves = 60000;
  std::vector<PreparedObject> generated = prepare_scene(s);
  const std::string path = ::testing::TempDir() + "/occluders_plant.thkel";
  stochastic::write_element_file(path, generated[0].aggregate, generated[0].statistics);
  SceneDescription from_file = s;
  from_file.objects[0].source = ElementsSource{path};
  std::vector<PreparedObject> objects = prepare_scene(from_file);
  const FrameResult f = render_frame(objects, from_file, true);
  const AggregatePlan& a = plant(f);
  ASSERT_GT(a.occluder_elements, 0u);
  const size_t chunk = objects[0].element_file->chunk_elements();
  const size_t verified = objects[0].element_file->counters().elements_verified;
  EXPECT_LE(verified, a.elements_read + a.occluder_elements + 3 * chunk);
  EXPECT_LT(verified, a.elements / 2);
}

TEST(Occluders, PlannedIntoTheMemoryEstimate) {
  SceneDescription on = plant_scene(25.0, true), off = plant_scene(25.0, false);
  std::vector<PreparedObject> objects = prepare_scene(on);
  const FramePlan with = plan_frame(objects, on, true), without = plan_frame(objects, off, true);
  ASSERT_GT(with.objects[0].aggregate->occluder_elements, 0u);
  EXPECT_GT(estimate_frame_bytes(objects, with.objects),
            estimate_frame_bytes(objects, without.objects));
}

TEST(Occluders, CurvesAloneGetNone) {
  // Hair and grass blades measured no better with occluders (bench/fidelity-causes.md): an
  // aggregate of curves alone keeps its kept curves as its own occluders.
  SceneDescription s = thicket::test::small_demo_scene(40.0);
  ObjectDescription grass;
  grass.name = "grass";
  GrassSettings g;
  g.blades = 20000;
  g.patches = 3;
  grass.source = g;
  s.objects = {grass, s.objects[2]};
  s.simplification.occluders = true;
  std::vector<PreparedObject> objects = prepare_scene(s);
  ASSERT_FALSE(objects[0].has_triangle_elements());
  const FramePlan plan = plan_frame(objects, s, true);
  ASSERT_TRUE(plan.objects[0].aggregate->simplified);
  EXPECT_EQ(plan.objects[0].aggregate->occluder_elements, 0u);
  const SimplifiedObject simplified =
      simplify_as_planned(objects[0], plan.objects[0], plan.settings[0]);
  EXPECT_TRUE(simplified.occluders.empty());
  for (const SimplifiedPart& part : simplified.parts) EXPECT_EQ(part.occluder_slots, 0);
}

TEST(Occluders, PatchedLeavesGetTheirsPatchByPatch) {
  // The plant's leaves split into 4 patches (each a random subset in random order, as a patch
  // must be): every patch plans its own lambda, and its occluders come in groups of equal share
  // of the secondary rays, one kept part and one occluder part per group.
  SceneDescription s = plant_scene(8.0, true);
  s.objects[0].get<SagebrushSettings>()->leaves = 20000;
  std::vector<PreparedObject> objects = prepare_scene(s);
  PreparedObject& o = objects[0];
  const size_t n = o.aggregate.element_count();
  o.patch_offsets = {0, uint32_t(n / 4), uint32_t(n / 2), uint32_t(3 * n / 4), uint32_t(n)};
  o.patch_bounds.assign(4, Box::empty());
  for (size_t p = 0; p < 4; ++p) {
    for (uint32_t e = o.patch_offsets[p]; e < o.patch_offsets[p + 1]; ++e) {
      for (uint32_t v = o.aggregate.vertex_offsets[e]; v < o.aggregate.vertex_offsets[e + 1]; ++v) {
        const float* q = &o.aggregate.positions[3 * size_t{v}];
        o.patch_bounds[p].extend(std::array<float, 3>{q[0], q[1], q[2]});
      }
    }
  }
  o.patch_blend = stochastic::patch_blend_of(o.aggregate, o.patch_offsets);
  const FramePlan plan = plan_frame(objects, s, true);
  const AggregatePlan& planned = *plan.objects[0].aggregate;
  ASSERT_EQ(planned.patches.size(), 4u);
  ASSERT_LT(planned.patch_lambda_max, 0.5);
  const SimplifiedObject simplified =
      simplify_as_planned(o, plan.objects[0], plan.settings[0]);
  ASSERT_FALSE(simplified.occluders.empty());
  EXPECT_EQ(simplified.occluders.size(), simplified.parts.size());
  size_t occluder_triangles = 0;
  for (size_t k = 0; k < simplified.occluders.size(); ++k) {
    EXPECT_EQ(simplified.occluders[k].occluder_slots, simplified.parts[k].occluder_slots);
    EXPECT_GT(simplified.occluders[k].occluder_slots, 0);
    occluder_triangles += simplified.occluders[k].indices.size() / 3;
  }
  EXPECT_GT(occluder_triangles, 0u);
  const AggregatePlan& a = *simplified.plan.aggregate;
  EXPECT_GT(a.occluder_weight, 0.0);
  EXPECT_LE(a.occluder_elements, planned.occluder_elements);  // the plan's bound holds
  EXPECT_LE(a.elements_read + a.occluder_elements, n);
}

}  // namespace
}  // namespace thicket::hybrid
