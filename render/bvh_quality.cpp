// The BVH quality of a frame (see bvh_quality.h).
#include "render/bvh_quality.h"

namespace thicket::render {

BvhQuality resolve_bvh_quality(BvhQuality requested, double frame_rays, size_t primitives) {
  if (requested != BvhQuality::kAuto) return requested;
  if (primitives == 0) return BvhQuality::kMedium;
  const double rays_per_primitive = frame_rays / static_cast<double>(primitives);
  return rays_per_primitive < kLowQualityBelowRaysPerPrimitive ? BvhQuality::kLow
                                                               : BvhQuality::kMedium;
}

const char* bvh_quality_name(BvhQuality quality) {
  switch (quality) {
    case BvhQuality::kAuto: return "auto";
    case BvhQuality::kLow: return "low";
    case BvhQuality::kMedium: return "medium";
    case BvhQuality::kHigh: return "high";
  }
  return "auto";
}

std::optional<BvhQuality> parse_bvh_quality(const std::string& name) {
  for (BvhQuality q : {BvhQuality::kAuto, BvhQuality::kLow, BvhQuality::kMedium, BvhQuality::kHigh}) {
    if (name == bvh_quality_name(q)) return q;
  }
  return std::nullopt;
}

}  // namespace thicket::render
