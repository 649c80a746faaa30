// How much more often the kept elements of a simplified aggregate see the sky than the whole
// aggregate does, measured with the renderer's own ray caster (render::probe_visibility: rays
// from random directions find the points the aggregate shows, and a cosine-weighted ray from each
// tests the aggregate). The ratio v_kept / v_full - 1 is the brightening a simplified aggregate
// would get from its secondary rays alone if nothing else changed; bench/fidelity-causes.md sets
// it beside the fidelity suite's rendered luminance bias. Counters, not times: v_full, v_kept,
// its standard error and the ratio in %, per lambda.
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <string>

#include "bench/demo.h"
#include "hybrid/frame/detail/probe_setup.h"
#include "hybrid/frame/escape_calibration.h"
#include "hybrid/frame/prepared_object.h"
#include "hybrid/frame/scene.h"
#include "render/visibility_probe.h"
#include "stochastic/coverage_table.h"
#include "stochastic/simplify.h"

namespace thicket::hybrid {
namespace {

// Bins of cos(view, light) the ratio is also reported in (bin 0: the light opposite the view).
constexpr int kBins = 4;

struct Shrub {
  PreparedObject object;
  render::VisibilityProbe probe;
  double v_full = 0;
  render::ProbeResult full;
};

// The fidelity suite's sagebrush: 320,000 leaves in twigs, imported as a scene imports it.
const Shrub& shrub() {
  static const std::unique_ptr<Shrub> s = [] {
    auto out = std::make_unique<Shrub>();
    SceneDescription scene = bench::demo_scene(10.0);
    scene.objects.resize(1);
    scene.objects[0].get<SagebrushSettings>()->leaves = 320000;
    out->object = std::move(prepare_scene(scene).front());
    const stochastic::AggregateStatistics& st = out->object.statistics;
    float d2 = 0;
    for (int c = 0; c < 3; ++c) {
      out->probe.centre[c] = 0.5f * (st.bounds_min[c] + st.bounds_max[c]);
      d2 += std::pow(st.bounds_max[c] - st.bounds_min[c], 2.f);
    }
    out->probe.radius = 0.5f * std::sqrt(d2);
    out->probe.rays = 400000;  // standard error of each visibility about 0.0014
    out->probe.view_bins = kBins;
    render::TriangleMesh full;
    full.positions = out->object.aggregate.positions;
    full.indices = out->object.aggregate.indices;
    out->full = render::probe_visibility(full, full, out->probe);
    out->v_full = out->full.visibility;
    return out;
  }();
  return *s;
}

void BM_KeptVisibility(benchmark::State& state) {
  const Shrub& s = shrub();
  stochastic::SimplifySettings settings;
  settings.lambda = static_cast<double>(state.range(0)) / 1000.0;
  render::ProbeResult kept_result;
  for (auto _ : state) {
    const stochastic::SimplifiedAggregate kept =
        stochastic::simplify(s.object.aggregate, s.object.statistics, settings);
    render::TriangleMesh k;
    k.positions = kept.positions;
    k.indices = kept.indices;
    kept_result = render::probe_visibility(k, k, s.probe);
  }
  state.counters["lambda"] = settings.lambda;
  state.counters["v_full"] = s.v_full;
  state.counters["v_kept"] = kept_result.visibility;
  state.counters["v_kept_error"] = kept_result.standard_error;
  state.counters["ratio_pct"] = 100.0 * (kept_result.visibility / s.v_full - 1.0);
  for (int b = 0; b < kBins; ++b) {
    auto p = [&](const render::ProbeResult& r) {
      return double(r.bin_lit[size_t(b)]) / double(std::max<size_t>(1, r.bin_hits[size_t(b)]));
    };
    state.counters["bin" + std::to_string(b) + "_pct"] = 100.0 * (p(kept_result) / p(s.full) - 1.0);
    state.counters["bin" + std::to_string(b) + "_share"] =
        double(s.full.bin_hits[size_t(b)]) / double(std::max<size_t>(1, s.full.hits));
  }
}
BENCHMARK(BM_KeptVisibility)
    ->ArgName("lambda_x1000")
    ->Arg(500)
    ->Arg(200)
    ->Arg(100)
    ->Arg(50)
    ->Arg(20)
    ->Iterations(1)
    ->Unit(benchmark::kSecond);

// The import's cost of the escape weights (hybrid/frame/escape_calibration.h) on the 320,000-leaf
// sagebrush: the whole table, as prepare_scene measures it with simplification.visibility_correction.
void BM_EscapeWeightsImport(benchmark::State& state) {
  const Shrub& s = shrub();
  std::vector<float> table;
  for (auto _ : state) {
    table = measure_escape_weights(s.object.aggregate, s.object.statistics);
    benchmark::DoNotOptimize(table.data());
  }
  state.counters["levels"] = double(table.size()) / double(render::kEscapeBins);
}
BENCHMARK(BM_EscapeWeightsImport)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

// The weights are measured over views from every direction; a frame has one camera. The error
// they leave at one view: the kept elements' weighted visibility of upward rays (those a ground
// does not block) over the whole plant's, seen from one distant camera at 14.5 degrees of
// elevation (the fidelity suite's), at the azimuth of the argument (degrees), in %. Counters
// per lambda: `weighted_pct` with the weights, `unweighted_pct` without.
void BM_EscapeWeightsAtOneView(benchmark::State& state) {
  const Shrub& s = shrub();
  const double azimuth = double(state.range(0)) * M_PI / 180.0, elevation = 14.5 * M_PI / 180.0;
  render::VisibilityProbe iso = detail::probe_around(s.object.statistics);
  iso.view_bins = render::kEscapeViewBins;
  iso.elevation_bins = render::kEscapeElevationBins;
  render::VisibilityProbe camera = iso;
  camera.view_direction = {-float(std::cos(elevation) * std::sin(azimuth)),
                           -float(std::sin(elevation)),
                           -float(std::cos(elevation) * std::cos(azimuth))};
  camera.seed = 3;
  camera.rays = 400000;
  auto mesh = [&](double lambda) {
    stochastic::SimplifySettings settings;
    settings.lambda = lambda;
    const stochastic::SimplifiedAggregate k =
        stochastic::simplify(s.object.aggregate, s.object.statistics, settings);
    return detail::probe_mesh(k.positions, k.indices);
  };
  static const std::vector<float> table =
      measure_escape_weights(s.object.aggregate, s.object.statistics);  // once for every view
  for (auto _ : state) benchmark::DoNotOptimize(table.data());
  const render::TriangleMesh whole = mesh(1.0);
  const render::ProbeResult full = render::probe_visibility(whole, whole, camera);
  for (int level : {6, 10, 14}) {  // lambda 0.088, 0.022, 0.0055
    const double lambda = stochastic::coverage_level_lambda(level);
    const render::EscapeWeights w = escape_weights_at(table, lambda);
    const render::TriangleMesh k = mesh(lambda);
    const render::ProbeResult kept = render::probe_visibility(k, k, camera);
    double full_lit = 0, full_hits = 0, kept_lit = 0, kept_weighted = 0, kept_hits = 0;
    for (int v = 0; v < render::kEscapeViewBins; ++v) {
      for (int e = render::kEscapeElevationBins / 2; e < render::kEscapeElevationBins; ++e) {
        const size_t b = size_t(v * render::kEscapeElevationBins + e);
        full_lit += double(full.bin_lit[b]), full_hits += double(full.bin_hits[b]);
        kept_lit += double(kept.bin_lit[b]), kept_hits += double(kept.bin_hits[b]);
        kept_weighted += double(w.by_bin[b]) * double(kept.bin_lit[b]);
      }
    }
    const double v_full = full_lit / full_hits;
    const std::string name = "lambda" + std::to_string(level);
    state.counters[name + "_weighted_pct"] = 100.0 * (kept_weighted / kept_hits / v_full - 1.0);
    state.counters[name + "_unweighted_pct"] = 100.0 * (kept_lit / kept_hits / v_full - 1.0);
  }
}
BENCHMARK(BM_EscapeWeightsAtOneView)
    ->ArgName("azimuth")
    ->Arg(0)
    ->Arg(90)
    ->Arg(180)
    ->Arg(270)
    ->Iterations(1)
    ->Unit(benchmark::kSecond);

}  // namespace
}  // namespace thicket::hybrid
