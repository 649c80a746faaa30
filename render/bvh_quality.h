// Which BVH Embree builds for a frame: the trade between building it and tracing through it.
//
// Why: thicket rebuilds a frame's geometry every frame (the stochastic step changes which elements
// exist and how large they are), so the BVH is paid for by one frame's rays only. Embree's binned
// SAH build (MEDIUM) traces faster than its Morton build (LOW) but takes about six times as long;
// on a simplified frame of a few million elements traced at a few rays per element the build is
// the larger part of the frame (bench/render.md, "BVH build quality"). Which is cheaper depends
// on how many rays go through the BVH per primitive it holds, so `kAuto` decides by that count:
// the whole frame's rays (never a tile's, so that every tile of a frame builds the same BVH and
// the assembled frame is the whole render's), against the primitives of every scene built.
//
// The choice changes a ray's hit only where two surfaces lie at exactly the same distance (a ray
// through an edge two triangles share, coplanar faces that overlap): which of them the traversal
// meets first depends on the tree. So an image is bit-identical for a given quality, scene and
// settings, on any thread count, and the same as another quality's but for such ties (the
// landscape's simplified field: RMSE against its unsimplified frame 0.0423061 at MEDIUM,
// 0.0423063 at LOW).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

namespace thicket::render {

enum class BvhQuality { kAuto, kLow, kMedium, kHigh };

// Below this many rays per primitive kAuto builds LOW, at or above it MEDIUM. Measured with
// `build/tests/thicket_render_bench --benchmark_filter=BvhQuality` (bench/render.md, "BVH build
// quality"), whole frames with shadows and sky rays, one thread: LOW builds 3.3x (1M-triangle
// mesh) and 3x (1M loose leaves) faster but traces 1.5x and 1.18x slower, so the frame breaks
// even at about 2.8 rays per primitive on the mesh and 6.5 on the leaves. The threshold is the
// mesh's, where a wrong LOW costs most; curves build the same BVH at either quality (Embree 3's
// curve builder has no Morton path), and HIGH (spatial splits) was never more than 4 % faster a
// frame than MEDIUM, so kAuto never chooses it.
inline constexpr double kLowQualityBelowRaysPerPrimitive = 3.0;

// The quality Embree builds with for a frame whose whole image traces `frame_rays` rays (an
// estimate: camera rays times one plus the secondary rays per hit) through `primitives`
// triangles, quads and curve segments. An explicit quality is returned as it is.
BvhQuality resolve_bvh_quality(BvhQuality requested, double frame_rays, size_t primitives);

// "auto", "low", "medium", "high".
const char* bvh_quality_name(BvhQuality quality);
std::optional<BvhQuality> parse_bvh_quality(const std::string& name);

}  // namespace thicket::render
