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
//
// Paths, likewise, for instances: an instance between two shared detail levels is placed twice,
// once with each level's copy, and each camera sample's whole path (its camera ray and every
// shadow and sky ray from its hit) carries one uniform number v that picks one of the two
// (PathShare), so the frame is the blend (1 - w) I_lo + w I_hi, continuous in w, instead of
// jumping from one level to the next. The top kPathSlots bits hold v's slot; an instance's own
// Embree mask (tested by Embree before it enters the instance) holds only path bits, a piece of
// geometry's only camera and secondary bits, so each test sees only its own field.
#pragma once

#include <algorithm>
#include <cstdint>

namespace thicket::render {

struct RayVisibility {
  bool camera = true;  // camera rays see it
  float secondary_begin =
      0.f;  // secondary rays with u in [begin, end) see it; 0 <= begin <= end <= 1
  float secondary_end = 1.f;
  bool everything() const { return camera && secondary_begin <= 0.f && secondary_end >= 1.f; }
};

inline constexpr int kSecondarySlots = 23;
inline constexpr int kPathSlots = 8;
static_assert(1 + kSecondarySlots + kPathSlots == 32, "the three fields fill Embree's 32-bit mask");
inline constexpr uint32_t kCameraRayMask = 1u;
inline constexpr uint32_t kSecondaryRayMask = ((2u << kSecondarySlots) - 1u) & ~kCameraRayMask;
inline constexpr uint32_t kPathMask = ~(kCameraRayMask | kSecondaryRayMask);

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

// The share [begin, end) of the camera paths that see an instance (0 <= begin <= end <= 1).
struct PathShare {
  float begin = 0.f;
  float end = 1.f;
  bool everything() const { return begin <= 0.f && end >= 1.f; }
};

// The path slot of a sample with uniform v in [0, 1), and its bit.
inline int path_slot(float v) {
  return std::clamp(static_cast<int>(v * kPathSlots), 0, kPathSlots - 1);
}
inline uint32_t path_ray_mask(float v) { return 1u << (1 + kSecondarySlots + path_slot(v)); }

// An instance's Embree mask: every bit when every path sees it, else the path slots whose centre
// lies in [begin, end) (complementary shares split the slots, every slot to one).
inline uint32_t embree_instance_mask(const PathShare& share) {
  if (share.everything()) return 0xFFFFFFFFu;
  uint32_t mask = 0u;
  for (int j = 0; j < kPathSlots; ++j) {
    const float centre = (static_cast<float>(j) + 0.5f) / kPathSlots;
    if (centre >= share.begin && centre < share.end) mask |= 1u << (1 + kSecondarySlots + j);
  }
  return mask;
}

}  // namespace thicket::render
