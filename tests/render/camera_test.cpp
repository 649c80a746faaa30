// The camera's three views of one projection (project, screen_size, generate_ray) must agree:
// the planner sizes detail with the first two, the renderer traces the third.

#include "render/camera.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace thicket::render {
namespace {

Vec3f sub(const Vec3f& a, const Vec3f& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
float dot(const Vec3f& a, const Vec3f& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec3f cross(const Vec3f& a, const Vec3f& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
Vec3f unit(const Vec3f& a) {
  const float l = std::sqrt(dot(a, a));
  return {a[0] / l, a[1] / l, a[2] / l};
}

PinholeCamera oblique_camera() {
  PinholeCamera camera;
  camera.eye = {1.f, 2.f, 3.f};
  camera.look_at = {-2.f, 0.5f, -4.f};
  camera.up = {0.1f, 1.f, 0.f};  // deliberately not perpendicular to the view direction
  camera.vertical_fov_degrees = 55.f;
  camera.width = 320;
  camera.height = 200;
  return camera;
}

TEST(Camera, DefaultCameraKnownValues) {
  const PinholeCamera camera;  // eye (0,0,5) looking at the origin, 640 x 480, 40 degrees
  float px, py, depth;
  ASSERT_TRUE(camera.project({0.f, 0.f, 0.f}, px, py, depth));
  EXPECT_FLOAT_EQ(px, 320.f);
  EXPECT_FLOAT_EQ(py, 240.f);
  EXPECT_FLOAT_EQ(depth, 5.f);
  // x right, y down: +x world is right of centre, +y world is above it.
  ASSERT_TRUE(camera.project({1.f, 1.f, 0.f}, px, py, depth));
  EXPECT_GT(px, 320.f);
  EXPECT_LT(py, 240.f);
  // 480 / (2 * 5 * tan(20 deg)) = 131.8789 pixels per unit at depth 5.
  const float expected = 480.f / (2.f * 5.f * std::tan(20.f * 3.14159265f / 180.f));
  EXPECT_NEAR(camera.screen_size({0.f, 0.f, 0.f}, 1.f), expected, 1e-3f);
  EXPECT_NEAR(camera.screen_size({0.f, 0.f, 0.f}, 1.f), 131.8789f, 1e-3f);
  EXPECT_NEAR(px - 320.f, expected, 1e-3f);  // the unit offset projects to the same length
}

TEST(Camera, BehindTheCamera) {
  const PinholeCamera camera;
  float px = -1.f, py = -1.f, depth = -1.f;
  EXPECT_FALSE(camera.project({0.f, 0.f, 6.f}, px, py, depth));  // behind the eye
  EXPECT_FALSE(camera.project({3.f, 0.f, 5.f}, px, py, depth));  // in the eye plane
  EXPECT_EQ(px, -1.f);                                           // outputs untouched
  const float s = camera.screen_size({0.f, 0.f, 6.f}, 1.f);
  EXPECT_TRUE(std::isfinite(s));
  EXPECT_GE(s, 1e29f);
  EXPECT_EQ(camera.screen_size({0.f, 0.f, 0.f}, 0.f), 0.f);
  EXPECT_GT(camera.screen_size({0.f, 0.f, 0.f}, -1.f), 0.f);  // never negative
}

// A point projected and then ray-generated lies on that ray, at the projected depth.
TEST(Camera, ProjectThenGenerateRayHitsThePoint) {
  const PinholeCamera camera = oblique_camera();
  const Vec3f forward = unit(sub(camera.look_at, camera.eye));
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-6.f, 6.f);
  int tested = 0;
  for (int i = 0; i < 1000; ++i) {
    const Vec3f p{u(rng), u(rng), u(rng)};
    float px, py, depth;
    if (!camera.project(p, px, py, depth)) continue;
    ++tested;
    Vec3f origin, direction;
    camera.generate_ray(px, py, origin, direction);
    EXPECT_NEAR(dot(direction, direction), 1.f, 1e-6f);
    const Vec3f v = sub(p, origin);
    const float t = dot(v, direction);
    const Vec3f off = cross(v, direction);  // |off| = distance from p to the ray's line
    const float distance = std::sqrt(dot(off, off));
    // Float error of the projection round trip is ~1e-6 relative to the distance from the eye;
    // 1e-4 leaves margin for points far off-axis.
    const float scale = std::sqrt(dot(v, v));
    EXPECT_LT(distance, 1e-4f * scale) << "point " << i;
    EXPECT_GT(t, 0.f);
    EXPECT_NEAR(t * dot(direction, forward), depth, 1e-4f * scale);
  }
  EXPECT_GT(tested, 200);
}

// A segment perpendicular to the view direction projects to screen_size() pixels. The segment
// runs along the camera's right axis, so at fixed depth its projection is exactly horizontal.
TEST(Camera, ScreenSizeMatchesProjectedLength) {
  const PinholeCamera camera = oblique_camera();
  const Vec3f forward = unit(sub(camera.look_at, camera.eye));
  const Vec3f right = unit(cross(forward, camera.up));
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(-6.f, 6.f);
  int tested = 0;
  for (int i = 0; i < 500; ++i) {
    const Vec3f p{u(rng), u(rng), u(rng)};
    const float size = 0.25f;
    const Vec3f q{p[0] + size * right[0], p[1] + size * right[1], p[2] + size * right[2]};
    float px, py, dp, qx, qy, dq;
    if (!camera.project(p, px, py, dp) || !camera.project(q, qx, qy, dq)) continue;
    if (dp < 0.5f) continue;  // keep the float error of 1/depth small
    ++tested;
    const float s = camera.screen_size(p, size);
    EXPECT_NEAR(qx - px, s, 1e-3f * s + 1e-3f) << "point " << i;
    EXPECT_NEAR(qy, py, 1e-3f * s + 1e-3f);
    EXPECT_NEAR(dq, dp, 1e-5f * dp);
  }
  EXPECT_GT(tested, 100);
}

// Rays through the image corners span exactly the vertical field of view.
TEST(Camera, CornerRaysSpanTheFieldOfView) {
  PinholeCamera camera;
  camera.width = 200;
  camera.height = 100;
  camera.vertical_fov_degrees = 60.f;
  Vec3f o, top, bottom;
  camera.generate_ray(100.f, 0.f, o, top);
  camera.generate_ray(100.f, 100.f, o, bottom);
  EXPECT_NEAR(std::acos(dot(top, bottom)) * 180.f / 3.14159265f, 60.f, 1e-3f);
  EXPECT_GT(top[1], 0.f);  // y down in the image: row 0 looks up
}

// Looking straight along `up` still gives a valid frame (used by the looking-down tests).
TEST(Camera, UpParallelToViewDirection) {
  PinholeCamera camera;
  camera.eye = {0.f, 5.f, 0.f};
  camera.look_at = {0.f, 0.f, 0.f};
  camera.up = {0.f, 1.f, 0.f};
  Vec3f o, d;
  camera.generate_ray(10.f, 20.f, o, d);
  EXPECT_TRUE(std::isfinite(d[0]) && std::isfinite(d[1]) && std::isfinite(d[2]));
  EXPECT_NEAR(dot(d, d), 1.f, 1e-6f);
  float px, py, depth;
  ASSERT_TRUE(camera.project({0.f, 0.f, 0.f}, px, py, depth));
  EXPECT_FLOAT_EQ(px, 320.f);
  EXPECT_FLOAT_EQ(py, 240.f);
}

}  // namespace
}  // namespace thicket::render
