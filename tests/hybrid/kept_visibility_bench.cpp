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
#include "hybrid/frame/prepared_object.h"
#include "hybrid/frame/scene.h"
#include "render/visibility_probe.h"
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

}  // namespace
}  // namespace thicket::hybrid
