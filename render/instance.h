// Two-level instancing: a prototype (an asset at one detail level) is built once into its own
// Embree scene and placed many times by instances, each a 3x4 transform. 1,000 placements of a
// 100k-leaf plant then cost one 100k-leaf BVH plus 1,000 small nodes, not 100M leaves.
//
// Embree 3.13 on Debian allows one level of instancing: prototypes hold geometry only, never
// instances. Instances at different detail levels share what they can by pointing at the same
// prototype (for example one prototype per quantized lambda level).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "render/curve_set.h"
#include "render/quad_mesh.h"
#include "render/ray_visibility.h"
#include "render/triangle_mesh.h"

namespace thicket::render {

// Geometry in the prototype's own (object) space. The same lifetime rules as for top-level
// geometry apply: it must stay alive and unchanged until render() returns.
struct Prototype {
  std::vector<TriangleMesh> meshes;
  std::vector<QuadMesh> quads;
  std::vector<CurveSet> curves;
};

// Row-major 3x4 affine transform: world = M * object + t, stored as
// {m00, m01, m02, t0, m10, m11, m12, t1, m20, m21, m22, t2}.
using Transform3x4 = std::array<float, 12>;

inline constexpr Transform3x4 kIdentityTransform{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};

// M * p + t: where the transform puts the point p (x, y, z; 3 floats from `p`).
inline std::array<float, 3> transform_point(const Transform3x4& m, const float* p) {
  std::array<float, 3> out;
  for (int r = 0; r < 3; ++r) {
    out[r] = m[4 * r] * p[0] + m[4 * r + 1] * p[1] + m[4 * r + 2] * p[2] + m[4 * r + 3];
  }
  return out;
}

struct Instance {
  uint32_t prototype = 0;                       // index into Scene::prototypes
  Transform3x4 transform = kIdentityTransform;  // at frame time 0
  // Rigid (or any affine) motion: the transform at frame time 1. Embree interpolates the matrix
  // entries linearly between the two, which is exact for translations and approximate for large
  // rotations (the object shrinks mid-rotation); split the frame into shorter frames for those.
  std::optional<Transform3x4> transform_end;
  // Written to the object-id channel for hits on this instance (each plant is an object);
  // 0xFFFFFFFF (kNoObject) = use the prototype geometry's own object_id.
  uint32_t object_id = 0xFFFFFFFFu;
  // The share of camera paths that see this placement (ray_visibility.h): an instance between two
  // shared detail levels is placed once per level, the two shares complementary.
  PathShare paths;
};

}  // namespace thicket::render
