// The BVH quality of a frame (see bvh_quality.h).
#include "render/bvh_quality.h"

namespace thicket::render {

BvhQuality resolve_bvh_quality(BvhQuality requested, double frame_rays,
                               const BvhPrimitives& primitives) {
  if (requested != BvhQuality::kAuto) return requested;
  // Each primitive's build time saved against the rays that trace more slowly through it: the
  // costs add up per primitive, so the frame's break-even is the sum of the primitives'.
  const double break_even = kLowBreakEvenConnected * static_cast<double>(primitives.connected) +
                            kLowBreakEvenLoose * static_cast<double>(primitives.loose);
  return frame_rays < break_even ? BvhQuality::kLow : BvhQuality::kMedium;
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
