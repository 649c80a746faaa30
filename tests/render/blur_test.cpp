// Depth of field and motion blur against their geometry: a straight edge blurred by the lens
// spreads over the circle of confusion, and one blurred by motion over the motion length, both
// as the camera predicts them (ThinLensCamera::circle_of_confusion / screen_motion), whichever
// of the camera, an instance or the mesh's vertices moves.

#include <gtest/gtest.h>

#include "edge_profile.h"
#include "render/renderer.h"
#include "test_scenes.h"

namespace thicket::render {
namespace {

// The default eye (0, 0, 5) looks down -z at the half-plane x < 0 of the plane z = 0, depth 5:
// a vertical edge through the image centre, column 48 of 96.
ThinLensCamera edge_camera() {
  ThinLensCamera c;
  c.pinhole.width = 96;
  c.pinhole.height = 64;
  c.pinhole.vertical_fov_degrees = 40.f;
  return c;
}

TriangleMesh half_plane() {
  TriangleMesh m;
  testing::add_quad(m, {-100.f, -100.f, 0.f}, {0.f, -100.f, 0.f}, {0.f, 100.f, 0.f},
                    {-100.f, 100.f, 0.f});
  return m;
}

RenderSettings coverage_settings() {
  RenderSettings s;
  s.samples_per_axis = 8;  // 64 samples: lens and time positions are uniform, not stratified
  s.shadows = false;
  s.sky_samples = 0;  // only coverage is measured
  s.seed = 11;
  return s;
}

testing::EdgeSpread measure(const Scene& scene, const ThinLensCamera& camera) {
  const Image image = render(scene, camera, Lighting{}, coverage_settings());
  return testing::edge_spread(testing::column_coverage(image));
}

// Tolerances below: 64 rows x 64 samples per column leave the coverage of a column a standard
// deviation of about 0.5 / 64 = 0.008 where the edge is half covered; propagated to the variance
// of a ~9-pixel spread that is under 1.5 % of the width, so 4 % is a margin of more than 2.5
// standard deviations (and a 10 % error in the model -- a lens radius or shutter mistaken by 10 %
// -- fails). The edge centre must not move: 0.25 pixel.
constexpr double kWidthTolerance = 0.04;

TEST(DepthOfField, BlurredEdgeWidthIsTheCircleOfConfusion) {
  Scene scene;
  scene.meshes.push_back(half_plane());
  for (const auto& [lens_radius, focus] : {std::pair{1.f, 4.f}, {0.6f, 8.f}}) {
    ThinLensCamera camera = edge_camera();
    camera.lens_radius = lens_radius;
    camera.focus_distance = focus;
    const double predicted = camera.circle_of_confusion({0.f, 0.f, 0.f});
    ASSERT_GT(predicted, 6.0);  // wide enough for the variance measure (see edge_profile.h)
    const testing::EdgeSpread e = measure(scene, camera);
    EXPECT_NEAR(e.step, -1.0, 1e-9);  // fully covered on the left, empty on the right
    EXPECT_NEAR(e.centre, 48.0, 0.25);
    EXPECT_NEAR(testing::disk_diameter(e) / predicted, 1.0, kWidthTolerance)
        << "lens radius " << lens_radius << ", focus " << focus << ": predicted " << predicted;
  }
}

TEST(DepthOfField, InFocusEdgeStaysSharp) {
  Scene scene;
  scene.meshes.push_back(half_plane());
  ThinLensCamera camera = edge_camera();
  const std::vector<double> pinhole =
      testing::column_coverage(render(scene, camera, Lighting{}, coverage_settings()));
  camera.lens_radius = 1.f;
  camera.focus_distance = 5.f;  // the plane itself
  const std::vector<double> lens =
      testing::column_coverage(render(scene, camera, Lighting{}, coverage_settings()));
  // The same image positions (same seed) through the lens: a sample can only change side when it
  // lies within float rounding of the edge, which here sits on the pixel boundary x = 48 where
  // the jitter puts a sample within 1e-6 px now and then. At most 2 of a column's 4096 samples
  // may flip; a focus error of 1 % would blur the edge over 0.09 px and flip ~200.
  for (int x = 0; x < 96; ++x) EXPECT_NEAR(lens[x], pinhole[x], 2.0 / 4096) << x;
}

// Motion of 0.5 world units at depth 5 during a full-frame shutter: 0.5 * 87.9 / 5 = 8.8 pixels.
constexpr float kShift = 0.5f;

ThinLensCamera open_shutter() {
  ThinLensCamera camera = edge_camera();
  camera.shutter_open = 0.f;
  camera.shutter_close = 1.f;
  return camera;
}

void expect_motion_blur(const Scene& scene, const ThinLensCamera& camera, double predicted,
                        const char* what) {
  ASSERT_GT(predicted, 6.0);
  const testing::EdgeSpread e = measure(scene, camera);
  EXPECT_NEAR(e.step, -1.0, 1e-9) << what;
  // The edge moves right by `predicted` pixels: its mean sits halfway.
  EXPECT_NEAR(e.centre, 48.0 + 0.5 * predicted, 0.25) << what;
  EXPECT_NEAR(testing::box_length(e) / predicted, 1.0, kWidthTolerance)
      << what << ": predicted " << predicted;
}

TEST(MotionBlur, MovingInstanceEdgeWidthIsTheMotionLength) {
  Scene scene;
  scene.prototypes.push_back(Prototype{{half_plane()}, {}, {}});
  Instance inst;
  Transform3x4 end = kIdentityTransform;
  end[3] = kShift;  // translate along x by the frame's end
  inst.transform_end = end;
  scene.instances.push_back(inst);
  const ThinLensCamera camera = open_shutter();
  expect_motion_blur(scene, camera, camera.screen_motion({0.f, 0.f, 0.f}, {kShift, 0.f, 0.f}),
                     "instance");
}

TEST(MotionBlur, DeformingMeshEdgeWidthIsTheMotionLength) {
  Scene scene;
  TriangleMesh mesh = half_plane();
  mesh.positions_end = mesh.positions;
  for (size_t i = 0; i < mesh.positions_end.size(); i += 3) mesh.positions_end[i] += kShift;
  scene.meshes.push_back(mesh);
  const ThinLensCamera camera = open_shutter();
  expect_motion_blur(scene, camera, camera.screen_motion({0.f, 0.f, 0.f}, {kShift, 0.f, 0.f}),
                     "deforming mesh");
}

TEST(MotionBlur, MovingCameraEdgeWidthIsTheMotionLength) {
  Scene scene;
  scene.meshes.push_back(half_plane());
  ThinLensCamera camera = open_shutter();
  camera.velocity = {-kShift, 0.f, 0.f};  // the camera moves left: the edge moves right
  expect_motion_blur(scene, camera, camera.screen_motion({0.f, 0.f, 0.f}), "moving camera");
}

TEST(MotionBlur, HalfShutterHalvesTheBlur) {
  Scene scene;
  scene.meshes.push_back(half_plane());
  ThinLensCamera camera = open_shutter();
  camera.velocity = {-2.f * kShift, 0.f, 0.f};
  camera.shutter_open = 0.25f;
  camera.shutter_close = 0.75f;  // half the frame: 2 * kShift * 0.5 = kShift of motion
  const double predicted = camera.screen_motion({0.f, 0.f, 0.f});
  EXPECT_NEAR(predicted, kShift * 87.9 / 5.0, 0.01);
  const testing::EdgeSpread e = measure(scene, camera);
  // At the shutter's middle the camera has moved by 2 kShift * 0.5 = kShift to the left already,
  // which shifts the edge by the motion length: the mean lands at 48 + predicted.
  EXPECT_NEAR(e.centre, 48.0 + predicted, 0.25);
  EXPECT_NEAR(testing::box_length(e) / predicted, 1.0, kWidthTolerance);
}

}  // namespace
}  // namespace thicket::render
