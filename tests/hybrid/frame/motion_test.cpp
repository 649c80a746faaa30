// Object motion (MotionDescription): the placement at the end of the frame, scene keys, the blur
// it gives the planner (per patch: a spinning creature's fast parts keep fewer hairs), and the
// smear it renders.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "hybrid/frame/scene_json.h"
#include "hybrid/input_error.h"
#include "hybrid/frame/pipeline.h"
#include "hybrid/frame/planner.h"
#include "hybrid/frame/scene.h"
#include "render/instance.h"

namespace thicket::hybrid {
namespace {

std::array<float, 3> apply(const std::array<float, 12>& m, const std::array<float, 3>& p) {
  return render::transform_point(m, p.data());
}

TEST(Motion, EndTransformTurnsAboutThePivotThenMoves) {
  MotionDescription m;
  m.velocity = {0.f, 1.f, 0.f};
  m.spin = {0.f, 90.f, 0.f};
  const std::array<float, 3> pivot{1.f, 0.f, 0.f};
  const auto end = m.end_transform(render::kIdentityTransform, pivot);
  // The pivot only moves by the velocity; (2, 0, 0), one unit out along x, turns to -z (a turn
  // about y takes x to -z, as compose_transform's rotation does).
  const auto p = apply(end, pivot);
  EXPECT_NEAR(p[0], 1.f, 1e-6f);
  EXPECT_NEAR(p[1], 1.f, 1e-6f);
  EXPECT_NEAR(p[2], 0.f, 1e-6f);
  const auto q = apply(end, {2.f, 0.f, 0.f});
  EXPECT_NEAR(q[0], 1.f, 1e-6f);
  EXPECT_NEAR(q[1], 1.f, 1e-6f);
  EXPECT_NEAR(q[2], -1.f, 1e-6f);
  // After a placement: the placed geometry turns about the pivot in world space.
  const std::array<float, 12> start = compose_transform({5.f, 0.f, 0.f}, {0, 0, 0}, {2, 2, 2});
  const auto moved = m.end_transform(start, {5.f, 0.f, 0.f});
  const auto r = apply(moved, {1.f, 0.f, 0.f});  // at (7, 0, 0) at frame time 0
  EXPECT_NEAR(r[0], 5.f, 1e-5f);
  EXPECT_NEAR(r[1], 1.f, 1e-5f);
  EXPECT_NEAR(r[2], -2.f, 1e-5f);
  EXPECT_FALSE(MotionDescription{}.moves());
  EXPECT_TRUE(m.moves());
}

nlohmann::json moving_scene(const nlohmann::json& motion) {
  return {{"camera", {{"shutter", {0, 1}}}},
          {"objects",
           {{{"name", "rock"}, {"generator", {{"type", "rock"}}}, {"motion", motion}},
            {{"name", "shrub"}, {"generator", {{"type", "sagebrush"}, {"leaves", 300}}}}}},
          {"instances", {{{"object", "shrub"}, {"position", {3, 0, 0}}, {"motion", motion}}}}};
}

TEST(Motion, SceneKeysAreCheckedAndWrittenBack) {
  const SceneDescription s =
      parse_scene(moving_scene({{"velocity", {1, 0, 0}}, {"spin", {0, 10, 0}}}), "m.json", ".");
  EXPECT_TRUE(s.objects[0].motion.moves());
  EXPECT_FLOAT_EQ(s.objects[0].motion.spin[1], 10.f);
  ASSERT_TRUE(s.instances[0].transform_end());
  // The instance turns about its own position, (3, 0, 0): it stays there, plus the velocity.
  const auto p = apply(*s.instances[0].transform_end(), {0.f, 0.f, 0.f});
  EXPECT_NEAR(p[0], 4.f, 1e-6f);
  EXPECT_TRUE(s.motion_blurs());
  const SceneDescription again = parse_scene(to_json(s), "again.json", ".");
  EXPECT_FLOAT_EQ(again.objects[0].motion.velocity[0], 1.f);
  EXPECT_FLOAT_EQ(again.instances[0].motion.spin[1], 10.f);
  // A closed shutter blurs nothing, whatever moves.
  nlohmann::json closed = moving_scene({{"velocity", {1, 0, 0}}});
  closed["camera"].erase("shutter");
  EXPECT_FALSE(parse_scene(closed, "c.json", ".").motion_blurs());

  const auto error = [](const nlohmann::json& motion) {
    try {
      parse_scene(moving_scene(motion), "m.json", ".");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error({{"velocity", {1, 0}}}).find("objects[0].motion.velocity"), std::string::npos);
  EXPECT_NE(error({{"spinn", {1, 0, 0}}}).find("unknown key 'objects[0].motion.spinn'"),
            std::string::npos)
      << error({{"spinn", {1, 0, 0}}});
}

// The furball (hairs in rings of patches from head to tail along z) spinning by 8 degrees per
// frame about the vertical axis through its centre, the shutter open over the frame.
SceneDescription spinning_furball(int width, int height, uint32_t hairs) {
  SceneDescription s;
  s.source = "<test>";
  s.camera.width = width;
  s.camera.height = height;
  s.camera.eye = {0.f, 0.4f, 3.f};
  s.camera.look_at = {0.f, 0.25f, 0.f};
  s.lens.shutter_close = 1.f;
  ObjectDescription fur;
  fur.name = "fur";
  FurballSettings f;
  f.hairs = hairs;
  fur.source = f;
  fur.motion.spin = {0.f, 8.f, 0.f};
  s.objects = {fur};
  return s;
}

// The spinning furball's head and tail move fastest, its middle slowest.
TEST(Motion, ASpinningCreaturesFastPatchesKeepFewerHairs) {
  SceneDescription s = spinning_furball(160, 120, 20000);
  const FurballSettings f = *s.objects[0].get<FurballSettings>();
  ASSERT_TRUE(s.motion_blurs());
  std::vector<PreparedObject> objects = prepare_scene(s);
  ASSERT_TRUE(objects[0].motion);
  render::ThinLensCamera lens;
  lens.pinhole = s.camera;
  lens.shutter_close = 1.f;
  const ObjectPlan spinning = plan_object(objects[0], s.camera, s.simplification, 16, nullptr, &lens);
  objects[0].motion.reset();
  const ObjectPlan still = plan_object(objects[0], s.camera, s.simplification, 16, nullptr, &lens);
  ASSERT_TRUE(spinning.aggregate && still.aggregate);
  const auto& a = spinning.aggregate->patches;
  const auto& b = still.aggregate->patches;
  ASSERT_EQ(a.size(), size_t{f.rings} * f.segments);
  // Mean lambda of a ring of patches (rings run from head to tail).
  const auto ring = [&](const std::vector<stochastic::PatchLevel>& levels, uint32_t r) {
    double sum = 0;
    for (uint32_t k = 0; k < f.segments; ++k) sum += levels[r * f.segments + k].lambda;
    return sum / f.segments;
  };
  const double ends = 0.5 * (ring(a, 0) + ring(a, f.rings - 1));
  const double middle = 0.5 * (ring(a, f.rings / 2 - 1) + ring(a, f.rings / 2));
  // The head and tail are 1.4 radii from the axis, the middle ring's patches 0 to 1 radius:
  // more blur, fewer hairs. Still, every patch keeps its own size's lambda.
  EXPECT_LT(ends, 0.8 * middle);
  for (size_t p = 0; p < a.size(); ++p) EXPECT_LE(a[p].lambda, b[p].lambda + 1e-12) << p;
  EXPECT_LT(spinning.aggregate->elements_read, still.aggregate->elements_read);
}

// A spinning, blended, per-patch creature gives the same image on one thread as on two.
TEST(Motion, ASpinningCreatureRendersTheSameOnAnyThreadCount) {
  SceneDescription s = spinning_furball(48, 36, 5000);
  s.render.samples_per_axis = 2;
  std::vector<PreparedObject> objects = prepare_scene(s);
  s.render.threads = 1;
  const FrameResult one = render_frame(objects, s, true);
  s.render.threads = 2;
  const FrameResult two = render_frame(objects, s, true);
  EXPECT_LT(one.curve_segments, 2u * 5000u);  // simplified
  EXPECT_EQ(one.curve_segments, two.curve_segments);
  EXPECT_EQ(one.image.rgb, two.image.rgb);
  EXPECT_EQ(one.image.alpha, two.image.alpha);
}

// A coarse rock (radius 0.5) at `position`, seen from 6 units along z with the default 40 degree
// field of view and an open shutter.
SceneDescription rock_scene(int width, int height, const std::array<float, 3>& position) {
  SceneDescription s;
  s.source = "<test>";
  s.camera.width = width;
  s.camera.height = height;
  s.camera.eye = {0.f, 0.f, 6.f};
  s.camera.look_at = {0.f, 0.f, 0.f};
  s.lens.shutter_close = 1.f;
  ObjectDescription rock;
  rock.name = "rock";
  RockSettings r;
  r.segments = 64;
  r.rings = 32;
  rock.source = r;
  rock.position = position;
  s.objects = {rock};
  return s;
}

// An object beside the view that moves into it during the frame is rendered; still, it is
// skipped (it casts no shadow into the view either: the sun is straight overhead).
TEST(Motion, AnObjectMovingIntoViewIsNotSkipped) {
  // The view's half-width at the rock is 6 tan 20deg = 2.2: at x = -6 it is out of view.
  SceneDescription s = rock_scene(64, 64, {-6.f, 0.f, 0.f});
  ShadowQuery overhead;
  overhead.sun_direction = {0.f, 1.f, 0.f};
  overhead.reach = 1.f;
  std::vector<PreparedObject> still = prepare_scene(s);
  EXPECT_TRUE(plan_object(still[0], s.camera, s.simplification, 1, &overhead).skipped);
  s.objects[0].motion.velocity = {6.f, 0.f, 0.f};  // to the middle of the view by frame time 1
  std::vector<PreparedObject> moving = prepare_scene(s);
  const ObjectPlan plan = plan_object(moving[0], s.camera, s.simplification, 1, &overhead);
  EXPECT_FALSE(plan.skipped);
  EXPECT_TRUE(plan.on_screen);
  const FrameResult frame = render_frame(moving, s, true);
  double covered = 0;
  for (float a : frame.image.alpha) covered += a;
  EXPECT_GT(covered, 10.0);  // the rock's smear is in the image
}

// A rock sliding sideways by its own width over the shutter: the same coverage, smeared.
TEST(Motion, AMovingObjectRendersSmearedWithItsCoverage) {
  SceneDescription s = rock_scene(96, 64, {-0.5f, 0.f, 0.f});
  s.render.samples_per_axis = 4;
  std::vector<PreparedObject> still_objects = prepare_scene(s);
  const FrameResult still = render_frame(still_objects, s, false);
  s.objects[0].motion.velocity = {1.f, 0.f, 0.f};  // one rock width (radius 0.5) per frame
  std::vector<PreparedObject> moving_objects = prepare_scene(s);
  const FrameResult moving = render_frame(moving_objects, s, false);
  const auto columns = [](const render::Image& image) {
    int lo = image.width, hi = -1;
    for (int y = 0; y < image.height; ++y) {
      for (int x = 0; x < image.width; ++x) {
        if (image.alpha[size_t(y) * image.width + x] > 0.02f) lo = std::min(lo, x), hi = std::max(hi, x);
      }
    }
    return std::pair{lo, hi};
  };
  const double covered_still = std::accumulate(still.image.alpha.begin(), still.image.alpha.end(), 0.0);
  const double covered_moving =
      std::accumulate(moving.image.alpha.begin(), moving.image.alpha.end(), 0.0);
  // Time-averaged coverage is the rock's own area on screen (it stays in view and at one depth);
  // 3 %: 16 samples per pixel over the smeared edges.
  EXPECT_NEAR(covered_moving / covered_still, 1.0, 0.03);
  // The smear reaches one rock width further right: 1 unit at distance 6 with the 40 degree
  // default field of view, 64 pixels high, is 64 / (2 tan 20deg) / 6 = 14.7 pixels; 2 pixels of
  // slack for the alpha threshold at the faint ends.
  const auto [lo0, hi0] = columns(still.image);
  const auto [lo1, hi1] = columns(moving.image);
  const double pixels = 64.0 / (2.0 * std::tan(20.0 * M_PI / 180.0)) / 6.0;
  EXPECT_NEAR(lo1, lo0, 2);
  EXPECT_NEAR(hi1 - hi0, pixels, 2.5);
}

}  // namespace
}  // namespace thicket::hybrid
