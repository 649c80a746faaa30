// The pinhole camera: one convention for projection, screen-space size and primary rays, so that
// the planner's level-of-detail choices and the rendered pixels agree exactly.
#pragma once

#include "render/vec3.h"

namespace thicket::render {

// Image coordinates: x to the right, y down, origin at the top-left corner of the image; pixel
// (i, j) covers [i, i+1) x [j, j+1), so its centre is (i + 0.5, j + 0.5). Pixels are square; the
// horizontal field of view follows from the aspect ratio.
//
// `up` need not be perpendicular to the view direction. If it is (nearly) parallel to it, the
// world axis least aligned with the view direction is used instead, so looking straight down with
// the default up vector still gives a valid (if arbitrary) orientation.
struct PinholeCamera {
  Vec3f eye{0, 0, 5}, look_at{0, 0, 0}, up{0, 1, 0};
  float vertical_fov_degrees = 40.f;
  int width = 640, height = 480;

  // Screen-space size in pixels of a world-space length `size` seen at `point` (perpendicular to
  // the view direction): size * height / (2 * depth * tan(fov/2)), depth = distance along the view
  // axis. Never negative (|size| is used); if depth <= 1e-20 (at or behind the eye) returns a large
  // finite value (1e30) so callers choose full detail without inf arithmetic. Culling points
  // behind the camera is project()'s job, not this one's.
  float screen_size(const Vec3f& point, float size) const;

  // Projects a world point to pixel coordinates; returns false (outputs untouched) if the point is
  // at or behind the eye plane. depth = distance along the view axis.
  bool project(const Vec3f& point, float& px, float& py, float& depth) const;

  // The primary ray through image position (px, py) in pixels (continuous coordinates). origin is
  // the eye; direction is unit length.
  void generate_ray(float px, float py, Vec3f& origin, Vec3f& direction) const;
};

// The camera's orthonormal frame and focal length. Building it takes a normalisation and two cross
// products: callers tracing many rays compute it once (the renderer does) instead of per ray.
struct CameraFrame {
  Vec3f forward, right, up;  // unit; right = image +x, up = image -y
  float focal_pixels;  // height / (2 tan(fov/2)): pixels per unit of lateral offset at depth 1
};
CameraFrame camera_frame(const PinholeCamera& camera);

}  // namespace thicket::render
