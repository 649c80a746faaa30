#include "render/thin_lens_camera.h"

#include <algorithm>
#include <cmath>

#include "render/camera_rays_inline.h"
#include "render/vec_math.h"

namespace thicket::render {
namespace {

using detail::dot;
using detail::normalize;
using detail::operator+;
using detail::operator-;
using detail::operator*;

constexpr float kPi = 3.14159265358979323846f;
constexpr float kHuge = 1e30f;  // "full detail" without inf arithmetic, as in PinholeCamera

// Shirley and Chiu 1997, "A Low Distortion Map Between Disk and Square": the unit square to the
// unit disk, keeping strata compact (unlike sqrt(u), 2 pi v).
void concentric_disk(float u, float v, float& dx, float& dy) {
  const float a = 2.f * u - 1.f, b = 2.f * v - 1.f;
  if (a == 0.f && b == 0.f) {
    dx = dy = 0.f;
    return;
  }
  float r, phi;
  if (std::fabs(a) > std::fabs(b)) {
    r = a;
    phi = (kPi / 4.f) * (b / a);
  } else {
    r = b;
    phi = (kPi / 2.f) - (kPi / 4.f) * (a / b);
  }
  dx = r * std::cos(phi);
  dy = r * std::sin(phi);
}

float view_depth(const PinholeCamera& camera, const Vec3f& point) {
  return dot(point - camera.eye, camera_frame(camera).forward);
}

}  // namespace

float ThinLensCamera::focus() const {
  if (focus_distance > 0.f) return focus_distance;
  return view_depth(pinhole, pinhole.look_at);
}

PinholeCamera ThinLensCamera::at_time(float t) const {
  PinholeCamera c = pinhole;
  c.eye = pinhole.eye + t * velocity;
  c.look_at = pinhole.look_at + t * velocity;
  return c;
}

float ThinLensCamera::screen_size(const Vec3f& point, float size) const {
  return at_time(0.5f * (shutter_open + shutter_close)).screen_size(point, size);
}

float ThinLensCamera::screen_motion(const Vec3f& point, const Vec3f& point_velocity) const {
  if (!(shutter_close > shutter_open)) return 0.f;
  float x0, y0, d0, x1, y1, d1;
  if (!at_time(shutter_open).project(point + shutter_open * point_velocity, x0, y0, d0) ||
      !at_time(shutter_close).project(point + shutter_close * point_velocity, x1, y1, d1)) {
    return kHuge;
  }
  return std::fmin(std::hypot(x1 - x0, y1 - y0), kHuge);
}

float ThinLensCamera::circle_of_confusion(const Vec3f& point) const {
  if (lens_radius == 0.f) return 0.f;
  const PinholeCamera mid = at_time(0.5f * (shutter_open + shutter_close));
  const float d = view_depth(mid, point);
  if (!(d > 1e-20f)) return kHuge;
  const float f = focus();
  const float c =
      2.f * std::fabs(lens_radius) * std::fabs(d - f) / d * camera_frame(mid).focal_pixels / f;
  return std::fmin(c, kHuge);
}

void ThinLensCamera::generate_ray(float px, float py, float lens_u, float lens_v, float time_u,
                                  Vec3f& origin, Vec3f& direction, float& time) const {
  CameraRays(*this).generate(px, py, lens_u, lens_v, time_u, origin, direction, time);
}

CameraRays::CameraRays(const ThinLensCamera& camera)
    : frame_(camera_frame(camera.pinhole)),
      eye_(camera.pinhole.eye),
      velocity_(camera.velocity),
      half_width_(0.5f * static_cast<float>(camera.pinhole.width)),
      half_height_(0.5f * static_cast<float>(camera.pinhole.height)),
      lens_radius_(camera.lens_radius),
      focus_(camera.focus()),
      open_(camera.shutter_open),
      close_(camera.shutter_close) {
  const bool moving =
      close_ > open_ && (velocity_[0] != 0.f || velocity_[1] != 0.f || velocity_[2] != 0.f);
  coherent_ = lens_radius_ == 0.f && !moving;
  // A closed shutter: generate()'s time is open_ + 0 * time_u for every time_u in [0, 1).
  fixed_ = lens_radius_ == 0.f && close_ == open_;
  fixed_time_ = open_ + (close_ - open_) * 0.f;
  fixed_origin_ = fixed_time_ == 0.f ? eye_ : eye_ + fixed_time_ * velocity_;
}

void CameraRays::generate(float px, float py, float lens_u, float lens_v, float time_u,
                          Vec3f& origin, Vec3f& direction, float& time) const {
  time = open_ + (close_ - open_) * time_u;
  const Vec3f eye = time == 0.f ? eye_ : eye_ + time * velocity_;
  if (lens_radius_ == 0.f) {
    origin = eye;
    direction = pinhole_direction(px, py);
    return;
  }
  const float x = (px - half_width_) / frame_.focal_pixels;
  const float y = (half_height_ - py) / frame_.focal_pixels;
  // The pinhole direction, unnormalised: unit depth along the view axis.
  const Vec3f d = frame_.forward + x * frame_.right + y * frame_.up;
  float dx, dy;
  concentric_disk(lens_u, lens_v, dx, dy);
  const Vec3f lens = (lens_radius_ * dx) * frame_.right + (lens_radius_ * dy) * frame_.up;
  // The pinhole ray meets the focus plane at depth F at eye + F d; every lens point aims there.
  origin = eye + lens;
  direction = normalize(focus_ * d - lens);
}

}  // namespace thicket::render
