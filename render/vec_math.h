// Internal to render/: the handful of vector operations the camera and the tracer share.
// Not part of the public API (hybrid should not include it).
#pragma once

#include <cmath>

#include "render/vec3.h"

namespace thicket::render::detail {

inline Vec3f operator+(const Vec3f& a, const Vec3f& b) {
  return {a[0] + b[0], a[1] + b[1], a[2] + b[2]};
}
inline Vec3f operator-(const Vec3f& a, const Vec3f& b) {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
inline Vec3f operator*(float s, const Vec3f& a) { return {s * a[0], s * a[1], s * a[2]}; }
inline float dot(const Vec3f& a, const Vec3f& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline Vec3f cross(const Vec3f& a, const Vec3f& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
inline float length(const Vec3f& a) { return std::sqrt(dot(a, a)); }
// Returns the zero vector for a zero (or non-finite-length) input rather than NaNs.
inline Vec3f normalize(const Vec3f& a) {
  const float len = length(a);
  return len > 0.f && std::isfinite(len) ? (1.f / len) * a : Vec3f{0.f, 0.f, 0.f};
}

}  // namespace thicket::render::detail
