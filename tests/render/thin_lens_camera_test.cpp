// The thin-lens camera's predictions (circle of confusion, screen-space motion, size) against
// its own rays: what the stochastic detail level is told must be what the renderer draws.

#include "render/thin_lens_camera.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

namespace thicket::render {
namespace {

constexpr float kPi = 3.14159265358979323846f;

ThinLensCamera lens_camera() {
  ThinLensCamera c;
  c.pinhole.eye = {0.f, 0.f, 5.f};
  c.pinhole.look_at = {0.f, 0.f, 0.f};
  c.pinhole.width = 64;
  c.pinhole.height = 48;
  c.pinhole.vertical_fov_degrees = 40.f;
  c.lens_radius = 0.25f;
  c.focus_distance = 4.f;
  return c;
}

float focal_pixels(const ThinLensCamera& c) {
  return static_cast<float>(c.pinhole.height) /
         (2.f * std::tan(0.5f * c.pinhole.vertical_fov_degrees * kPi / 180.f));
}

TEST(ThinLensCamera, CircleOfConfusionKnownValues) {
  const ThinLensCamera c = lens_camera();
  const float fp = focal_pixels(c);  // 65.94 pixels per unit at depth 1
  // A point at depth 5 (the origin), focus 4: 2 * 0.25 * |5 - 4| / 5 * fp / 4.
  EXPECT_NEAR(c.circle_of_confusion({0.f, 0.f, 0.f}), 2 * 0.25f * 1.f / 5.f * fp / 4.f, 1e-4f);
  // Depth 2, in front of the focus plane: 2 * 0.25 * |2 - 4| / 2 * fp / 4.
  EXPECT_NEAR(c.circle_of_confusion({0.3f, 0.f, 3.f}), 0.125f * fp, 1e-4f);
  EXPECT_NEAR(c.circle_of_confusion({1.f, 1.f, 1.f}), 0.f, 1e-5f);  // on the focus plane
  ThinLensCamera pinhole = c;
  pinhole.lens_radius = 0.f;
  EXPECT_EQ(pinhole.circle_of_confusion({0.f, 0.f, 0.f}), 0.f);
  EXPECT_GE(c.circle_of_confusion({0.f, 0.f, 6.f}), 1e29f);  // behind the eye: "full detail"
  ThinLensCamera default_focus = c;
  default_focus.focus_distance = 0.f;  // the depth of look_at: 5
  EXPECT_FLOAT_EQ(default_focus.focus(), 5.f);
  EXPECT_NEAR(default_focus.circle_of_confusion({0.f, 0.f, 0.f}), 0.f, 1e-6f);
}

// Every lens sample of one image position meets the focus plane in the same point, and that
// point is the pinhole ray's: the focus plane is sharp, and the lens centre is the pinhole.
TEST(ThinLensCamera, LensRaysConvergeOnTheFocusPlane) {
  const ThinLensCamera c = lens_camera();
  Vec3f po, pd;
  c.pinhole.generate_ray(17.3f, 30.9f, po, pd);
  // The focus plane is depth 4 from the eye at z = 5: the plane z = 1.
  const float t_pin = c.focus() / -pd[2];
  const Vec3f target{po[0] + pd[0] * t_pin, po[1] + pd[1] * t_pin, 1.f};
  for (float u : {0.01f, 0.3f, 0.5f, 0.77f, 0.99f}) {
    for (float v : {0.02f, 0.5f, 0.9f}) {
      Vec3f o, d;
      float time;
      c.generate_ray(17.3f, 30.9f, u, v, 0.f, o, d, time);
      EXPECT_NEAR(std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]), 1.f, 1e-6f);
      const float t = (o[2] - 1.f) / -d[2];
      // 1e-5: a few float ulps of coordinates of magnitude ~1 after a division.
      EXPECT_NEAR(o[0] + t * d[0], target[0], 1e-5f) << u << " " << v;
      EXPECT_NEAR(o[1] + t * d[1], target[1], 1e-5f) << u << " " << v;
      // The origin lies on the lens disk.
      EXPECT_NEAR(o[2], 5.f, 1e-6f);
      EXPECT_LE(std::hypot(o[0], o[1]), c.lens_radius * (1.f + 1e-6f));
    }
  }
}

// A pinhole ThinLensCamera traces exactly the PinholeCamera's rays, so existing images stay the
// same.
TEST(ThinLensCamera, PinholeRaysAreBitIdentical) {
  ThinLensCamera c = lens_camera();
  c.lens_radius = 0.f;
  const CameraRays rays(c);
  EXPECT_TRUE(rays.coherent());
  for (float px : {0.f, 3.25f, 31.9f, 63.99f}) {
    for (float py : {0.f, 12.5f, 47.99f}) {
      Vec3f o1, d1, o2, d2;
      float time;
      c.pinhole.generate_ray(px, py, o1, d1);
      rays.generate(px, py, 0.3f, 0.6f, 0.5f, o2, d2, time);
      EXPECT_EQ(std::memcmp(&o1, &o2, sizeof o1), 0);
      EXPECT_EQ(std::memcmp(&d1, &d2, sizeof d1), 0);
      EXPECT_EQ(time, 0.f);
    }
  }
}

TEST(ThinLensCamera, ScreenMotionOfMovingPointsAndCamera) {
  ThinLensCamera c = lens_camera();
  c.shutter_open = 0.25f;
  c.shutter_close = 0.75f;
  const float fp = focal_pixels(c);
  // A point at depth 5 moving 2 units per frame along x: 1 unit over the half-frame shutter.
  EXPECT_NEAR(c.screen_motion({0.f, 0.f, 0.f}, {2.f, 0.f, 0.f}), fp / 5.f, 1e-3f);
  // The camera moving instead, the other way: the same screen motion (only relative motion shows).
  ThinLensCamera moving = c;
  moving.velocity = {-2.f, 0.f, 0.f};
  EXPECT_NEAR(moving.screen_motion({0.f, 0.f, 0.f}), fp / 5.f, 1e-3f);
  // Both moving together: no motion on screen.
  EXPECT_NEAR(moving.screen_motion({0.f, 0.f, 0.f}, {-2.f, 0.f, 0.f}), 0.f, 1e-4f);
  ThinLensCamera closed = c;
  closed.shutter_close = closed.shutter_open;
  EXPECT_EQ(closed.screen_motion({0.f, 0.f, 0.f}, {2.f, 0.f, 0.f}), 0.f);
  // Screen size at the middle of the shutter: the camera has moved by velocity * 0.5.
  ThinLensCamera dolly = c;
  dolly.velocity = {0.f, 0.f, -2.f};  // at t = 0.5 the eye is at z = 4
  EXPECT_NEAR(dolly.screen_size({0.f, 0.f, 0.f}, 1.f), fp / 4.f, 1e-3f);
  // Sample times cover the shutter.
  Vec3f o, d;
  float time;
  c.generate_ray(10.f, 10.f, 0.5f, 0.5f, 0.f, o, d, time);
  EXPECT_EQ(time, 0.25f);
  c.generate_ray(10.f, 10.f, 0.5f, 0.5f, 0.5f, o, d, time);
  EXPECT_EQ(time, 0.5f);
}

}  // namespace
}  // namespace thicket::render
