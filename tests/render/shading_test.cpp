// Analytic scenes with known radiance: the shading formula, shadows, sky visibility and colours.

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

// Sun 60 degrees from the vertical, in the +x direction.
Lighting sixty_degree_sun() {
  Lighting lighting;
  lighting.sun_direction = {std::sin(kPi / 3.f), std::cos(kPi / 3.f), 0.f};
  lighting.sun_irradiance = {kPi, kPi, kPi};
  lighting.sky_radiance = {0.2f, 0.2f, 0.2f};
  return lighting;
}

Scene floor_scene() {
  Scene scene;
  scene.meshes.push_back(horizontal_quad(-100.f, 100.f, -100.f, 100.f, 0.f));
  scene.meshes.back().color = {0.5f, 0.5f, 0.5f};
  return scene;
}

// Every sample of every pixel computes the same float expression, so the pixel equals
// 0.5/pi * pi * cos60 + 0.5 * 0.2 = 0.25 + 0.1 = 0.35 up to float rounding of that expression
// (a few ulps, ulp(0.35) = 3e-8). 1e-6 allows ~30 ulps; any modelling error (missing cosine, pi,
// sky term, self-shadowing) is >= 0.05.
constexpr float kRoundingTolerance = 1e-6f;

TEST(Shading, AnalyticRadianceOfALitFloor) {
  const Scene scene = floor_scene();
  const PinholeCamera camera = looking_down(5.f, 24, 40.f);
  RenderSettings settings;
  settings.sky_samples = 4;  // no occluders: every sky ray escapes, so visibility is exactly 1
  settings.shadows = true;   // shadow rays must not hit the floor itself (acne)
  const Image image = render(scene, camera, sixty_degree_sun(), settings);
  for (int p = 0; p < camera.width * camera.height; ++p) {
    ASSERT_EQ(image.alpha[p], 1.f) << "pixel " << p;
    for (int c = 0; c < 3; ++c) {
      ASSERT_NEAR(image.rgb[3 * p + c], 0.35f, kRoundingTolerance) << "pixel " << p << " c " << c;
    }
  }
}

// The lit face is the one facing the camera: seen from below, the floor's lower side faces away
// from the sun and gets sky light only.
TEST(Shading, TwoSidedNormalFacesTheRay) {
  const Scene scene = floor_scene();
  PinholeCamera camera = looking_down(-5.f, 8, 40.f);  // below the floor, looking up
  camera.look_at = {0.f, 0.f, 0.f};
  RenderSettings settings;
  settings.sky_samples = 0;
  const Image image = render(scene, camera, sixty_degree_sun(), settings);
  for (int p = 0; p < camera.width * camera.height; ++p) {
    ASSERT_NEAR(image.rgb[3 * p], 0.1f, kRoundingTolerance) << "pixel " << p;
  }
}

// An occluder above the floor and out of view, towards the sun, shadows part of the floor.
//
//        sun (60 deg from vertical, +x)
//           \        occluder: y = 2, x in [2, 5], z in [-0.5, 0.5]
//   camera   \  ====
//     |       \  (shadow ray)
//   --+--------\-------- floor y = 0: shadow x in [2 - 2 tan60, 5 - 2 tan60], z in [-0.5, 0.5]
//
// With sky_samples = 0 the sky term is exactly rho * L_sky = 0.1 in shadow and the lit value is
// 0.35. Pixels whose whole footprint is in the shadow must read 0.1, pixels whose footprint misses
// it 0.35, and the rest lie between.
TEST(Shading, ShadowedPixelsGetSkyOnly) {
  Scene scene = floor_scene();
  scene.meshes.push_back(horizontal_quad(2.f, 5.f, -0.5f, 0.5f, 2.f));
  const PinholeCamera camera = looking_down(5.f, 32, 40.f);
  RenderSettings settings;
  settings.sky_samples = 0;
  const Image image = render(scene, camera, sixty_degree_sun(), settings);

  const float shift = 2.f * std::tan(kPi / 3.f);
  const float sx0 = 2.f - shift, sx1 = 5.f - shift, sz0 = -0.5f, sz1 = 0.5f;
  int shadowed = 0, lit = 0, partial = 0;
  for (int y = 0; y < camera.height; ++y) {
    for (int x = 0; x < camera.width; ++x) {
      // The footprint is a convex quadrilateral: test its corners against the shadow rectangle.
      float min_x = 1e9f, max_x = -1e9f, min_z = 1e9f, max_z = -1e9f;
      for (int corner = 0; corner < 4; ++corner) {
        const Vec3f p = on_plane_y(camera, static_cast<float>(x + (corner & 1)),
                                   static_cast<float>(y + (corner >> 1)), 0.f);
        min_x = std::min(min_x, p[0]), max_x = std::max(max_x, p[0]);
        min_z = std::min(min_z, p[2]), max_z = std::max(max_z, p[2]);
      }
      const float margin = 1e-4f;  // keep footprints that touch an edge out of both classes
      const bool inside = min_x > sx0 + margin && max_x < sx1 - margin && min_z > sz0 + margin &&
                          max_z < sz1 - margin;
      const bool outside = max_x < sx0 - margin || min_x > sx1 + margin || max_z < sz0 - margin ||
                           min_z > sz1 + margin;
      const float v = image.rgb[3 * (y * camera.width + x)];
      ASSERT_EQ(image.object_id[y * camera.width + x], 0u);  // the occluder is out of view
      if (inside) {
        ++shadowed;
        EXPECT_NEAR(v, 0.1f, kRoundingTolerance) << x << "," << y;
      } else if (outside) {
        ++lit;
        EXPECT_NEAR(v, 0.35f, kRoundingTolerance) << x << "," << y;
      } else {
        ++partial;
        EXPECT_GE(v, 0.1f - kRoundingTolerance);
        EXPECT_LE(v, 0.35f + kRoundingTolerance);
      }
    }
  }
  EXPECT_GT(shadowed, 50);  // the shadow covers ~1 x 2.9 of the 3.6 x 3.6 visible floor
  EXPECT_GT(lit, 50);
  EXPECT_GT(partial, 0);

  // Shadows off: the occluder no longer matters.
  settings.shadows = false;
  const Image unshadowed = render(scene, camera, sixty_degree_sun(), settings);
  for (int p = 0; p < camera.width * camera.height; ++p) {
    ASSERT_NEAR(unshadowed.rgb[3 * p], 0.35f, kRoundingTolerance);
  }
}

// Sky visibility at the centre of the floor of a box open on top.
//
//      open top, side 2a
//   |             |   walls: height h
//   |      .      |   floor: [-a, a]^2 at y = 0, point at its centre
//   +-------------+
//
// The unoccluded fraction of a cosine-weighted hemisphere is the view factor from a
// differential area to the opening. For a parallel a x a rectangle at distance h with one corner
// above the point (A = B = a/h) it is
//   F1 = 1/(2 pi) [A/sqrt(1+A^2) atan(B/sqrt(1+A^2)) + B/sqrt(1+B^2) atan(A/sqrt(1+B^2))],
// and the centred 2a x 2a opening is four of them:
//   F = (4/pi) A/sqrt(1+A^2) atan(A/sqrt(1+A^2)),   a = h = 1: F = 0.55413.
// (A uniform, not cosine-weighted, hemisphere would see 1/3 instead.)
TEST(Shading, SkyVisibilityInAnOpenBox) {
  const float a = 1.f, h = 1.f;
  Scene scene;
  scene.meshes.push_back(horizontal_quad(-a, a, -a, a, 0.f));
  TriangleMesh walls;
  testing::add_quad(walls, {-a, 0, -a}, {a, 0, -a}, {a, h, -a}, {-a, h, -a});
  testing::add_quad(walls, {-a, 0, a}, {a, 0, a}, {a, h, a}, {-a, h, a});
  testing::add_quad(walls, {-a, 0, -a}, {-a, 0, a}, {-a, h, a}, {-a, h, -a});
  testing::add_quad(walls, {a, 0, -a}, {a, 0, a}, {a, h, a}, {a, h, -a});
  scene.meshes.push_back(walls);
  for (TriangleMesh& m : scene.meshes) m.color = {1.f, 1.f, 1.f};

  Lighting lighting;
  lighting.sun_irradiance = {0.f, 0.f, 0.f};
  lighting.sky_radiance = {1.f, 1.f, 1.f};  // radiance = albedo * visibility = visibility
  // One pixel, 0.5 degrees: its footprint on the floor is 0.013 wide, where F varies by < 1e-4.
  const PinholeCamera camera = looking_down(3.f, 1, 0.5f);
  RenderSettings settings;
  settings.samples_per_axis = 8;
  settings.sky_samples = 256;  // 64 x 256 = 16384 Bernoulli trials

  const double A = a / h;
  const double s = A / std::sqrt(1 + A * A);
  const double expected = 4.0 / M_PI * s * std::atan(s);
  ASSERT_NEAR(expected, 0.55413, 1e-5);
  // Standard error sqrt(F (1 - F) / 16384) = 0.0039; 4 sigma = 0.0155.
  const double tolerance = 4 * std::sqrt(expected * (1 - expected) / 16384.0);
  for (uint64_t seed : {0u, 1u, 2u}) {
    settings.seed = seed;
    const Image image = render(scene, camera, lighting, settings);
    EXPECT_EQ(image.object_id[0], 0u);  // we see the floor, not a wall
    EXPECT_NEAR(image.rgb[0], expected, tolerance) << "seed " << seed;
  }
}

// Face colours win over vertex colours, which are interpolated with Embree's barycentrics.
TEST(Shading, ColourSources) {
  Lighting lighting;
  lighting.sun_irradiance = {0.f, 0.f, 0.f};
  lighting.sky_radiance = {1.f, 1.f, 1.f};  // radiance = albedo
  RenderSettings settings;
  settings.sky_samples = 0;
  settings.samples_per_axis = 1;  // one sample per pixel: the albedo at one known point
  const PinholeCamera camera = looking_down(5.f, 16, 40.f);

  // Vertex colours linear in x and z: R = (x + 4) / 8, G = (z + 4) / 8, B = 0.25. Barycentric
  // interpolation reproduces a linear function exactly on both triangles, so every hit point's
  // albedo is known; swapped or mis-weighted u, v would break it on at least one triangle.
  TriangleMesh quad = horizontal_quad(-4.f, 4.f, -4.f, 4.f, 0.f);
  for (size_t v = 0; v < quad.positions.size() / 3; ++v) {
    const float x = quad.positions[3 * v], z = quad.positions[3 * v + 2];
    quad.vertex_colors.insert(quad.vertex_colors.end(), {(x + 4.f) / 8.f, (z + 4.f) / 8.f, 0.25f});
  }
  Scene scene;
  scene.meshes.push_back(quad);
  Image image = render(scene, camera, lighting, settings);
  // With one sample per pixel the sample sits at a jittered position: bound the albedo by the
  // pixel footprint instead (it is < 0.23 wide, so the colour varies by < 0.03 across it).
  for (int y = 0; y < camera.height; ++y) {
    for (int x = 0; x < camera.width; ++x) {
      const Vec3f c0 = on_plane_y(camera, x + 0.f, y + 0.f, 0.f);
      const Vec3f c1 = on_plane_y(camera, x + 1.f, y + 1.f, 0.f);
      const float* rgb = &image.rgb[3 * (y * camera.width + x)];
      EXPECT_GE(rgb[0], std::min(c0[0], c1[0]) / 8.f + 0.5f - 1e-5f);
      EXPECT_LE(rgb[0], std::max(c0[0], c1[0]) / 8.f + 0.5f + 1e-5f);
      EXPECT_GE(rgb[1], std::min(c0[2], c1[2]) / 8.f + 0.5f - 1e-5f);
      EXPECT_LE(rgb[1], std::max(c0[2], c1[2]) / 8.f + 0.5f + 1e-5f);
      EXPECT_NEAR(rgb[2], 0.25f, 1e-6f);
    }
  }

  // Face colours: triangle 0 (p0 p1 p2) is below-right of the x = z diagonal, triangle 1 above.
  scene.meshes[0].face_colors = {1.f, 0.f, 0.f, 0.f, 1.f, 0.f};
  image = render(scene, camera, lighting, settings);
  // Pixel (15, 0) sees large x, small z: triangle 0 (x > z). Pixel (0, 15): triangle 1.
  const float* top_right = &image.rgb[3 * 15];
  const float* bottom_left = &image.rgb[3 * (15 * camera.width)];
  EXPECT_EQ(top_right[0], 1.f);
  EXPECT_EQ(top_right[1], 0.f);
  EXPECT_EQ(bottom_left[0], 0.f);
  EXPECT_EQ(bottom_left[1], 1.f);

  // No colour arrays: the mesh colour.
  scene.meshes[0].face_colors.clear();
  scene.meshes[0].vertex_colors.clear();
  scene.meshes[0].color = {0.1f, 0.2f, 0.3f};
  image = render(scene, camera, lighting, settings);
  EXPECT_EQ(image.rgb[0], 0.1f);
  EXPECT_EQ(image.rgb[1], 0.2f);
  EXPECT_EQ(image.rgb[2], 0.3f);
}

TEST(Shading, MissesSeeTheSky) {
  Scene scene;  // empty
  const Lighting lighting = sixty_degree_sun();
  PinholeCamera camera;
  camera.width = 8;
  camera.height = 6;
  const Image image = render(scene, camera, lighting, RenderSettings{});
  EXPECT_EQ(image.width, 8);
  EXPECT_EQ(image.rgb.size(), 3u * 8 * 6);
  EXPECT_EQ(image.rgb[0], 0.2f);
  EXPECT_EQ(image.alpha[0], 0.f);
  EXPECT_TRUE(std::isinf(image.depth[0]));
  EXPECT_EQ(image.object_id[0], kNoObject);
}

}  // namespace
}  // namespace thicket::render
