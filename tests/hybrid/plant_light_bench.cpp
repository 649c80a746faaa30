// Where a simplified plant's error in mean luminance comes from, through the frame pipeline:
// the plant of VisibilityCorrection.TheKeptLeavesAreLitAsTheWholePlantIs (leaves in twigs of 64
// on the small demo terrain, close up, 64 x 64 pixels, every aggregate at one lambda), with the
// escape weights on, with or without the silhouette factor, over four priority orders, against
// the unsimplified plant. The ground's colours are set to 0 in a second copy of the import, so
// that its camera-visible light drops out while its shadows and sky stay: the luminance splits
// into the plant's own light and the ground's seen between the leaves. Counters (%, means over
// the orders):
// - lum_pct: over the pixels that show the plant in either frame (the fidelity suite's);
//   lum_own_mask_pct: over the unsimplified frame's plant pixels alone;
// - plant_pct + ground_pct = lum_pct: the two parts of its change, each over the reference;
// - coverage_pct: the plant's rendered coverage alone (no terrain), simplified over whole;
// - per_hit_pct: the plant's own light per covered pixel (the kept leaves' lighting);
// - ground_own_mask_pct: the ground seen within the unsimplified frame's plant pixels.
// bench/fidelity-causes.md ("The silhouette factor by default") sets them out.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <utility>
#include <vector>

#include "bench/demo.h"
#include "hybrid/frame/pipeline.h"
#include "hybrid/frame/prepared_object.h"
#include "hybrid/frame/scene.h"

namespace thicket::hybrid {
namespace {

SceneDescription plant_scene(int leaves, double lambda, bool coverage, bool weights,
                             uint64_t order) {
  SceneDescription s = bench::demo_scene(4.0);  // the small demo scene's plant and terrain
  s.objects = {s.objects[0], s.objects[2]};
  s.objects[0].get<SagebrushSettings>()->leaves = static_cast<uint32_t>(leaves);
  s.objects[0].order_seed = order;
  s.objects[1].get<TerrainSettings>()->resolution = 48;
  s.camera.width = s.camera.height = 64;
  s.render.samples_per_axis = 8;
  s.render.progress = false;
  s.simplification.lambda_override = lambda;
  s.simplification.coverage = coverage;
  s.simplification.visibility_correction = weights;
  return s;
}

double luminance(const FrameResult& f, size_t p) {
  const float* c = &f.image.rgb[3 * p];
  return 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
}

// Sums of `f`'s luminance over the pixels that show the plant in `a` or `b`.
double sum_over(const FrameResult& f, const FrameResult& a, const FrameResult& b) {
  double s = 0;
  for (size_t p = 0; p < f.image.object_id.size(); ++p) {
    if (a.image.object_id[p] == 0 || b.image.object_id[p] == 0) s += luminance(f, p);
  }
  return s;
}

double alpha_sum(const FrameResult& f, const FrameResult* within = nullptr) {
  double s = 0;
  for (size_t p = 0; p < f.image.alpha.size(); ++p) {
    if (!within || within->image.object_id[p] == 0) s += f.image.alpha[p];
  }
  return s;
}

void BM_PlantLightDecomposition(benchmark::State& state) {
  const int leaves = int(state.range(0));
  const double lambda = double(state.range(1)) / 1000.0;
  const bool coverage = state.range(2) != 0;
  constexpr int kOrders = 4;
  double lum = 0, own = 0, plant = 0, ground = 0, cover = 0, per_hit = 0, ground_own = 0;
  for (auto _ : state) {
    for (uint64_t order = 1; order <= kOrders; ++order) {
      auto scene = [&](bool simplified_settings, bool weights) {
        return plant_scene(leaves, lambda, simplified_settings && coverage, weights, order);
      };
      std::vector<PreparedObject> whole = prepare_scene(scene(false, true));
      std::vector<PreparedObject> kept = coverage ? prepare_scene(scene(true, true)) : whole;
      auto dark = [](std::vector<PreparedObject> o) {
        std::fill(o[1].mesh.vertex_colors.begin(), o[1].mesh.vertex_colors.end(), 0.f);
        return o;
      };
      std::vector<PreparedObject> whole_dark = dark(whole), kept_dark = dark(kept);
      const FrameResult full = render_frame(whole, scene(false, false), false);
      const FrameResult full_dark = render_frame(whole_dark, scene(false, false), false);
      const FrameResult simple = render_frame(kept, scene(true, true), true);
      const FrameResult simple_dark = render_frame(kept_dark, scene(true, true), true);
      auto alone = [&](const std::vector<PreparedObject>& o, bool simplify) {
        SceneDescription s = scene(simplify, true);
        s.objects.resize(1);
        std::vector<PreparedObject> plant_only = {o[0]};
        return render_frame(plant_only, s, simplify);
      };
      const FrameResult full_alone = alone(whole, false), simple_alone = alone(kept, true);
      const double L = sum_over(full, full, simple), Ls = sum_over(simple, full, simple);
      const double P = sum_over(full_dark, full, simple), Ps = sum_over(simple_dark, full, simple);
      const double A = alpha_sum(full_alone), As = alpha_sum(simple_alone);
      lum += 100 * (Ls / L - 1) / kOrders;
      own += 100 * (sum_over(simple, full, full) / sum_over(full, full, full) - 1) / kOrders;
      plant += 100 * (Ps - P) / L / kOrders;
      ground += 100 * ((Ls - Ps) - (L - P)) / L / kOrders;
      cover += 100 * (As / A - 1) / kOrders;
      per_hit += 100 * ((Ps / As) / (P / A) - 1) / kOrders;
      // The ground seen within the whole plant's pixels: those pixels less the plant's cover.
      double pixels = 0;
      for (uint32_t id : full.image.object_id) pixels += id == 0;
      const double seen = pixels - alpha_sum(simple_alone, &full);
      const double seen_whole = pixels - alpha_sum(full_alone, &full);
      ground_own += 100 * (seen / seen_whole - 1) / kOrders;
    }
  }
  state.counters["lum_pct"] = lum;
  state.counters["lum_own_mask_pct"] = own;
  state.counters["plant_pct"] = plant;
  state.counters["ground_pct"] = ground;
  state.counters["coverage_pct"] = cover;
  state.counters["per_hit_pct"] = per_hit;
  state.counters["ground_own_mask_pct"] = ground_own;
}
BENCHMARK(BM_PlantLightDecomposition)
    ->ArgNames({"leaves", "lambda_x1000", "coverage"})
    ->ArgsProduct({{40000, 80000, 160000, 320000}, {100, 50}, {0, 1}})
    ->Iterations(1)
    ->Unit(benchmark::kSecond);

}  // namespace
}  // namespace thicket::hybrid
