// Curves: coverage against their analytic width, for every shape and basis, with a width per
// control point; colours and object ids per curve set.

#include <gtest/gtest.h>

#include <cmath>
#include <utility>

#include "render/renderer.h"

namespace thicket::render {
namespace {

constexpr float kPi = 3.14159265358979323846f;

// The default eye (0, 0, 5) looking down -z; 64 x 64 pixels, 40 degrees: 87.9 pixels per unit
// at depth 1, so 17.58 pixels per world unit on the plane z = 0.
PinholeCamera curve_camera() {
  PinholeCamera c;
  c.width = c.height = 64;
  c.vertical_fov_degrees = 40.f;
  return c;
}

float pixels_per_unit(const PinholeCamera& c) {
  return static_cast<float>(c.height) / (2.f * std::tan(20.f * kPi / 180.f)) / 5.f;
}

// A horizontal curve along x from -10 to 10 at y = 0, z = 0 (far beyond both image borders),
// widths w0 at x = -10 and w1 at x = +10 (linear in x for every basis: the Bezier control points
// are evenly spaced, so parameter and x agree).
CurveSet horizontal_curve(CurveBasis basis, CurveShape shape, float w0, float w1) {
  CurveSet c;
  c.basis = basis;
  c.shape = shape;
  const int points = basis == CurveBasis::kBezier ? 4 : 2;
  for (int i = 0; i < points; ++i) {
    const float t = static_cast<float>(i) / static_cast<float>(points - 1);
    for (float value : {-10.f + 20.f * t, 0.f, 0.f, 0.5f * (w0 + (w1 - w0) * t)}) {
      c.points.push_back(value);  // x, y, z, radius
    }
  }
  c.indices = {0};
  c.color = {0.2f, 0.7f, 0.1f};
  c.object_id = 9;
  return c;
}

Image render_coverage(const Scene& scene) {
  RenderSettings s;
  s.samples_per_axis = 8;
  s.shadows = false;
  s.sky_samples = 0;
  return render(scene, curve_camera(), Lighting{}, s);
}

// Coverage summed down column x: the curve's on-screen width there, in pixels.
double column_width(const Image& image, int x) {
  double sum = 0;
  for (int y = 0; y < image.height; ++y) sum += image.alpha[y * image.width + x];
  return sum;
}

TEST(Curves, CoverageEqualsAnalyticWidth) {
  const PinholeCamera camera = curve_camera();
  const float ppu = pixels_per_unit(camera);
  for (CurveBasis basis : {CurveBasis::kLinear, CurveBasis::kBezier}) {
    for (CurveShape shape : {CurveShape::kFlat, CurveShape::kRound}) {
      Scene scene;
      scene.curves.push_back(horizontal_curve(basis, shape, 0.2f, 0.2f));
      const Image image = render_coverage(scene);
      const double expected = 0.2 * ppu;  // 3.52 pixels
      double mean = 0;
      for (int x = 0; x < 64; ++x) mean += column_width(image, x) / 64;
      // 8 x 8 stratified samples: each column's two edge pixels are estimated to within about
      // one sub-cell row (1/8 px) each, errors independent across columns, so the mean over 64
      // columns is good to ~0.02 px; 0.05 px (1.4 %) fails a width off by 2 % (as a radius
      // mistaken for a width would be by 100 %). A round tube at distance 5 with radius 0.1 has a
      // silhouette 2r / sqrt(1 - (r/5)^2), 0.02 % wider: within the tolerance.
      EXPECT_NEAR(mean, expected, 0.05)
          << "basis " << static_cast<int>(basis) << " shape " << static_cast<int>(shape);
      EXPECT_EQ(image.object_id[32 * 64 + 10], 9u);
    }
  }
}

TEST(Curves, WidthPerControlPointInterpolates) {
  const PinholeCamera camera = curve_camera();
  const float ppu = pixels_per_unit(camera);
  for (CurveBasis basis : {CurveBasis::kLinear, CurveBasis::kBezier}) {
    Scene scene;
    // Width 0.1 at x = -10 and 0.5 at x = +10: 0.3 + 0.02 x.
    scene.curves.push_back(horizontal_curve(basis, CurveShape::kFlat, 0.1f, 0.5f));
    const Image image = render_coverage(scene);
    // Average 8 columns around x = 12 and x = 52 to shrink sampling noise (see above: ~0.05 px).
    for (int x0 : {8, 48}) {
      double measured = 0, expected = 0;
      for (int x = x0; x < x0 + 8; ++x) {
        measured += column_width(image, x) / 8;
        const float world_x = (static_cast<float>(x) + 0.5f - 32.f) / ppu;
        expected += (0.3 + 0.02 * world_x) * ppu / 8;
      }
      // A flat ribbon's width follows the radius to first order; along a sloped outline the
      // ribbon's half-width normal to the axis differs from the vertical extent by the slope's
      // cosine (slope 0.01: 5e-5), far inside 0.08 px (8 columns: ~1.5x the noise of 64 columns).
      EXPECT_NEAR(measured, expected, 0.08) << "basis " << static_cast<int>(basis) << " x " << x0;
    }
  }
}

TEST(Curves, SegmentColoursAndShading) {
  Scene scene;
  CurveSet c = horizontal_curve(CurveBasis::kLinear, CurveShape::kRound, 1.f, 1.f);
  c.segment_colors = {1.f, 0.f, 0.f};
  scene.curves.push_back(c);
  RenderSettings s;
  s.samples_per_axis = 2;
  s.sky_samples = 0;
  s.shadows = false;
  Lighting light;
  light.sky_radiance = {0.f, 0.f, 0.f};
  light.sun_direction = {0.f, 0.f, 1.f};  // towards the camera: the tube's front is lit head-on
  light.sun_irradiance = {kPi, kPi, kPi};
  const Image image = render(scene, curve_camera(), light, s);
  // The pixel at the tube's axis sees its front, normal along +z: rho/pi * E * cos = 1 * 1 in red
  // (within 2 %: a 2 x 2 pixel's samples sit up to 1/4 px off the axis, where the normal tilts by
  // asin(0.25 / 8.8) and the cosine drops by 0.04 %; float error is far smaller).
  const size_t centre = 32 * 64 + 32;
  EXPECT_NEAR(image.rgb[3 * centre], 1.f, 0.02f);
  EXPECT_EQ(image.rgb[3 * centre + 1], 0.f);
}

// A ribbon turns to face every ray, so a shadow ray leaving its surface would meet it again at
// once; the renderer ignores the curve itself for a few radii (kCurveSkipRadii). Lit from the
// camera's side, nothing can shadow the curve's front: with shadow rays on, every pixel must equal
// the unshadowed render.
TEST(Curves, CurvesDoNotShadowThemselves) {
  for (CurveShape shape : {CurveShape::kFlat, CurveShape::kRound}) {
    Scene scene;
    scene.curves.push_back(horizontal_curve(CurveBasis::kBezier, shape, 0.5f, 0.5f));
    RenderSettings s;
    s.samples_per_axis = 2;
    s.sky_samples = 0;
    Lighting light;
    light.sun_direction = {0.f, 0.3f, 1.f};
    s.shadows = false;
    const Image unshadowed = render(scene, curve_camera(), light, s);
    s.shadows = true;
    const Image shadowed = render(scene, curve_camera(), light, s);
    EXPECT_EQ(shadowed.rgb, unshadowed.rgb) << "shape " << static_cast<int>(shape);
  }
}

// ... but only the curve itself: another curve within those radii still shadows it. A wide tube
// (radius 0.5, as a simplified hair is widened) with a thinner one (radius 0.3) 1 unit above its
// front (y = 1, z = 0.5), and a sun almost straight above (0, 1, 0.1): the shadow ray from the
// wide tube's front at the image centre, (0, 0, 0.5), passes 0.1 from the thin tube's axis about
// 1 unit away, inside 4 radii (2 units), so it is in shadow. Skipping a distance (the previous
// rule) left it lit, which made simplified fur brighter than the fur it stands for.
// The wide tube's green at the image centre lit by a sun almost overhead (n.l = 0.1 on its
// front), without and with shadow rays; no sky.
std::pair<float, float> unshadowed_and_shadowed_centre(const Scene& scene) {
  RenderSettings s;
  s.samples_per_axis = 2;
  s.sky_samples = 0;
  Lighting light;
  light.sun_direction = {0.f, 1.f, 0.1f};  // n.l = 0.1 on the tube's front, normal +z
  light.sun_irradiance = {kPi, kPi, kPi};
  light.sky_radiance = {0.f, 0.f, 0.f};
  const PinholeCamera camera = curve_camera();
  const size_t pixel = static_cast<size_t>(camera.height / 2) * camera.width + camera.width / 2;
  s.shadows = false;
  const Image unshadowed = render(scene, camera, light, s);
  s.shadows = true;
  const Image shadowed = render(scene, camera, light, s);
  EXPECT_EQ(shadowed.object_id[pixel], 9u);  // the wide tube (horizontal_curve's id)
  return {unshadowed.rgb[3 * pixel + 1], shadowed.rgb[3 * pixel + 1]};
}

// A narrower tube above the wide one, within its skip distance (4 radii).
CurveSet tube_above() {
  CurveSet above = horizontal_curve(CurveBasis::kLinear, CurveShape::kRound, 0.6f, 0.6f);
  for (size_t k = 0; k < above.points.size(); k += 4)
    above.points[k + 1] = 1.f, above.points[k + 2] = 0.5f;
  return above;
}

TEST(Curves, OtherCurvesShadowWithinTheSkipDistance) {
  Scene scene;
  scene.curves.push_back(horizontal_curve(CurveBasis::kLinear, CurveShape::kRound, 1.0f, 1.0f));
  CurveSet above = tube_above();
  above.object_id = 10;
  scene.curves.push_back(above);
  // Lit without shadow rays: rho/pi * E * n.l with rho = 0.7 in green and n.l about 0.04 on
  // the tube's front just below its axis (the pixel's row); nothing reaches it with them.
  const auto [unshadowed, shadowed] = unshadowed_and_shadowed_centre(scene);
  EXPECT_GT(unshadowed, 0.01f);
  EXPECT_EQ(shadowed, 0.f);
}

// The same with both curves in one curve set, the shadowing one stored right after the wide
// one: segment ids 0 and 1, adjacent in the array but not one chain (the second does not start
// where the first ends, CurveSet::continues). The filter that lets a curve's secondary rays
// leave its own chain must not let them through its array neighbour.
TEST(Curves, ANeighbourInTheArrayIsNotTheOwnCurve) {
  CurveSet both = horizontal_curve(CurveBasis::kLinear, CurveShape::kRound, 1.0f, 1.0f);
  const CurveSet above = tube_above();
  both.points.insert(both.points.end(), above.points.begin(), above.points.end());
  both.indices = {0, 2};  // curve 0: points 0-1; curve 1: points 2-3
  ASSERT_FALSE(both.continues(0));
  Scene scene;
  scene.curves.push_back(both);
  const auto [unshadowed, shadowed] = unshadowed_and_shadowed_centre(scene);
  EXPECT_GT(unshadowed, 0.01f);
  EXPECT_EQ(shadowed, 0.f);
  // One chain of two segments (points 0-1-2) is one curve: continues(0).
  CurveSet chain = horizontal_curve(CurveBasis::kLinear, CurveShape::kRound, 1.0f, 1.0f);
  chain.indices = {0, 1};
  chain.points.insert(chain.points.end(), {10.f, 0.f, 1.f, 0.5f});
  EXPECT_TRUE(chain.continues(0));
  EXPECT_FALSE(chain.continues(1));
}

TEST(Curves, InvalidCurvesAreRejected) {
  Scene scene;
  CurveSet bezier = horizontal_curve(CurveBasis::kBezier, CurveShape::kFlat, 0.1f, 0.1f);
  bezier.indices = {1};  // needs control points 1 .. 4 of 4
  scene.curves.push_back(bezier);
  EXPECT_THROW(render_coverage(scene), std::invalid_argument);
  scene.curves[0].indices = {0};
  scene.curves[0].points.pop_back();  // a control point without its radius
  EXPECT_THROW(render_coverage(scene), std::invalid_argument);
  scene.curves[0].points.push_back(-1.f);  // a negative radius
  EXPECT_THROW(render_coverage(scene), std::invalid_argument);
}

}  // namespace
}  // namespace thicket::render
