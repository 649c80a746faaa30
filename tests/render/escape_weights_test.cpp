// Escape weights (render/escape_weights.h) against analytic radiance: an escaping shadow or sky
// ray from weighted geometry counts its bin's weight, a blocked one 0, and no other geometry's
// rays change.
#include "render/escape_weights.h"

#include <gtest/gtest.h>

#include <cmath>

#include "render/renderer.h"
#include "test_scenes.h"

namespace thicket::render {
namespace {

using testing::horizontal_quad;
using testing::looking_down;
using testing::on_plane_y;

constexpr float kPi = 3.14159265358979323846f;
// As in shading_test.cpp: every sample computes the same float expression, so a pixel is exact
// to a few ulps; any error in the weighting is >= 0.02.
constexpr float kRoundingTolerance = 1e-6f;

// Sun 45 degrees from the vertical, towards +x; E = pi so that rho / pi * E = rho.
Lighting sun_at_45_degrees() {
  Lighting lighting;
  lighting.sun_direction = {std::sqrt(0.5f), std::sqrt(0.5f), 0.f};
  lighting.sun_irradiance = {kPi, kPi, kPi};
  lighting.sky_radiance = {0.2f, 0.2f, 0.2f};
  return lighting;
}

TEST(EscapeWeights, BinsAreUniformInTheCosine) {
  EXPECT_EQ(cosine_bin(-1.f, 4), 0);
  EXPECT_EQ(cosine_bin(-0.51f, 4), 0);
  EXPECT_EQ(cosine_bin(-0.49f, 4), 1);
  EXPECT_EQ(cosine_bin(0.01f, 4), 2);
  EXPECT_EQ(cosine_bin(0.51f, 4), 3);
  EXPECT_EQ(cosine_bin(1.f, 4), 3);  // the closed end belongs to the last bin
  EXPECT_EQ(cosine_bin(1.5f, 4), 3);
  EXPECT_EQ(cosine_bin(-7.f, 4), 0);
  // View-major: the view's bin picks the row, the elevation's the column.
  EXPECT_EQ(escape_bin(-1.f, 1.f), kEscapeElevationBins - 1);
  EXPECT_EQ(escape_bin(1.f, -1.f), (kEscapeViewBins - 1) * kEscapeElevationBins);
  EXPECT_EQ(escape_bin(0.6f, 0.1f), 3 * kEscapeElevationBins + 2);
}

// Sky rays: with nothing to block them every one escapes, so the sky term is exactly
// rho L_sky w for weights w equal in every bin, and the sun's rho / pi E cos(theta) w.
TEST(EscapeWeights, EveryEscapingRayCountsItsWeight) {
  Scene scene;
  scene.meshes.push_back(horizontal_quad(-100.f, 100.f, -100.f, 100.f, 0.f));
  scene.meshes.back().color = {0.5f, 0.5f, 0.5f};
  scene.meshes.back().escape.active = true;
  scene.meshes.back().escape.by_bin = EscapeWeights::filled(0.5f);
  const PinholeCamera camera = looking_down(5.f, 16, 40.f);
  RenderSettings settings;
  settings.sky_samples = 4;
  settings.shadows = true;
  const Image image = render(scene, camera, sun_at_45_degrees(), settings);
  const float expected = 0.5f * (0.5f * std::sqrt(0.5f) + 0.5f * 0.2f);
  for (int p = 0; p < camera.width * camera.height; ++p) {
    ASSERT_NEAR(image.rgb[3 * p], expected, kRoundingTolerance) << "pixel " << p;
  }
}

// The sun's bin is its angle to the way back to the camera and to the geometry's up axis: looking
// straight down with a narrow view, cos(v, sun) is about cos 45 = 0.71 in every pixel (view bin 3)
// and cos(up, sun) is cos 45 (elevation bin 3), whose weight alone must be used. A second, unweighted floor beside it keeps its light, and the weighted quad's
// shadow on it stays whole (a shadow ray from unweighted geometry is never weighted).
TEST(EscapeWeights, TheSunTakesItsBinAndOtherGeometryIsUnchanged) {
  Scene scene;
  scene.meshes.push_back(horizontal_quad(-100.f, 100.f, -100.f, 100.f, 0.f));  // unweighted
  scene.meshes.back().color = {0.5f, 0.5f, 0.5f};
  scene.meshes.push_back(horizontal_quad(0.2f, 1.f, -3.f, 3.f, 1.f));  // weighted, raised
  scene.meshes.back().color = {0.5f, 0.5f, 0.5f};
  scene.meshes.back().escape.active = true;
  scene.meshes.back().escape.by_bin = EscapeWeights::filled(4.f);
  scene.meshes.back().escape.by_bin[size_t(escape_bin(0.71f, 0.71f))] = 0.25f;
  const PinholeCamera camera = looking_down(8.f, 32, 16.f);
  RenderSettings settings;
  settings.sky_samples = 0;  // the sky term is exactly rho L_sky = 0.1
  settings.shadows = true;
  const Image image = render(scene, camera, sun_at_45_degrees(), settings);
  const float lit = 0.5f * std::sqrt(0.5f) + 0.1f;
  const float weighted = 0.25f * 0.5f * std::sqrt(0.5f) + 0.1f;
  int on_quad = 0, on_floor = 0, in_shadow = 0;
  for (int y = 0; y < camera.height; ++y) {
    for (int x = 0; x < camera.width; ++x) {
      // Classify by the pixel's footprint on the quad's and the floor's planes.
      float q0 = 1e9f, q1 = -1e9f, f0 = 1e9f, f1 = -1e9f;
      for (int corner = 0; corner < 4; ++corner) {
        const float px = static_cast<float>(x + (corner & 1)), py = static_cast<float>(y + (corner >> 1));
        const Vec3f q = on_plane_y(camera, px, py, 1.f), f = on_plane_y(camera, px, py, 0.f);
        q0 = std::min(q0, q[0]), q1 = std::max(q1, q[0]);
        f0 = std::min(f0, f[0]), f1 = std::max(f1, f[0]);
      }
      const float v = image.rgb[3 * (y * camera.width + x)];
      if (q0 > 0.2f + 1e-3f && q1 < 1.f - 1e-3f) {
        ++on_quad;
        EXPECT_NEAR(v, weighted, kRoundingTolerance) << x << "," << y;
      } else if (q1 < 0.2f - 1e-3f || q0 > 1.f + 1e-3f) {
        // On the floor: its shadow is the quad moved 1 along -x (45 degrees, height 1).
        if (f0 > -0.8f + 1e-3f && f1 < 0.f - 1e-3f) {
          ++in_shadow;
          EXPECT_NEAR(v, 0.1f, kRoundingTolerance) << x << "," << y;
        } else if (f1 < -0.8f - 1e-3f || f0 > 0.f + 1e-3f) {
          ++on_floor;
          EXPECT_NEAR(v, lit, kRoundingTolerance) << x << "," << y;
        }
      }
    }
  }
  EXPECT_GT(on_quad, 20);
  EXPECT_GT(on_floor, 100);
  EXPECT_GT(in_shadow, 20);
}

// An instance's up axis is its transform's +y: a quad turned 30 degrees about z has up
// (-sin 30, cos 30, 0), at cos(up, sun) = cos 75 = 0.26 (elevation bin 2, where world +y would
// give bin 3), and it is lit by the sun at the same cosine, its normal being its up.
TEST(EscapeWeights, AnInstanceTakesItsElevationFromItsOwnUpAxis) {
  Scene scene;
  Prototype quad;
  quad.meshes.push_back(horizontal_quad(-3.f, 3.f, -3.f, 3.f, 0.f));
  quad.meshes.back().color = {0.5f, 0.5f, 0.5f};
  quad.meshes.back().escape.active = true;
  quad.meshes.back().escape.by_bin = EscapeWeights::filled(4.f);
  const float c = std::cos(kPi / 6.f), s = std::sin(kPi / 6.f);
  const Vec3f up{-s, c, 0.f};
  const Vec3f sun{std::sqrt(0.5f), std::sqrt(0.5f), 0.f};
  const float cos_up = up[0] * sun[0] + up[1] * sun[1];
  quad.meshes.back().escape.by_bin[size_t(escape_bin(0.71f, cos_up))] = 0.5f;
  scene.prototypes.push_back(quad);
  Instance instance;
  instance.prototype = 0;
  instance.transform = {c, -s, 0.f, 0.f, s, c, 0.f, 0.f, 0.f, 0.f, 1.f, 0.f};  // 30 deg about z
  scene.instances.push_back(instance);
  const PinholeCamera camera = looking_down(8.f, 16, 16.f);
  RenderSettings settings;
  settings.sky_samples = 0;
  settings.shadows = true;
  const Image image = render(scene, camera, sun_at_45_degrees(), settings);
  const float expected = 0.5f * cos_up * 0.5f + 0.1f;
  int covered = 0;
  for (int p = 0; p < camera.width * camera.height; ++p) {
    if (image.alpha[p] < 1.f) continue;
    ++covered;
    EXPECT_NEAR(image.rgb[3 * p], expected, kRoundingTolerance) << "pixel " << p;
  }
  EXPECT_GT(covered, 100);
}

}  // namespace
}  // namespace thicket::render
