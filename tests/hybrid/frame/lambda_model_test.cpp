// Lambda by the pixels (stochastic/footprint.h) through the frame pipeline: the kept elements
// per covered pixel, counted from the rendered object ids, stay constant as the object recedes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "../../stochastic/test_aggregates.h"
#include "hybrid/frame/pipeline.h"
#include "stochastic/coverage_table.h"
#include "stochastic/element_file.h"
#include "stochastic/element_scaling.h"
#include "stochastic/priority_order.h"
#include "stochastic/statistics.h"

namespace thicket::hybrid {
namespace {

constexpr double kExtent = 600, kDepth = 30;  // B0 = extent / sqrt(a) = 600 for unit squares
constexpr int kImage = 320;
constexpr float kFov = 30.f;

// 200,000 unit squares facing the camera, uniform in a 600 x 600 x 30 slab (thin, so that
// perspective barely changes the leaves' size across it; depth complexity about 0.55 along the
// view), packed into an element file in random priority order.
std::string pack_leaves() {
  const size_t n = 200000;
  stochastic::Aggregate a = stochastic::testing::make_square_leaves(n, 5, float(kExtent), 1.f);
  for (size_t v = 0; v < a.positions.size() / 3; ++v) {
    a.positions[3 * v + 2] *= float(kDepth / kExtent);
  }
  a = stochastic::reorder(a, stochastic::random_priority_order(n, 11));
  a.scaling = stochastic::choose_scaling(a);
  const std::string path = ::testing::TempDir() + "/lambda_model_leaves.thkel";
  stochastic::write_element_file(path, a, stochastic::compute_statistics(a));
  return path;
}

// The leaves seen along z from where the slab's near face spans b B0 pixels.
SceneDescription scene_at(const std::string& path, double b) {
  SceneDescription s;
  ObjectDescription o;
  o.name = "leaves";
  o.source = ElementsSource{path};
  s.objects.push_back(o);
  const double pixels_per_unit = kImage / (2 * std::tan(kFov * M_PI / 360));
  const double near_face = pixels_per_unit * kExtent / (b * kExtent);  // its distance
  const float c = float(kExtent / 2);
  s.camera.eye = {c, c, float(near_face + kDepth)};
  s.camera.look_at = {c, c, c};
  s.camera.vertical_fov_degrees = kFov;
  s.camera.width = s.camera.height = kImage;
  s.render.samples_per_axis = 2;
  s.render.shadows = false;  // object ids are all this counts
  s.render.sky_samples = 0;
  s.simplification.lambda_model = SimplificationSettings::LambdaModel::footprint;
  return s;
}

TEST(LambdaModel, KeptElementsPerCoveredPixelStayConstantAsTheObjectRecedes) {
  // Under the paper's linear model (lambda = b at h = 1/2) the kept leaves per covered pixel
  // would grow 10x from b = 0.5 to 0.05 (lambda N / b^2 with lambda = b); with lambda by the
  // footprint they stay put. Kept: lambda N, Eq 1's count; the transition band's fading
  // elements on top of them are min(lambda, t) N, a share that changes where lambda > t, and
  // are left out. 10 % is the bound; the counting noise of the smallest (b = 0.05:
  // 30 x 30 pixels, about 700 covered by 700 leaves) is about 4 %.
  const std::string path = pack_leaves();
  std::vector<double> per_pixel;
  for (double b : {0.5, 0.25, 0.1, 0.05}) {
    SceneDescription s = scene_at(path, b);
    std::vector<PreparedObject> objects = prepare_scene(s);
    const FrameResult f = render_frame(objects, s, true);
    const AggregatePlan& a = *f.plans.at(0).aggregate;
    EXPECT_NEAR(a.b, b, 0.05 * b);  // the camera is where it should be
    ASSERT_GT(a.covered_pixels, 100u) << b;
    per_pixel.push_back(a.lambda * double(a.elements) / double(a.covered_pixels));
  }
  const double mean = (per_pixel[0] + per_pixel[1] + per_pixel[2] + per_pixel[3]) / 4;
  for (size_t k = 0; k < per_pixel.size(); ++k) {
    EXPECT_NEAR(per_pixel[k], mean, 0.1 * mean) << k << ": " << per_pixel[k];
  }
}

}  // namespace
}  // namespace thicket::hybrid

namespace thicket::hybrid {
namespace {

// The sagebrush alone, seen from the side, camera rays only (coverage is what counts).
SceneDescription plant_at(uint32_t leaves, double lambda) {
  SceneDescription s;
  ObjectDescription o;
  o.name = "plant";
  SagebrushSettings plant;
  plant.leaves = leaves;
  o.source = plant;
  s.objects.push_back(o);
  s.camera.eye = {0, 0.5f, 4};
  s.camera.look_at = {0, 0.5f, 0};
  s.camera.vertical_fov_degrees = 30;
  s.camera.width = s.camera.height = 256;
  s.render.samples_per_axis = 4;
  s.render.shadows = false;
  s.render.sky_samples = 0;
  s.simplification.lambda_override = lambda;
  s.simplification.coverage = true;
  return s;
}

// The plant's coverage (the mean alpha over the image: the fraction of camera samples that hit
// it) simplified at `lambda`, over its unsimplified coverage, with the statistics as given.
double coverage_ratio(std::vector<PreparedObject>& objects, const SceneDescription& s) {
  auto coverage = [](const render::Image& image) {
    double sum = 0;
    for (float a : image.alpha) sum += a;
    return sum;
  };
  return coverage(render_frame(objects, s, true).image) /
         coverage(render_frame(objects, s, false).image);
}

TEST(LambdaModel, TheSilhouetteOfAClumpedAggregateDoesNotGrow) {
  // The sagebrush's leaves overlap in their twigs, so its silhouette covers less than
  // independent leaves of the same area would, and a random subset enlarged by Eq 6 sticks out
  // (coverage_table.h). The measured factor keeps it: it is fitted on three axis-aligned
  // orthographic views to 0.2 %; this camera looks from the side in perspective, 3 % (measured:
  // within 1.5 %). Eq 6 alone must be off by more than 10 % at lambda 0.01, with r measured by
  // rasterising or estimated from the box alike.
  for (double lambda : {0.1, 0.03, 0.01}) {
    SceneDescription s = plant_at(40000, lambda);
    std::vector<PreparedObject> objects = prepare_scene(s);
    stochastic::AggregateStatistics& st = objects[0].statistics;
    // Leaves and flowers: one table per group (coverage_table.h), none for the whole.
    ASSERT_EQ(st.group_coverage_factors.size(), 2 * size_t(stochastic::kCoverageLevels));
    EXPECT_NEAR(coverage_ratio(objects, s), 1.0, 0.03) << lambda;
    if (lambda == 0.01) {
      st.group_coverage_factors.clear();
      EXPECT_GT(coverage_ratio(objects, s), 1.10);
      ASSERT_GT(st.r, 1.5 * st.r_estimate);  // measured r is 2x the estimate on this plant
      st.r = st.r_estimate;
      EXPECT_GT(coverage_ratio(objects, s), 1.10);
    }
  }
}

}  // namespace
}  // namespace thicket::hybrid
