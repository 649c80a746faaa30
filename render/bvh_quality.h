// Which BVH Embree builds for a frame: the trade between building it and tracing through it.
//
// Why: thicket rebuilds a frame's geometry every frame (the stochastic step changes which elements
// exist and how large they are), so the BVH is paid for by one frame's rays only. Embree's binned
// SAH build (MEDIUM) traces faster than its Morton build (LOW) but takes three to six times as long to build;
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

// The rays per primitive below which LOW makes the cheaper frame, by the kind of surface. Measured
// with `build/tests/thicket_render_bench --benchmark_filter=BvhQuality` (bench/render.md, "BVH
// build quality"), whole frames with shadows and sky rays, one thread: LOW builds 3.3x (a
// 1M-triangle heightfield) and 3x (1M loose leaves) faster than MEDIUM but traces 1.5x and 1.18x
// slower, so a frame breaks even at about 2.8 rays per primitive on the connected mesh and 6.5 on
// the loose leaves. Curves build the same BVH at either quality (Embree 3's curve builder has no
// Morton path), and HIGH (spatial splits) was never more than 4 % faster a frame than MEDIUM, so
// kAuto never chooses it.
inline constexpr double kLowBreakEvenConnected = 2.8;
inline constexpr double kLowBreakEvenLoose = 6.5;

// A frame's primitives whose BVH the quality changes: triangles and quads of connected meshes
// (a vertex shared by more than two faces on average: terrain, decimated meshes), of loose
// elements (at most two: leaves, cards, a simplified aggregate), and instances (counted as
// connected). Curves are not counted: their build does not depend on the quality.
struct BvhPrimitives {
  size_t connected = 0, loose = 0;
};

// The quality Embree builds with for a frame whose whole image traces about `frame_rays` rays
// (camera rays times one plus the secondary rays per hit): LOW when that is below the primitives'
// summed break-evens, MEDIUM otherwise. An explicit quality is returned as it is.
BvhQuality resolve_bvh_quality(BvhQuality requested, double frame_rays,
                               const BvhPrimitives& primitives);

// "auto", "low", "medium", "high".
const char* bvh_quality_name(BvhQuality quality);
std::optional<BvhQuality> parse_bvh_quality(const std::string& name);

}  // namespace thicket::render
