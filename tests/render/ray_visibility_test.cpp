// Geometry seen by some rays only (ray_visibility.h): camera-only geometry casts no shadow,
// secondary-only geometry is invisible but shadows, and a share w of the secondary slots sees
// one set while the rest sees the other.

#include "render/ray_visibility.h"

#include <gtest/gtest.h>

#include <cmath>

#include "render/renderer.h"
#include "test_scenes.h"

namespace thicket::render {
namespace {

using testing::horizontal_quad;
using testing::looking_down;
using testing::no_sky;
using testing::overhead_sun;

// A floor lit by a vertical sun (E = pi, rho = 0.5: radiance 0.5 where lit), no sky, under a
// large occluder at y = 1 between it and the sun. A camera below the occluder sees the floor; one
// above it sees the occluder, or through it when the camera does not see it.
Scene floor_under_occluder(const RayVisibility& occluder) {
  Scene scene;
  scene.meshes.push_back(horizontal_quad(-100.f, 100.f, -100.f, 100.f, 0.f));
  scene.meshes.back().color = {0.5f, 0.5f, 0.5f};
  scene.meshes.back().object_id = 1;
  scene.meshes.push_back(horizontal_quad(-100.f, 100.f, -100.f, 100.f, 1.f));
  scene.meshes.back().color = {0.5f, 0.5f, 0.5f};
  scene.meshes.back().object_id = 2;
  scene.meshes.back().visibility = occluder;
  return scene;
}

TEST(RayVisibility, CameraOnlyGeometryIsSeenAndCastsNoShadow) {
  RayVisibility camera_only;
  camera_only.secondary_end = 0.f;  // no secondary slot
  const Scene scene = floor_under_occluder(camera_only);
  // From below the occluder (at y = 0.5, looking down): the floor, unshadowed.
  const Image below = render(scene, looking_down(0.5f, 8, 40.f), overhead_sun(), no_sky(2));
  for (size_t p = 0; p < below.object_id.size(); ++p) {
    ASSERT_EQ(below.object_id[p], 1u);
    ASSERT_NEAR(below.rgb[3 * p], 0.5f, 1e-6f) << "pixel " << p;
  }
  // From above: the occluder itself, lit.
  const Image above = render(scene, looking_down(3.f, 8, 40.f), overhead_sun(), no_sky(2));
  for (size_t p = 0; p < above.object_id.size(); ++p) ASSERT_EQ(above.object_id[p], 2u);
}

TEST(RayVisibility, SecondaryOnlyGeometryIsInvisibleButShadows) {
  RayVisibility secondary_only;
  secondary_only.camera = false;
  const Scene scene = floor_under_occluder(secondary_only);
  // From above, through the invisible occluder: the floor, in its shadow (sky 0: black).
  const Image image = render(scene, looking_down(3.f, 8, 40.f), overhead_sun(), no_sky(2));
  for (size_t p = 0; p < image.object_id.size(); ++p) {
    ASSERT_EQ(image.object_id[p], 1u);
    ASSERT_EQ(image.rgb[3 * p], 0.f) << "pixel " << p;
  }
}

// A share [0, w) of the secondary slots sees the occluder: the floor's sun visibility is the
// fraction of slots past w, in expectation over the slots' uniform draws. 32 x 32 pixels x 64
// samples = 65,536 shadow rays: the binomial standard deviation of the lit fraction is at most
// 0.002, so 0.01 is 5 sigma; a slot rounding off by one would move the fraction by 1/23 = 0.043.
TEST(RayVisibility, AShareOfTheSecondaryRaysSeesTheOccluder) {
  for (int slots : {0, 7, kSecondarySlots / 2, kSecondarySlots}) {
    RayVisibility share;
    share.camera = false;
    share.secondary_end = static_cast<float>(slots) / kSecondarySlots;
    const Scene scene = floor_under_occluder(share);
    const Image image = render(scene, looking_down(3.f, 32, 40.f), overhead_sun(), no_sky(8));
    double lit = 0;
    for (size_t p = 0; p < image.object_id.size(); ++p) lit += image.rgb[3 * p] / 0.5;
    lit /= static_cast<double>(image.object_id.size());
    EXPECT_NEAR(lit, 1.0 - double(slots) / kSecondarySlots, 0.01) << slots << " slots";
  }
}

TEST(RayVisibility, ComplementaryRangesSplitTheSlots) {
  for (int k = 0; k <= kSecondarySlots; ++k) {
    const float w = static_cast<float>(k) / kSecondarySlots;
    RayVisibility first, rest;
    first.camera = false;
    first.secondary_end = w;
    rest.secondary_begin = w;
    const uint32_t a = embree_geometry_mask(first), b = embree_geometry_mask(rest);
    EXPECT_EQ(a & b, 0u) << k;  // no slot in both
    // Every slot and the camera bit (all ones when `rest` is everything, k = 0).
    EXPECT_EQ((a | b) & ((2u << kSecondarySlots) - 1u), (2u << kSecondarySlots) - 1u) << k;
    EXPECT_EQ(__builtin_popcount(a), k) << k;  // the share, in slots
    EXPECT_TRUE(b & kCameraRayMask);
  }
  // Every secondary ray has exactly one slot bit, never the camera's.
  for (float u : {0.f, 0.2f, 0.5f, 0.999999f}) {
    const uint32_t m = secondary_ray_mask(u);
    EXPECT_EQ(__builtin_popcount(m), 1);
    EXPECT_FALSE(m & kCameraRayMask);
  }
}

TEST(RayVisibility, InvalidRangesAreRefused) {
  RayVisibility bad;
  bad.secondary_begin = 0.6f;
  bad.secondary_end = 0.4f;
  const Scene scene = floor_under_occluder(bad);
  EXPECT_THROW(render(scene, looking_down(3.f, 4, 40.f), overhead_sun(), no_sky(1)),
               std::invalid_argument);
}

}  // namespace
}  // namespace thicket::render
