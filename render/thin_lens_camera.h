// The thin-lens camera with a shutter: depth of field and motion blur, and the screen-space
// quantities the stochastic detail level is driven by (size, motion over the shutter, circle of
// confusion), all from one model so that the planner's choices and the rendered blur agree.
#pragma once

#include "render/camera.h"
#include "render/vec3.h"

namespace thicket::render {

// Time: a frame spans frame time [0, 1]; moving geometry gives its state at 0 and 1
// (TriangleMesh::positions_end, Instance::transform_end) and the camera is open over
// [shutter_open, shutter_close] within it. Each camera sample gets one time, uniform over the
// shutter; shadow and sky rays of that sample see the scene at the same time.
//
// Lens: a thin lens of radius lens_radius centred on the eye, in the plane spanned by the image
// axes. Points on the focus plane (focus_distance along the view axis) are sharp; a point at
// depth d is spread over a disk whose diameter on the focus plane is 2 lens_radius |d - F| / d.
struct ThinLensCamera {
  PinholeCamera pinhole;       // pose at frame time 0, field of view and image size
  float lens_radius = 0.f;     // world units; 0 = pinhole (no depth of field)
  float focus_distance = 0.f;  // F, along the view axis; 0 = the depth of pinhole.look_at
  float shutter_open = 0.f, shutter_close = 0.f;  // frame times, 0 <= open <= close <= 1
  Vec3f velocity{0.f, 0.f, 0.f};  // camera translation per unit frame time: the eye and look_at
                                  // both move by velocity * t (the orientation stays fixed)

  // F: focus_distance, or the depth of look_at when focus_distance is 0.
  float focus() const;

  // Where the camera is at frame time t: the pinhole camera translated by velocity * t.
  PinholeCamera at_time(float t) const;

  // Screen-space size in pixels of a world length `size` at `point`, seen from the camera at the
  // middle of the shutter (see PinholeCamera::screen_size for the conventions).
  float screen_size(const Vec3f& point, float size) const;

  // Screen-space motion in pixels of `point` over the shutter: the distance between its
  // projections at shutter_open and shutter_close, the point moving with point_velocity (world
  // units per unit frame time) and the camera with `velocity`. 0 for a closed shutter; 1e30 if
  // the point is at or behind the eye at either end.
  float screen_motion(const Vec3f& point, const Vec3f& point_velocity = {0.f, 0.f, 0.f}) const;

  // Circle-of-confusion diameter in pixels of `point` (at the middle of the shutter):
  // 2 lens_radius |d - F| / d * focal_pixels / F, d = depth along the view axis. 0 for a pinhole;
  // 1e30 at or behind the eye.
  float circle_of_confusion(const Vec3f& point) const;

  // The ray of one camera sample: image position (px, py), lens position (lens_u, lens_v) in
  // [0, 1)^2 (mapped to the lens disk by Shirley and Chiu's concentric map), shutter position
  // time_u in [0, 1). Outputs the ray and its frame time. Builds the frame per call: for many rays
  // use CameraRays.
  void generate_ray(float px, float py, float lens_u, float lens_v, float time_u, Vec3f& origin,
                    Vec3f& direction, float& time) const;
};

// A ThinLensCamera with its frame computed once: what the renderer calls per sample.
class CameraRays {
 public:
  explicit CameraRays(const ThinLensCamera& camera);
  // As ThinLensCamera::generate_ray, bit for bit.
  void generate(float px, float py, float lens_u, float lens_v, float time_u, Vec3f& origin,
                Vec3f& direction, float& time) const;
  // True when every ray starts at one point at one time (pinhole, no camera motion): the rays of
  // a pixel are then coherent, which Embree's coherent mode exploits.
  bool coherent() const { return coherent_; }
  // True when every ray starts at fixed_origin() at fixed_time() (pinhole, shutter closed): only
  // the direction varies, pinhole_direction(px, py), and lens_u, lens_v and time_u are unused.
  bool fixed() const { return fixed_; }
  const Vec3f& fixed_origin() const { return fixed_origin_; }
  float fixed_time() const { return fixed_time_; }
  // generate()'s direction for a pinhole (lens_radius 0), bit for bit. Defined in
  // render/camera_rays_inline.h (internal), for the renderer's per-sample loop to inline.
  inline Vec3f pinhole_direction(float px, float py) const;

 private:
  CameraFrame frame_;
  Vec3f eye_, velocity_;
  float half_width_, half_height_, lens_radius_, focus_, open_, close_;
  bool coherent_;
  bool fixed_;
  Vec3f fixed_origin_;
  float fixed_time_;
};

}  // namespace thicket::render
