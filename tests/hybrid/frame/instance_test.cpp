// Scene instances: the transform each one reads to, the image an instance gives against the same
// object placed directly, per-instance planning, and sharing simplified copies by level.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "../small_scene.h"

#include "hybrid/frame/scene_json.h"
#include "hybrid/input_error.h"
#include "hybrid/frame/frame_plan.h"
#include "hybrid/frame/pipeline.h"
#include "hybrid/frame/scene.h"
#include "render/compare.h"
#include "render/instance.h"

namespace thicket::hybrid {
namespace {

std::array<float, 3> apply(const std::array<float, 12>& m, const std::array<float, 3>& p) {
  return render::transform_point(m, p.data());
}

nlohmann::json scene_with(const nlohmann::json& instances) {
  return {{"objects", {{{"name", "shrub"}, {"generator", {{"type", "sagebrush"}, {"leaves", 500}}}}}},
          {"instances", instances}};
}

std::string parse_error(const nlohmann::json& j) {
  try {
    parse_scene(j, "forest.json", ".");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Instances, PositionRotationScaleComposeAsTranslateRotateScale) {
  const SceneDescription s = parse_scene(
      scene_with({{{"object", "shrub"}, {"position", {1, 2, 3}}, {"rotation", {0, 90, 0}}, {"scale", 2}},
                  {{"object", "shrub"}, {"transform", {1, 0, 0, 5, 0, 1, 0, 0, 0, 0, 1, -5}}}}),
      "forest.json", ".");
  ASSERT_EQ(s.instances.size(), 2u);
  EXPECT_EQ(s.instances[0].object, 0u);
  EXPECT_EQ(s.instances[0].name, "instance0");
  // x turned 90 degrees about y goes to -z: (1, 0, 0) -> scale 2 -> (0, 0, -2) -> + (1, 2, 3).
  const auto p = apply(s.instances[0].transform, {1, 0, 0});
  EXPECT_NEAR(p[0], 1.f, 1e-6f);
  EXPECT_NEAR(p[1], 2.f, 1e-6f);
  EXPECT_NEAR(p[2], 1.f, 1e-6f);
  const auto up = apply(s.instances[0].transform, {0, 1, 0});
  EXPECT_NEAR(up[1], 4.f, 1e-6f);
  const auto q = apply(s.instances[1].transform, {1, 1, 1});
  EXPECT_FLOAT_EQ(q[0], 6.f);
  EXPECT_FLOAT_EQ(q[2], -4.f);
  EXPECT_TRUE(s.is_prototype(0));
  // A written scene reads back to the same transforms.
  const SceneDescription again = parse_scene(to_json(s), "again.json", ".");
  ASSERT_EQ(again.instances.size(), 2u);
  for (int k = 0; k < 12; ++k) {
    EXPECT_NEAR(again.instances[0].transform[k], s.instances[0].transform[k], 1e-6f);
  }
}

TEST(Instances, BadInstancesNameTheKey) {
  EXPECT_NE(parse_error(scene_with({{{"object", "shrubb"}}})).find("instances[0].object names no object"),
            std::string::npos);
  EXPECT_NE(parse_error(scene_with({{{"position", {0, 0, 0}}}})).find("instances[0].object must name"),
            std::string::npos);
  EXPECT_NE(parse_error(scene_with({{{"object", "shrub"}, {"transform", {1, 0, 0}}}}))
                .find("instances[0].transform must be 12 numbers"),
            std::string::npos);
  EXPECT_NE(parse_error(scene_with({{{"object", "shrub"},
                                     {"transform", {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0}},
                                     {"scale", 2}}}))
                .find("cannot be combined"),
            std::string::npos);
  EXPECT_NE(parse_error(scene_with({{{"object", "shrub"}, {"scale", {1, 0, 1}}}})).find("singular"),
            std::string::npos);
  EXPECT_NE(parse_error(scene_with({{{"object", "shrub"}, {"positon", {0, 0, 0}}}}))
                .find("unknown key 'instances[0].positon' (did you mean 'position'?)"),
            std::string::npos);
}

// The demo plant and rock, small; rendered without simplification so geometry is exact.
SceneDescription plant_and_rock() {
  SceneDescription s = thicket::test::small_demo_scene(4.0);
  s.objects.resize(2);
  s.camera.width = 96;
  s.camera.height = 72;
  return s;
}

TEST(Instances, AnInstanceRendersAsTheObjectPlacedThere) {
  SceneDescription direct = plant_and_rock();
  direct.objects[0].position = {0.6f, 0.f, 0.4f};
  direct.objects[1].position = {-1.0f, 0.f, 0.2f};
  std::vector<PreparedObject> direct_objects = prepare_scene(direct);
  const FrameResult a = render_frame(direct_objects, direct, false);

  SceneDescription instanced = plant_and_rock();
  instanced.objects[1].position = {-1.0f, 0.f, 0.2f};
  InstanceDescription i;
  i.object = 0;
  i.transform = compose_transform({0.6f, 0.f, 0.4f}, {0, 0, 0}, {1, 1, 1});
  instanced.instances = {i};
  std::vector<PreparedObject> instanced_objects = prepare_scene(instanced);
  const FrameResult b = render_frame(instanced_objects, instanced, false);
  EXPECT_EQ(b.instances, 1u);
  EXPECT_EQ(b.instance_copies, 1u);
  EXPECT_EQ(b.triangles, a.triangles);
  ASSERT_EQ(b.plans.size(), 3u);
  EXPECT_TRUE(b.plans[0].skipped);  // the prototype itself
  EXPECT_EQ(b.plans[2].id, 2u);     // the instance's id follows the objects'
  // The same geometry traced through an Embree instance: only float rounding of the ray's
  // transform into object space differs, which moves a few leaf edges by a fraction of a pixel.
  const render::Comparison c = render::compare(a.image, b.image);
  EXPECT_LT(c.rmse, 0.01);
  size_t plant_pixels = 0, moved = 0;
  for (size_t p = 0; p < a.image.object_id.size(); ++p) {
    const bool in_a = a.image.object_id[p] == 0, in_b = b.image.object_id[p] == 2;
    plant_pixels += in_a;
    moved += in_a != in_b;
  }
  EXPECT_GT(plant_pixels, 200u);
  EXPECT_LT(moved, plant_pixels / 50);
}

TEST(Instances, EachInstanceIsPlannedByItsOwnSizeAndSharesCopiesByLevel) {
  SceneDescription s = thicket::test::small_demo_scene(6.0);
  s.objects.resize(1);  // the plant alone, as the prototype of a receding row
  s.camera.eye = {0.f, 1.f, 6.f};
  s.camera.look_at = {0.f, 0.5f, -20.f};
  // Four pairs of plants side by side at four distances; each pair stands at one distance.
  for (int row = 0; row < 4; ++row) {
    for (int side = 0; side < 2; ++side) {
      InstanceDescription i;
      i.object = 0;
      i.transform = compose_transform({side ? 0.9f : -0.9f, 0.f, -8.f * float(row)}, {0, 0, 0},
                                      {1, 1, 1});
      s.instances.push_back(i);
    }
  }
  std::vector<PreparedObject> objects = prepare_scene(s);
  const FrameResult f = render_frame(objects, s, true);
  ASSERT_EQ(f.plans.size(), 9u);
  EXPECT_EQ(f.instances, 8u);
  EXPECT_EQ(f.plans[1].name, "instance0");
  // Pairs mirror each other about the view axis: the same size on screen, the same copies; rows
  // differ. So at most two copies per row (the levels on either side of its lambda).
  EXPECT_LE(f.instance_copies, 8u);
  EXPECT_GE(f.instance_copies, 2u);
  double previous = 2.0;
  for (int row = 0; row < 4; ++row) {
    const ObjectPlan& left = f.plans[1 + 2 * row];
    const ObjectPlan& right = f.plans[2 + 2 * row];
    ASSERT_TRUE(left.aggregate && right.aggregate);
    EXPECT_EQ(left.aggregate->lambda, right.aggregate->lambda);
    EXPECT_LE(left.aggregate->lambda, previous);  // farther rows keep fewer leaves
    previous = left.aggregate->lambda;
    // The instance is drawn with the shared levels around its own lambda: the one above (at or
    // above lambda, by at most one level) first, and shows lambda on average, to within half a
    // path slot of the levels' difference.
    const ObjectPlan own = plan_object(objects[0], s.camera, s.simplification, 4, nullptr,
                                       nullptr, &s.instances[2 * row].transform);
    const double lambda = own.aggregate->lambda, level = std::exp2(1.0 / 8);
    const auto& levels = left.aggregate->shared_levels;
    ASSERT_FALSE(levels.empty());
    if (lambda < 1.0) {
      EXPECT_LE(levels.front().lambda, lambda * level * (1 + 1e-12));
      EXPECT_GE(levels.back().lambda, lambda / level * (1 - 1e-12));
    }
    double paths = 0;
    for (const auto& l : levels) paths += l.paths;
    EXPECT_NEAR(paths, 1.0, 1e-6);
    EXPECT_NEAR(left.aggregate->lambda, lambda, lambda * (level - 1) / (2 * render::kPathSlots) + 1e-9);
  }
  EXPECT_LT(f.plans.back().aggregate->lambda, 0.5);  // the far row is simplified

  // Without sharing levels, each instance gets its own copy at exactly its own lambda.
  s.simplification.instance_levels = 0;
  const FrameResult exact = render_frame(objects, s, true);
  EXPECT_EQ(exact.instance_copies, 8u);
  const ObjectPlan own = plan_object(objects[0], s.camera, s.simplification, 4, nullptr, nullptr,
                                     &s.instances.back().transform);
  EXPECT_DOUBLE_EQ(exact.plans.back().aggregate->lambda, own.aggregate->lambda);
}

// The elements an instance shows, in expectation over its camera paths: each copy it is placed
// with, weighted by the share of the paths that see it.
double shown_elements(const FramePlan& plan, size_t instance) {
  double shown = 0, share = 0;
  for (const InstanceGroup& g : plan.groups) {
    for (size_t m = 0; m < g.members.size(); ++m) {
      if (g.members[m] != instance) continue;
      const double w = double(g.member_paths[m].end) - double(g.member_paths[m].begin);
      shown += w * double(g.plan.aggregate->elements_read);
      share += w;
    }
  }
  EXPECT_NEAR(share, 1.0, 1e-6);  // the shares of one instance's copies make up every path
  return shown;
}

// An instance receding in 400 small steps (b falls by 0.58 % a step, 0.08 of a level's 9 %):
// blended between the shared levels, what it shows changes by at most a path slot's share of a
// level (9 % / 8 = 1.1 %) plus the step's own 0.6 %, never a whole level at once; rounded up to
// one level (a static export's plan) it jumps by a level's 9 % wherever it crosses one.
TEST(Instances, AChangeOfSharedLevelChangesAShareOfThePathsNotEveryElement) {
  SceneDescription s = thicket::test::small_demo_scene(6.0);
  s.objects.resize(1);
  s.simplification.transition = 0;  // the kept count is then lambda N exactly (no band)
  s.objects[0].get<SagebrushSettings>()->leaves = 40000;  // lambda N > 1,000 down to b = 0.025
  InstanceDescription i;
  i.object = 0;
  s.instances = {i};
  std::vector<PreparedObject> objects = prepare_scene(s);
  const double n = double(objects[0].element_count());
  double largest_blended = 0, largest_rounded = 0, worst_mean = 0;
  double previous_blended = -1, previous_rounded = -1;
  for (int step = 0; step < 400; ++step) {
    const float z = -8.f * std::pow(1.0058f, float(step));  // b falls about as 1/distance
    s.instances[0].transform = compose_transform({0.f, 0.f, z}, {0, 0, 0}, {1, 1, 1});
    const FramePlan blended = plan_frame(objects, s, true);
    const FramePlan rounded = plan_frame(objects, s, true, 0, LevelChange::kRoundedUp);
    const double b = shown_elements(blended, 0), r = shown_elements(rounded, 0);
    const ObjectPlan own = plan_object(objects[0], s.camera, blended.settings[0], 4, nullptr,
                                       nullptr, &s.instances[0].transform);
    if (own.aggregate->lambda < 1.0 && own.aggregate->lambda * n > 1000) {
      // On average the blend shows the instance's own lambda N, to within half a path slot of
      // a level (9 % / 16) and one element's rounding.
      worst_mean = std::max(worst_mean, std::abs(b / (own.aggregate->lambda * n) - 1.0));
      if (previous_blended > 0) {
        largest_blended = std::max(largest_blended, std::abs(b / previous_blended - 1.0));
        largest_rounded = std::max(largest_rounded, std::abs(r / previous_rounded - 1.0));
      }
    }
    previous_blended = b, previous_rounded = r;
  }
  std::printf("largest step: %.4f blended, %.4f rounded up; mean off by %.4f\n", largest_blended,
              largest_rounded, worst_mean);
  const double level = std::exp2(1.0 / s.simplification.instance_levels) - 1.0;  // 0.09
  EXPECT_LT(largest_blended, level / render::kPathSlots + 0.006 + 0.002);
  EXPECT_GT(largest_rounded, 0.8 * level);
  EXPECT_LT(worst_mean, level / (2 * render::kPathSlots) + 0.002);
}

TEST(Instances, InstancesOutOfViewWithoutShadowAreSkipped) {
  SceneDescription s = thicket::test::small_demo_scene(4.0);
  s.objects.resize(1);
  s.lighting.sun_direction = {0.f, 1.f, 0.f};  // the sun overhead: shadows fall straight down
  InstanceDescription seen, behind;
  seen.object = behind.object = 0;
  behind.transform = compose_transform({0.f, 0.f, 60.f}, {0, 0, 0}, {1, 1, 1});  // behind the eye
  s.instances = {seen, behind};
  std::vector<PreparedObject> objects = prepare_scene(s);
  const FrameResult f = render_frame(objects, s, true);
  ASSERT_EQ(f.plans.size(), 3u);
  EXPECT_FALSE(f.plans[1].skipped);
  EXPECT_TRUE(f.plans[2].skipped);
  EXPECT_EQ(f.instances, 1u);
}

}  // namespace
}  // namespace thicket::hybrid
