// Which rays see a piece of geometry: camera rays, secondary (shadow and sky) rays, or a share of
// the secondary rays.
//
// Why: a simplified aggregate can hand the renderer two disjoint subsets of its elements
// (stochastic/occluders.h), the kept elements the camera sees and a second set that shadow and sky
// rays see in their place, so that a ray leaving a kept element meets the rest of the aggregate as
// densely as in the unsimplified scene. Between two such models the renderer blends continuously:
// each secondary ray carries a uniform number u (a hash of the pixel, sample and ray, sampling.h)
// and sees the geometry whose [secondary_begin, secondary_end) holds u, so a fraction w of the
// secondary rays can see one set and 1 - w the other.
//
// Embree ray masks carry it: bit 0 is the camera's, bits 1..kSecondarySlots one slot of u each
// (u is rounded to 1/kSecondarySlots). Geometry seen by every ray (the default) has every bit set,
// so a scene that never uses anything else traces exactly as it would without masks.
#pragma once

#include <algorithm>
#include <cstdint>

namespace thicket::render {

struct RayVisibility {
  bool camera = true;            // camera rays see it
  float secondary_begin = 0.f;   // secondary rays with u in [begin, end) see it; 0 <= begin <= end <= 1
  float secondary_end = 1.f;
  bool everything() const { return camera && secondary_begin <= 0.f && secondary_end >= 1.f; }
};

inline constexpr int kSecondarySlots = 31;
inline constexpr uint32_t kCameraRayMask = 1u;

// The slot of a secondary ray with uniform u in [0, 1).
inline int secondary_slot(float u) {
  return std::clamp(static_cast<int>(u * kSecondarySlots), 0, kSecondarySlots - 1);
}
inline uint32_t secondary_ray_mask(float u) { return 2u << secondary_slot(u); }

// The geometry's Embree mask: the camera bit, and each slot whose centre lies in [begin, end), so
// that complementary ranges [0, w) and [w, 1) split the slots between them, every slot to one.
inline uint32_t embree_geometry_mask(const RayVisibility& v) {
  if (v.everything()) return 0xFFFFFFFFu;
  uint32_t mask = v.camera ? kCameraRayMask : 0u;
  for (int j = 0; j < kSecondarySlots; ++j) {
    const float centre = (static_cast<float>(j) + 0.5f) / kSecondarySlots;
    if (centre >= v.secondary_begin && centre < v.secondary_end) mask |= 2u << j;
  }
  return mask;
}

}  // namespace thicket::render
