#include "hybrid/frame/planner.h"

#include <gtest/gtest.h>

#include "bench/demo.h"
#include "hybrid/frame/prepared_object.h"
#include "stochastic/contrast.h"
#include "stochastic/detail_level.h"
#include "stochastic/footprint.h"

namespace thicket::hybrid {
namespace {

class Planner : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    SceneDescription s = bench::demo_scene(3.0);
    s.objects[0].get<SagebrushSettings>()->leaves = 20000;
    s.objects[1].get<RockSettings>()->segments = 64;
    s.objects[1].get<RockSettings>()->rings = 32;
    s.objects[2].get<TerrainSettings>()->resolution = 128;
    objects_ = new std::vector<PreparedObject>(prepare_scene(s));
  }
  static void TearDownTestSuite() { delete objects_; }
  static ObjectPlan plan(size_t object, double distance, bool enabled = true) {
    SceneDescription s = bench::demo_scene(distance);
    s.simplification.enabled = enabled;
    return plan_object((*objects_)[object], s.camera, s.simplification, 16);
  }
  static std::vector<PreparedObject>* objects_;
};
std::vector<PreparedObject>* Planner::objects_ = nullptr;

TEST_F(Planner, NearPlantIsNotSimplified) {
  const ObjectPlan p = plan(0, 0.5);
  ASSERT_TRUE(p.aggregate);
  EXPECT_GE(p.aggregate->b, 1.0);
  EXPECT_EQ(p.aggregate->lambda, 1.0);
  EXPECT_EQ(p.aggregate->decision, "no simplification: b >= 1");
  EXPECT_FALSE(p.mesh);  // the plant has no element detail
}

TEST_F(Planner, FarPlantFollowsEq2AndEq23) {
  // The default, the paper's linear model: h = 1/2 gives lambda = b.
  const ObjectPlan p = plan(0, 60.0);
  const AggregatePlan& a = *p.aggregate;
  ASSERT_LT(a.b, 1.0);
  EXPECT_TRUE(a.simplified);
  EXPECT_DOUBLE_EQ(a.lambda, stochastic::lambda_size(a.b, 0.5));
  EXPECT_NEAR(a.lambda, a.b, 1e-12);
  EXPECT_DOUBLE_EQ(a.alpha, stochastic::contrast_alpha(a.lambda, a.k1, a.b, 16));
  EXPECT_LT(a.alpha, 1.0);
  EXPECT_EQ(a.decision, "stochastic simplification");
  // Twice as far: B halves, and so does b (perspective).
  const ObjectPlan q = plan(0, 120.0);
  EXPECT_NEAR(q.aggregate->b / a.b, 0.5, 0.02);
}

TEST_F(Planner, TheFootprintModelTakesTheLeavesPixelsInPlaceOfB) {
  // Eq 2 with the leaves' footprint in place of b (footprint.h): the plant's leaves are about
  // twice as long as their size and under a pixel long here, so lambda = c b^2, and h = 1/2
  // gives lambda = footprint; Eq 23 takes k = k1 / footprint.
  SceneDescription s = bench::demo_scene(60.0);
  s.simplification.lambda_model = SimplificationSettings::LambdaModel::footprint;
  const AggregatePlan a = *plan_object((*objects_)[0], s.camera, s.simplification, 16).aggregate;
  ASSERT_GT(a.length_ratio, 1.0);
  ASSERT_LT(a.b * a.length_ratio, 1.0);
  EXPECT_DOUBLE_EQ(a.footprint, stochastic::footprint_size(a.b, a.length_ratio));
  EXPECT_DOUBLE_EQ(a.lambda, stochastic::lambda_size(a.footprint, 0.5));
  EXPECT_NEAR(a.lambda, a.length_ratio * a.b * a.b, 1e-12);
  EXPECT_DOUBLE_EQ(a.alpha, stochastic::contrast_alpha(a.lambda, a.k1, a.footprint, 16));
  // Twice as far: lambda falls to a quarter.
  s = bench::demo_scene(120.0);
  s.simplification.lambda_model = SimplificationSettings::LambdaModel::footprint;
  const AggregatePlan q = *plan_object((*objects_)[0], s.camera, s.simplification, 16).aggregate;
  EXPECT_NEAR(q.lambda / a.lambda, 0.25, 0.02);
}

TEST_F(Planner, MeshLargeOnScreenIsNotDecimated) {
  // The terrain fills the view: its projected area asks for more faces than it has.
  const ObjectPlan near = plan(2, 3.0);
  ASSERT_TRUE(near.mesh);
  EXPECT_FALSE(near.mesh->decimated);
  EXPECT_EQ(near.mesh->decision, "no decimation: large on screen");
  // The rock far away covers a few pixels: decimated to the budget (a power of two >= 64).
  const ObjectPlan far = plan(1, 300.0);
  EXPECT_TRUE(far.mesh->decimated);
  EXPECT_LT(far.mesh->face_budget, far.mesh->faces);
  EXPECT_GE(far.mesh->face_budget, 64u);
  EXPECT_GE(far.mesh->face_budget, 0.5 * far.mesh->screen_area);  // faces_per_pixel = 0.5
  EXPECT_EQ(plan(1, 300.0, false).mesh->decision, "no decimation: disabled");
}

TEST_F(Planner, ObjectBehindTheCameraIsSimplifiedByItsOwnSize) {
  // Turned around: the plant is behind the camera, off screen, but may still cast shadows into
  // the view. It is kept, with the detail it would have at the same distance in front.
  SceneDescription s = bench::demo_scene(40.0);
  const ObjectPlan ahead = plan_object((*objects_)[0], s.camera, s.simplification, 16);
  s.camera.look_at = {s.camera.eye[0] * 2, s.camera.eye[1] * 2 - 0.5f, s.camera.eye[2] * 2};
  const ObjectPlan behind = plan_object((*objects_)[0], s.camera, s.simplification, 16);
  EXPECT_FALSE(behind.on_screen);
  EXPECT_EQ(behind.aggregate->decision, "off screen, kept for shadows; stochastic simplification");
  // The rectangle of a box seen in front is a little larger than its largest side: within 50 %.
  EXPECT_NEAR(behind.aggregate->lambda / ahead.aggregate->lambda, 1.0, 0.5);
}

TEST_F(Planner, CameraInsideTheObjectMeansFullDetail) {
  SceneDescription s = bench::demo_scene(1.0);
  s.camera.eye = {0.f, 0.5f, 0.f};  // inside the plant's bounding box
  s.camera.look_at = {1.f, 0.5f, 0.f};
  const ObjectPlan p = plan_object((*objects_)[0], s.camera, s.simplification, 16);
  EXPECT_TRUE(p.on_screen);
  EXPECT_EQ(p.aggregate->lambda, 1.0);
}

}  // namespace
}  // namespace thicket::hybrid

namespace thicket::hybrid {
namespace {

TEST(PlannerShadows, OffScreenObjectIsKeptOnlyIfItsShadowCanFallIntoView) {
  SceneDescription s = bench::demo_scene(3.0);
  s.objects.resize(1);
  s.objects[0].get<SagebrushSettings>()->leaves = 2000;
  const std::vector<PreparedObject> objects = prepare_scene(s);
  // Look at the ground 3 units to the +x side of the plant, with the plant just out of view.
  s.camera.eye = {3.f, 3.f, 0.f};
  s.camera.look_at = {3.f, 0.f, 0.01f};
  s.camera.vertical_fov_degrees = 20.f;
  ShadowQuery toward_view{{-1.f, 1.f, 0.f}, 10.f};  // low sun in -x: shadows fall toward +x
  ShadowQuery away{{1.f, 1.f, 0.f}, 10.f};          // shadows fall toward -x, away from the view
  const ObjectPlan kept = plan_object(objects[0], s.camera, s.simplification, 16, &toward_view);
  EXPECT_FALSE(kept.on_screen);
  EXPECT_FALSE(kept.skipped);
  EXPECT_EQ(kept.decision, "off screen, casts shadows into the view: kept");
  const ObjectPlan skipped = plan_object(objects[0], s.camera, s.simplification, 16, &away);
  EXPECT_TRUE(skipped.skipped);
  EXPECT_EQ(skipped.decision, "off screen, no shadow: skipped");
}

}  // namespace
}  // namespace thicket::hybrid

namespace thicket::hybrid {
namespace {

TEST(PlannerBlur, DefocusAndMotionLowerLambdaThroughEq1) {
  SceneDescription s = bench::demo_scene(12.0);
  s.objects.resize(1);
  s.objects[0].get<SagebrushSettings>()->leaves = 5000;
  const std::vector<PreparedObject> objects = prepare_scene(s);
  const ObjectPlan sharp = plan_object(objects[0], s.camera, s.simplification, 16);
  render::ThinLensCamera lens;
  lens.pinhole = s.camera;
  // Focused far behind the plant with a wide aperture: the plant is badly out of focus.
  lens.lens_radius = 0.5f;
  lens.focus_distance = 200.f;
  const ObjectPlan defocused = plan_object(objects[0], s.camera, s.simplification, 16, nullptr, &lens);
  const AggregatePlan& a = *sharp.aggregate;
  const AggregatePlan& d = *defocused.aggregate;
  EXPECT_GT(d.blur, 1.0);
  EXPECT_LT(d.lambda_blur, 1.0);
  // Eq 1: lambda = lambda_size * lambda_blur (neither clamp is active here).
  EXPECT_NEAR(d.lambda, a.lambda * d.lambda_blur, 1e-12);
  EXPECT_NE(d.decision.find("blurred"), std::string::npos);
  // In focus at the plant, the same aperture changes nothing.
  lens.focus_distance = 0.f;  // focus at look_at, the plant's centre
  const ObjectPlan focused = plan_object(objects[0], s.camera, s.simplification, 16, nullptr, &lens);
  EXPECT_EQ(focused.aggregate->lambda, a.lambda);
  // A fast camera pan over the shutter blurs it too.
  render::ThinLensCamera moving;
  moving.pinhole = s.camera;
  moving.shutter_open = 0.f;
  moving.shutter_close = 1.f;
  moving.velocity = {3.f, 0.f, 0.f};
  const ObjectPlan panned = plan_object(objects[0], s.camera, s.simplification, 16, nullptr, &moving);
  EXPECT_LT(panned.aggregate->lambda_blur, 1.0);
  EXPECT_LT(panned.aggregate->lambda, a.lambda);
}

}  // namespace
}  // namespace thicket::hybrid
