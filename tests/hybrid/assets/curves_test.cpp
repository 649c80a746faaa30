// Curve assets end to end: the grass and furball generators, per-patch planning (section 3.1),
// and curves through the pipeline into Embree.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "hybrid/frame/scene_json.h"
#include "hybrid/assets/curve_generators.h"
#include "hybrid/input_error.h"
#include "hybrid/frame/pipeline.h"
#include "hybrid/frame/scene.h"
#include "hybrid/frame/simplify_object.h"
#include "render/compare.h"
#include "stochastic/aggregate.h"

namespace thicket::hybrid {
namespace {

TEST(CurveGenerators, GrassIsDeterministicValidAndInItsPatches) {
  GrassSettings s;
  s.blades = 5000;
  s.patches = 4;
  const GeneratedCurves a = generate_grass(s), b = generate_grass(s);
  EXPECT_EQ(a.curves.curve_points, b.curves.curve_points);
  s.seed = 2;
  EXPECT_NE(generate_grass(s).curves.curve_points, a.curves.curve_points);
  EXPECT_NO_THROW(stochastic::validate(a.curves));
  ASSERT_EQ(a.curves.element_count(), 5000u);
  EXPECT_EQ(a.curves.curve_segment_count(), 5000u);  // one Bezier segment per blade
  EXPECT_EQ(a.patch_count, 16u);
  ASSERT_EQ(a.patch_of_element.size(), 5000u);
  std::vector<size_t> per_patch(16, 0);
  for (size_t e = 0; e < 5000; ++e) {
    const uint32_t patch = a.patch_of_element[e];
    ASSERT_LT(patch, 16u);
    ++per_patch[patch];
    // The root (first control point) lies on the ground inside its patch's square.
    const float* root = &a.curves.curve_points[4 * size_t{a.curves.curve_point_offsets[e]}];
    EXPECT_EQ(root[1], 0.f);
    const float cell = s.size / 4;
    EXPECT_GE(root[0], -s.size / 2 + cell * float(patch % 4) - 1e-5f);
    EXPECT_LE(root[0], -s.size / 2 + cell * float(patch % 4 + 1) + 1e-5f);
    EXPECT_GE(root[2], -s.size / 2 + cell * float(patch / 4) - 1e-5f);
  }
  // Uniform roots: each of 16 patches holds 1/16 of the blades, within 5 standard deviations.
  for (size_t n : per_patch) EXPECT_NEAR(double(n), 5000.0 / 16, 5 * std::sqrt(5000.0 / 16));
  size_t heads = 0;
  for (uint32_t g : a.curves.groups) heads += g == 1;
  EXPECT_NEAR(double(heads) / 5000, s.seed_head_fraction, 0.02);
}

TEST(CurveGenerators, FurballHairsGrowFromItsClosedBody) {
  FurballSettings s;
  s.hairs = 3000;
  const GeneratedCurves f = generate_furball(s);
  EXPECT_NO_THROW(stochastic::validate(f.curves));
  ASSERT_EQ(f.curves.element_count(), 3000u);
  EXPECT_EQ(f.curves.curve_segment_count(), 6000u);  // two Bezier segments per hair
  EXPECT_GT(f.surface.face_count(), 1000u);
  for (size_t e = 0; e < 3000; ++e) {
    // Each root is on the ellipsoid (x/r)^2 + ((y - 0.8 r)/0.8 r)^2 + (z/1.4 r)^2 = 1.
    const float* p = &f.curves.curve_points[4 * size_t{f.curves.curve_point_offsets[e]}];
    const double x = p[0] / s.radius, y = (p[1] - 0.8 * s.radius) / (0.8 * s.radius),
                 z = p[2] / (1.4 * s.radius);
    EXPECT_NEAR(x * x + y * y + z * z, 1.0, 1e-4);
    EXPECT_LT(f.patch_of_element[e], s.rings * s.segments);
  }
}

// A grass field seen from one edge at a low angle: its near patches are large on screen, its
// far ones small.
SceneDescription grass_field(bool patches) {
  SceneDescription s;
  s.source = "<test>";
  s.camera.width = 96;
  s.camera.height = 64;
  s.camera.eye = {0.f, 1.5f, 9.f};
  s.camera.look_at = {0.f, 0.f, -2.f};
  s.render.samples_per_axis = 2;
  s.simplification.patches = patches;
  ObjectDescription grass;
  grass.name = "grass";
  GrassSettings g;
  g.blades = 60000;
  g.size = 6.f;
  g.patches = 6;
  grass.source = g;
  s.objects = {grass};
  return s;
}

TEST(CurvePatches, EachPatchIsPlannedByItsOwnSize) {
  SceneDescription s = grass_field(true);
  std::vector<PreparedObject> objects = prepare_scene(s);
  ASSERT_EQ(objects[0].patch_count(), 36u);
  const ObjectPlan plan = plan_object(objects[0], s.camera, s.simplification, 4);
  ASSERT_TRUE(plan.aggregate);
  const AggregatePlan& a = *plan.aggregate;
  ASSERT_EQ(a.patches.size(), 36u);
  // Rows of patches run along z; row 5 is nearest the camera (z up to +3), row 0 farthest.
  for (int column = 0; column < 6; ++column) {
    EXPECT_GT(a.patches[5 * 6 + column].lambda, a.patches[0 * 6 + column].lambda) << column;
  }
  EXPECT_LT(a.patch_lambda_min, 0.5 * a.patch_lambda_max);
  // The whole field at one lambda keeps far more: its box is as large on screen as the view.
  SimplificationSettings whole = s.simplification;
  whole.patches = false;
  const ObjectPlan single = plan_object(objects[0], s.camera, whole, 4);
  EXPECT_LT(a.elements_read, single.aggregate->elements_read);

  // One lambda for a patched object still keeps that fraction of every patch: the aggregate is
  // stored patch by patch, so a plain prefix would keep the first patches and none of the rest.
  whole.lambda_override = 0.3;
  const SimplifiedObject one = simplify_object(objects[0], s.camera, whole, 4);
  ASSERT_EQ(one.plan.aggregate->patches.size(), 36u);
  ASSERT_EQ(one.parts.size(), 1u);
  const SimplifiedPart& kept = one.parts[0];
  std::vector<size_t> per_patch(36, 0);
  for (uint32_t first : kept.curve_indices) {
    const float* root = &kept.curve_points[4 * size_t{first}];
    const auto column = std::min(5, static_cast<int>((root[0] + 3.f) / 1.f));
    const auto row = std::min(5, static_cast<int>((root[2] + 3.f) / 1.f));
    ++per_patch[size_t(row * 6 + column)];
  }
  for (size_t p = 0; p < 36; ++p) {
    const double n = objects[0].patch_offsets[p + 1] - objects[0].patch_offsets[p];
    // The band keeps (lambda + t) N with a fading tail: between lambda N and (lambda + t) N.
    EXPECT_GE(double(per_patch[p]), 0.3 * n - 1) << p;
    EXPECT_LE(double(per_patch[p]), 0.4 * n + 1) << p;
  }
}

// Kept blades per strip of depth (z) of the grass field, as a fraction of the field's blades in
// that strip; strips 1/8 of a patch deep.
std::vector<double> kept_fraction_by_depth(const PreparedObject& o, const SimplifiedPart& kept) {
  constexpr double kStrip = 0.125;
  constexpr size_t kStrips = 48;  // the field spans z in [-3, 3]
  const auto strip = [](const float* root) {
    return std::min(kStrips - 1, static_cast<size_t>(std::max(0.0, (root[2] + 3.0) / kStrip)));
  };
  std::vector<double> all(kStrips, 0.0), fraction(kStrips, 0.0);
  const stochastic::Aggregate& a = o.aggregate;
  for (size_t e = 0; e < a.element_count(); ++e) {
    all[strip(&a.curve_points[4 * size_t{a.curve_point_offsets[e]}])] += 1;
  }
  for (uint32_t first : kept.curve_indices)
    fraction[strip(&kept.curve_points[4 * size_t{first}])] += 1;
  for (size_t i = 0; i < kStrips; ++i) fraction[i] /= std::max(all[i], 1.0);
  return fraction;
}

double largest_step(const std::vector<double>& v) {
  double step = 0;
  for (size_t i = 1; i < v.size(); ++i) step = std::max(step, std::abs(v[i] - v[i - 1]));
  return step;
}

TEST(CurvePatches, LambdaIsBlendedAcrossPatchBorders) {
  // Low over the field's near edge: its rows of patches range from large on screen to small.
  SceneDescription s = grass_field(true);
  s.camera.eye = {0.f, 0.7f, 3.5f};
  s.camera.look_at = {0.f, 0.f, -3.f};
  s.objects[0].get<GrassSettings>()->blades = 120000;
  std::vector<PreparedObject> objects = prepare_scene(s);
  ASSERT_TRUE(s.simplification.patch_blend);  // the default
  const ObjectPlan plan = plan_object(objects[0], s.camera, s.simplification, 4);
  const SimplifiedObject blended = simplify_object(objects[0], s.camera, s.simplification, 4);
  SimplificationSettings steps = s.simplification;
  steps.patch_blend = false;
  const SimplifiedObject stepped = simplify_object(objects[0], s.camera, steps, 4);
  ASSERT_TRUE(blended.plan.aggregate->patch_blend);
  ASSERT_FALSE(stepped.plan.aggregate->patch_blend);
  // The planner's count of what is read is what simplification reads.
  EXPECT_EQ(plan.aggregate->elements_read, blended.plan.aggregate->elements_read);
  // Each patch reads up to its largest neighbour's lambda.
  EXPECT_GT(blended.plan.aggregate->elements_read, stepped.plan.aggregate->elements_read);

  // Across the rows of patches (depth), the fraction of blades kept follows lambda + t. Without
  // the blend it steps at each row border (measured: by 0.10-0.16, rows a patch deep whose
  // lambdas differ by the change of screen size over a row). Blended, lambda's slope over one
  // strip is at most the rows' difference times strip / reach = (1/8) / (1/2) = 1/4 of a step,
  // plus counting noise: ~2,500 blades a strip, so the difference of two strips' fractions has
  // a standard deviation of at most sqrt(2 * 0.25 / 2500) = 0.014; 0.05 allows 3.5 of it.
  const std::vector<double> b = kept_fraction_by_depth(objects[0], blended.parts[0]);
  const std::vector<double> t = kept_fraction_by_depth(objects[0], stepped.parts[0]);
  EXPECT_GT(largest_step(t), 0.08);  // the field has steps to remove
  EXPECT_LT(largest_step(b), 0.25 * largest_step(t) + 0.05);
}

TEST(CurvePatches, RenderedGrassKeepsItsCoverageAndColour) {
  SceneDescription s = grass_field(true);
  std::vector<PreparedObject> objects = prepare_scene(s);
  const FrameResult full = render_frame(objects, s, false);
  const FrameResult simple = render_frame(objects, s, true);
  EXPECT_EQ(full.curve_segments, 60000u);
  EXPECT_LT(simple.curve_segments, full.curve_segments / 2);  // the per-patch plan kept fewer
  EXPECT_EQ(full.triangles, 0u);
  // Each kept blade is widened by its patch's area factor (Eq 3/6 within the band), so the
  // field covers as many pixels and keeps its colour (Eq 13). The bounds: coverage within 5 %
  // and mean colour within 8 % of the unsimplified frame; subset-only rendering (no area
  // correction) loses most of the far coverage and fails both.
  auto stats = [](const render::Image& image) {
    double covered = 0, green = 0;  // alpha-weighted
    for (size_t p = 0; p < image.alpha.size(); ++p) {
      covered += image.alpha[p];
      green += image.rgb[3 * p + 1] * image.alpha[p];
    }
    return std::pair<double, double>{covered, green / std::max(covered, 1e-9)};
  };
  const auto [full_cover, full_green] = stats(full.image);
  const auto [cover, green] = stats(simple.image);
  EXPECT_GT(full_cover, 0.1 * double(full.image.alpha.size()));  // the field is in view
  EXPECT_NEAR(cover / full_cover, 1.0, 0.05);
  EXPECT_NEAR(green / full_green, 1.0, 0.08);

  SceneDescription subset = s;
  subset.simplification.area = false;
  subset.simplification.depth = false;
  const FrameResult thin = render_frame(objects, subset, true);
  EXPECT_LT(stats(thin.image).first / full_cover, 0.9);
}

TEST(CurveScenes, GeneratorKeysAreCheckedAndWrittenBack) {
  const nlohmann::json j = {
      {"objects",
       {{{"name", "lawn"}, {"generator", {{"type", "grass"}, {"blades", 100}, {"patches", 2}}}},
        {{"name", "rat"}, {"generator", {{"type", "furball"}, {"hairs", 100}, {"rings", 3}}}}}}};
  const SceneDescription s = parse_scene(j, "s.json", ".");
  ASSERT_TRUE(s.objects[0].get<GrassSettings>() && s.objects[1].get<FurballSettings>());
  EXPECT_EQ(s.objects[0].get<GrassSettings>()->patches, 2u);
  EXPECT_EQ(s.objects[1].get<FurballSettings>()->rings, 3u);
  const SceneDescription again = parse_scene(to_json(s), "again.json", ".");
  EXPECT_EQ(again.objects[1].get<FurballSettings>()->hairs, 100u);
  nlohmann::json bad = j;
  bad["objects"][0]["generator"]["blade"] = 3;
  try {
    parse_scene(bad, "s.json", ".");
    FAIL() << "a misspelled key was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("objects[0].generator.blade"), std::string::npos);
  }
}

}  // namespace
}  // namespace thicket::hybrid
