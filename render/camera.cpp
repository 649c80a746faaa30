#include "render/camera.h"

#include <cmath>

#include "render/vec_math.h"

namespace thicket::render {
namespace {

using detail::cross;
using detail::dot;
using detail::normalize;
using detail::operator+;
using detail::operator-;
using detail::operator*;

constexpr float kPi = 3.14159265358979323846f;

}  // namespace

// PinholeCamera's own methods recompute the frame per call: it is a few dozen flops and keeps
// PinholeCamera a plain aggregate that callers may edit freely. Per-ray users call camera_frame().
CameraFrame camera_frame(const PinholeCamera& camera) {
  CameraFrame f;
  f.forward = normalize(camera.look_at - camera.eye);
  Vec3f right = cross(f.forward, camera.up);
  if (detail::length(right) < 1e-6f * detail::length(camera.up)) {
    // `up` is parallel to the view direction: use the world axis least aligned with it.
    int axis = 0;
    for (int i = 1; i < 3; ++i) {
      if (std::fabs(f.forward[i]) < std::fabs(f.forward[axis])) axis = i;
    }
    Vec3f fallback{0.f, 0.f, 0.f};
    fallback[axis] = 1.f;
    right = cross(f.forward, fallback);
  }
  f.right = normalize(right);
  f.up = cross(f.right, f.forward);
  const float half_fov = 0.5f * camera.vertical_fov_degrees * (kPi / 180.f);
  f.focal_pixels = static_cast<float>(camera.height) / (2.f * std::tan(half_fov));
  return f;
}

float PinholeCamera::screen_size(const Vec3f& point, float size) const {
  const CameraFrame f = camera_frame(*this);
  const float depth = dot(point - eye, f.forward);
  if (!(depth > 1e-20f)) return 1e30f;
  const float s = std::fabs(size) * f.focal_pixels / depth;
  return std::fmin(s, 1e30f);
}

bool PinholeCamera::project(const Vec3f& point, float& px, float& py, float& depth) const {
  const CameraFrame f = camera_frame(*this);
  const Vec3f v = point - eye;
  const float d = dot(v, f.forward);
  if (!(d > 0.f)) return false;
  px = 0.5f * static_cast<float>(width) + f.focal_pixels * dot(v, f.right) / d;
  py = 0.5f * static_cast<float>(height) - f.focal_pixels * dot(v, f.up) / d;
  depth = d;
  return true;
}

void PinholeCamera::generate_ray(float px, float py, Vec3f& origin, Vec3f& direction) const {
  const CameraFrame f = camera_frame(*this);
  const float x = (px - 0.5f * static_cast<float>(width)) / f.focal_pixels;
  const float y = (0.5f * static_cast<float>(height) - py) / f.focal_pixels;
  origin = eye;
  direction = normalize(f.forward + x * f.right + y * f.up);
}

}  // namespace thicket::render
