// Instances seen by a share of the camera paths (ray_visibility.h, PathShare): the frame is the
// blend of the two placements, and a path keeps its choice for its shadow rays.

#include <gtest/gtest.h>

#include <cmath>

#include "render/instance.h"
#include "render/ray_visibility.h"
#include "render/renderer.h"
#include "test_scenes.h"

namespace thicket::render {
namespace {

using testing::horizontal_quad;
using testing::looking_down;
using testing::no_sky;
using testing::overhead_sun;

// Two prototypes, each a large horizontal quad: `low` at y = 1 (albedo 0.2) and `high` at y = 2
// (albedo 0.8), each placed once at the origin, `high` seen by the paths [0, w), `low` by the
// rest. Seen from above under an overhead sun, a path that sees `high` is lit by it; a path that
// sees `low` must not be shadowed by `high` (its shadow ray is the same path).
Scene two_levels(float w) {
  Scene scene;
  TriangleMesh low = horizontal_quad(-100.f, 100.f, -100.f, 100.f, 1.f);
  low.color = {0.2f, 0.2f, 0.2f};
  TriangleMesh high = horizontal_quad(-100.f, 100.f, -100.f, 100.f, 2.f);
  high.color = {0.8f, 0.8f, 0.8f};
  scene.prototypes.push_back(Prototype{{low}, {}, {}});
  scene.prototypes.push_back(Prototype{{high}, {}, {}});
  Instance a, b;
  a.prototype = 1, a.paths = {0.f, w};
  b.prototype = 0, b.paths = {w, 1.f};
  scene.instances = {a, b};
  return scene;
}

// 32 x 32 pixels x 64 samples: 65,536 paths, so the share seeing `high` has a binomial standard
// deviation of at most 0.002 and the mean radiance one of at most 0.6 x 0.002 = 0.0012; 0.006 is
// 5 sigma. Shadow rays drawing their own path (not the sample's) would darken the `low` paths by
// the share w of `high` in front of the sun: at w = 3/8 the mean would fall by 0.2 x 3/8 x 5/8 =
// 0.047, far outside.
TEST(PathShare, TheFrameIsTheBlendOfTheTwoPlacementsAndAPathKeepsItsChoice) {
  for (int slots : {0, 3, kPathSlots / 2, kPathSlots}) {
    const float w = static_cast<float>(slots) / kPathSlots;
    const Image image =
        render(two_levels(w), looking_down(5.f, 32, 40.f), overhead_sun(), no_sky(8));
    double mean = 0;
    for (size_t p = 0; p < image.object_id.size(); ++p) mean += image.rgb[3 * p];
    mean /= static_cast<double>(image.object_id.size());
    EXPECT_NEAR(mean, w * 0.8 + (1.0 - w) * 0.2, 0.006) << slots << " slots";
  }
}

// An occluder seen by shadow rays only (RayVisibility), placed as an instance for the paths
// [0, w), over a floor every ray sees: the floor is lit on the paths that do not see it, 1 - w of
// them. A shadow ray without its sample's path bit would never see the occluder (lit 1) or always
// (lit 0). The same 65,536 paths and 5-sigma tolerance as above, on a radiance of 0.5.
TEST(PathShare, ShadowRaysSeeTheInstancesOfTheirPath) {
  for (int slots : {0, 3, kPathSlots}) {
    const float w = static_cast<float>(slots) / kPathSlots;
    Scene scene;
    scene.meshes.push_back(horizontal_quad(-100.f, 100.f, -100.f, 100.f, 0.f));
    scene.meshes.back().color = {0.5f, 0.5f, 0.5f};
    TriangleMesh occluder = horizontal_quad(-100.f, 100.f, -100.f, 100.f, 1.f);
    occluder.visibility.camera = false;
    scene.prototypes.push_back(Prototype{{occluder}, {}, {}});
    Instance placed;
    placed.paths = {0.f, w};
    scene.instances = {placed};
    const Image image = render(scene, looking_down(5.f, 32, 40.f), overhead_sun(), no_sky(8));
    double mean = 0;
    for (size_t p = 0; p < image.object_id.size(); ++p) mean += image.rgb[3 * p];
    mean /= static_cast<double>(image.object_id.size());
    EXPECT_NEAR(mean, 0.5 * (1.0 - w), 0.004) << slots << " slots";
  }
}

// The camera, secondary and path fields of a ray mask never overlap, and complementary path
// shares split the path slots.
TEST(PathShare, MasksOfTheThreeFieldsAreDisjoint) {
  EXPECT_EQ(kCameraRayMask & kSecondaryRayMask, 0u);
  EXPECT_EQ((kCameraRayMask | kSecondaryRayMask) & kPathMask, 0u);
  EXPECT_EQ(kCameraRayMask | kSecondaryRayMask | kPathMask, 0xFFFFFFFFu);
  for (int k = 0; k <= kPathSlots; ++k) {
    const float w = static_cast<float>(k) / kPathSlots;
    const uint32_t a = embree_instance_mask({0.f, w}), b = embree_instance_mask({w, 1.f});
    if (k > 0 && k < kPathSlots) {
      EXPECT_EQ(a & b, 0u) << k;         // no path slot in both
      EXPECT_EQ(a | b, kPathMask) << k;  // every path slot in one
      EXPECT_EQ(__builtin_popcount(a), k) << k;
    }
  }
  for (float v : {0.f, 0.3f, 0.999999f}) {
    const uint32_t m = path_ray_mask(v);
    EXPECT_EQ(__builtin_popcount(m), 1);
    EXPECT_EQ(m & ~kPathMask, 0u);
  }
  // A share of everything is every bit: traced as an instance always was.
  EXPECT_EQ(embree_instance_mask({}), 0xFFFFFFFFu);
}

}  // namespace
}  // namespace thicket::render
