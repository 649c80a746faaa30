// internal: CameraRays::pinhole_direction, inline for the renderer's per-sample loop (and
// generate(), which calls it, so the two cannot drift apart). Not part of the public API: it
// needs vec_math.h.
#pragma once

#include "render/thin_lens_camera.h"
#include "render/vec_math.h"

namespace thicket::render {

inline Vec3f CameraRays::pinhole_direction(float px, float py) const {
  using detail::operator+;
  using detail::operator*;
  const float x = (px - half_width_) / frame_.focal_pixels;
  const float y = (half_height_ - py) / frame_.focal_pixels;
  // Unnormalised: unit depth along the view axis.
  return detail::normalize(frame_.forward + x * frame_.right + y * frame_.up);
}

}  // namespace thicket::render
