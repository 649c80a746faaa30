// The escape weights measured per asset (hybrid/frame/escape_calibration.h): they must make the
// kept elements' expected visibility the whole aggregate's, for probe rays they were not
// measured with, and be read back at any lambda as the table says.
#include "hybrid/frame/escape_calibration.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "hybrid/frame/detail/probe_setup.h"
#include "hybrid/frame/prepared_object.h"
#include "render/visibility_probe.h"
#include "stochastic/coverage_table.h"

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

// Leaves in twigs of 64: the kept elements see 5-15 % more light than the whole at lambda 1/8
// (BM_KeptVisibility). Weighted by the table measured with probe seed 1, the kept elements'
// visibility through other probe rays (seed 2) must be the whole's within the two estimates'
// noise (4 combined standard errors), where unweighted it is far above.
TEST(EscapeCalibration, WeightedKeptElementsSeeTheWholeAggregatesLightThroughOtherRays) {
  const PreparedObject o = shrub(20000, 64);
  const std::vector<float> table = measure_escape_weights(o.aggregate, o.statistics);
  ASSERT_EQ(table.size(), size_t(stochastic::kCoverageLevels * render::kEscapeBins));
  const int level = 5;  // lambda = 2^-3
  stochastic::SimplifySettings s;
  s.lambda = stochastic::coverage_level_lambda(level);
  const stochastic::SimplifiedAggregate kept = stochastic::simplify(o.aggregate, o.statistics, s);
  render::VisibilityProbe probe = detail::probe_around(o.statistics);
  probe.rays = kEscapeProbeRays;
  probe.view_bins = render::kEscapeViewBins;
  probe.elevation_bins = render::kEscapeElevationBins;
  probe.seed = 2;
  const render::TriangleMesh whole = detail::probe_mesh(o.aggregate.positions, o.aggregate.indices);
  const render::TriangleMesh k = detail::probe_mesh(kept.positions, kept.indices);
  const render::ProbeResult full = render::probe_visibility(whole, whole, probe);
  const render::ProbeResult on_kept = render::probe_visibility(k, k, probe);
  double weighted = 0;
  for (size_t b = 0; b < size_t(render::kEscapeBins); ++b) {
    weighted += double(on_kept.bin_lit[b]) * table[size_t(level) * render::kEscapeBins + b];
  }
  weighted /= double(on_kept.hits);
  const double noise = 4 * std::hypot(full.standard_error, on_kept.standard_error);
  EXPECT_GT(on_kept.visibility - full.visibility, 2 * noise) << "the bias the weights remove";
  EXPECT_NEAR(weighted, full.visibility, noise);
  // Every weight darkens here (the kept elements' gaps are larger), none by more than half.
  for (size_t b = 0; b < size_t(render::kEscapeBins); ++b) {
    const float w = table[size_t(level) * render::kEscapeBins + b];
    EXPECT_LT(w, 1.f) << "bin " << b;
    EXPECT_GT(w, 0.5f) << "bin " << b;
  }
  // The same asset, the same table: the probe's rays are a hash of their index.
  EXPECT_EQ(measure_escape_weights(o.aggregate, o.statistics), table);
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
