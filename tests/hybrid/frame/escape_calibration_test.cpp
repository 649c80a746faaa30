// The escape weights measured per asset (hybrid/frame/escape_calibration.h): they must make the
// kept elements' expected visibility the whole aggregate's, for probe rays they were not
// measured with, and be read back at any lambda as the table says.
#include "hybrid/frame/escape_calibration.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "bench/suites/fidelity.h"
#include "hybrid/frame/detail/probe_setup.h"
#include "hybrid/frame/detail/render_scene.h"
#include "hybrid/frame/prepared_object.h"
#include "render/visibility_probe.h"
#include "stochastic/coverage_table.h"
#include "stochastic/patches.h"

namespace thicket::hybrid {
namespace {

PreparedObject shrub(uint32_t leaves, uint32_t per_twig) {
  ObjectDescription d;
  d.name = "plant";
  SagebrushSettings s;
  s.leaves = leaves;
  s.leaves_per_twig = per_twig;
  d.source = s;
  return prepare_object(d, 0, ClassificationSettings{});
}

// The kept elements at a level as measure_escape_weights builds them, as the probe's geometry.
struct Kept {
  render::TriangleMesh mesh;
  render::CurveSet curves;
  render::ProbeGeometry geometry() const {
    return {mesh.indices.empty() ? nullptr : &mesh, curves.indices.empty() ? nullptr : &curves};
  }
};
Kept kept_at(const PreparedObject& o, double lambda) {
  stochastic::SimplifySettings s;
  s.lambda = lambda;
  stochastic::SimplifiedAggregate k;
  if (o.patch_count() > 1) {
    const std::vector<stochastic::PatchLevel> levels(o.patch_count(), {lambda, 1.0});
    k = stochastic::simplify_patches(stochastic::view_of(o.aggregate), o.patch_offsets, levels,
                                     o.statistics, s);
  } else {
    k = stochastic::simplify(o.aggregate, o.statistics, s);
  }
  Kept out;
  out.mesh = detail::probe_mesh(k.positions, k.indices);
  if (!o.aggregate_texture.empty() && !k.texcoords.empty()) {
    out.mesh.texcoords = k.texcoords;
    out.mesh.texture = o.aggregate_texture;
  }
  if (!k.curve_indices.empty()) {
    out.curves = render_curves(k.curve_basis, std::move(k.curve_points), std::move(k.curve_indices));
  }
  return out;
}

// Weighted by the table measured with probe seed 1, the kept elements' visibility through other
// probe rays (seed 2) must be the whole's within the two estimates' noise (4 combined standard
// errors), where unweighted it is far above. Returns the level's weights.
std::vector<float> check_on_other_rays(const PreparedObject& o, const std::vector<float>& table,
                                       int level, size_t rays) {
  const double lambda = stochastic::coverage_level_lambda(level);
  render::VisibilityProbe probe = detail::probe_around(o.statistics);
  probe.rays = rays;
  probe.view_bins = render::kEscapeViewBins;
  probe.elevation_bins = render::kEscapeElevationBins;
  probe.seed = 2;
  const Kept whole = kept_at(o, 1.0), kept = kept_at(o, lambda);
  const render::ProbeResult full = render::probe_visibility(whole.geometry(), whole.geometry(), probe);
  const render::ProbeResult on_kept = render::probe_visibility(kept.geometry(), kept.geometry(), probe);
  const float* row = &table[size_t(level) * render::kEscapeBins];
  double weighted = 0;
  for (size_t b = 0; b < size_t(render::kEscapeBins); ++b) weighted += double(on_kept.bin_lit[b]) * row[b];
  weighted /= double(on_kept.hits);
  const double noise = 4 * std::hypot(full.standard_error, on_kept.standard_error);
  EXPECT_GT(on_kept.visibility - full.visibility, 2 * noise) << "the bias the weights remove";
  EXPECT_NEAR(weighted, full.visibility, noise);
  return std::vector<float>(row, row + render::kEscapeBins);
}

// Leaves in twigs of 64: the kept elements see 5-15 % more light than the whole at lambda 1/8
// (BM_KeptVisibility).
TEST(EscapeCalibration, WeightedKeptLeavesSeeTheWholePlantsLightThroughOtherRays) {
  const PreparedObject o = shrub(20000, 64);
  const size_t rays = kEscapeProbeRays / 2;  // the test's time; the tolerance follows the hits
  const std::vector<float> table = measure_escape_weights(o.aggregate, o.statistics, {}, {}, {}, rays);
  ASSERT_EQ(table.size(), size_t(stochastic::kCoverageLevels * render::kEscapeBins));
  // Every weight darkens here (the kept elements' gaps are larger), none by more than half.
  for (float w : check_on_other_rays(o, table, 5, rays)) {  // lambda = 2^-3
    EXPECT_LT(w, 1.f);
    EXPECT_GT(w, 0.5f);
  }
  // The same asset, the same table: the probe's rays are a hash of their index.
  EXPECT_EQ(measure_escape_weights(o.aggregate, o.statistics, {}, {}, {}, rays), table);
}

// Hair grown in patches, each patch its own prefix: the probe sees the renderer's ribbons, each
// cosine ray skipping its own hair, and the table is measured with every patch at one lambda.
TEST(EscapeCalibration, WeightedKeptHairSeesTheWholeCoatsLightThroughOtherRays) {
  ObjectDescription d;
  d.name = "fur";
  FurballSettings f;
  f.hairs = 12000;
  f.hair_width = 0.004f;
  f.rings = 3;
  f.segments = 4;
  d.source = f;
  const PreparedObject o = prepare_object(d, 0, ClassificationSettings{});
  ASSERT_GT(o.patch_count(), 1u);
  // A quarter of the rays: the bins' noise grows by 2, and so does the tolerance.
  const size_t rays = kEscapeProbeRays / 4;
  const std::vector<float> table =
      measure_escape_weights(o.aggregate, o.statistics, {}, o.patch_offsets, {}, rays);
  ASSERT_EQ(table.size(), size_t(stochastic::kCoverageLevels * render::kEscapeBins));
  check_on_other_rays(o, table, 5, rays);
}

// Cards (each leaf its bounding rectangle, alpha-masked to the leaf): the probe's rays pass
// through the masked texels as the renderer's do, so the table measured with the texture holds
// on other rays with the texture, and differs from the one measured on solid rectangles.
TEST(EscapeCalibration, CardsAreProbedThroughTheirAlphaMasks) {
  bench::FidelityConfig c = bench::fidelity_config(20000);
  c.assets.resize(1);
  c.assets[0].object.get<SagebrushSettings>()->cards = true;
  SceneDescription s = bench::fidelity_scene(c.assets[0], c, 1);
  s.objects.resize(1);
  std::vector<PreparedObject> objects = prepare_scene(s);
  const PreparedObject& o = objects[0];
  ASSERT_FALSE(o.aggregate_texture.alpha.empty());
  const size_t rays = kEscapeProbeRays / 2;
  const std::vector<float> masked =
      measure_escape_weights(o.aggregate, o.statistics, {}, {}, o.aggregate_texture, rays);
  const std::vector<float> solid = measure_escape_weights(o.aggregate, o.statistics, {}, {}, {}, rays);
  ASSERT_EQ(masked.size(), size_t(stochastic::kCoverageLevels * render::kEscapeBins));
  check_on_other_rays(o, masked, 5, rays);
  EXPECT_NE(masked, solid);
}

TEST(EscapeCalibration, WeightsAtLambdaInterpolateTheTableInLogLambda) {
  std::vector<float> table(size_t(stochastic::kCoverageLevels * render::kEscapeBins));
  for (size_t k = 0; k < size_t(stochastic::kCoverageLevels); ++k) {
    for (size_t b = 0; b < size_t(render::kEscapeBins); ++b) {
      table[k * render::kEscapeBins + b] = 1.f - 0.01f * float(k + 1) - 0.001f * float(b);
    }
  }
  EXPECT_FALSE(escape_weights_at(table, 1.0).active);  // everything kept: nothing to correct
  EXPECT_FALSE(escape_weights_at({}, 0.1).active);     // not measured
  const render::EscapeWeights at_level = escape_weights_at(table, stochastic::coverage_level_lambda(3));
  EXPECT_TRUE(at_level.active);
  for (size_t b = 0; b < size_t(render::kEscapeBins); ++b) {
    EXPECT_FLOAT_EQ(at_level.by_bin[b], table[3 * render::kEscapeBins + b]);
  }
  // Halfway in log lambda between levels 3 and 4: the mean of their rows.
  const double between =
      std::sqrt(stochastic::coverage_level_lambda(3) * stochastic::coverage_level_lambda(4));
  const render::EscapeWeights mid = escape_weights_at(table, between);
  for (size_t b = 0; b < size_t(render::kEscapeBins); ++b) {
    EXPECT_NEAR(mid.by_bin[b],
                0.5f * (table[3 * render::kEscapeBins + b] + table[4 * render::kEscapeBins + b]),
                1e-6f);
  }
  EXPECT_THROW(escape_weights_at(std::vector<float>(7, 1.f), 0.1), std::invalid_argument);
}

}  // namespace
}  // namespace thicket::hybrid
