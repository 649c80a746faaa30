// Random vs stratified priority order (section 3.2) through the real renderer: the 320,000-leaf
// sagebrush packed in each order with 8 seeds, rendered by Embree at a fixed lambda (area and
// contrast corrections on, as a frame would be), and compared with the unsimplified render over
// the plant's pixels. Counters: the mean RMSE over seeds and its standard deviation, per order.
// The splat version (no occlusion, no shading) is BM_OrderImageError in
// stochastic_order_bench.cpp. Results: bench/stochastic.md.
#include <benchmark/benchmark.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "bench/demo.h"
#include "hybrid/assets/generators.h"
#include "hybrid/assets/pack.h"
#include "hybrid/frame/pipeline.h"
#include "render/compare.h"

namespace thicket::hybrid {
namespace {

constexpr int kRenderSeeds = 8;

// The demo's far camera on the plant alone: b about 0.1 (a 15-pixel-leaf plant would be b = 1).
SceneDescription plant_only(const std::string& elements) {
  SceneDescription s = bench::demo_scene(30.0);
  s.objects.resize(1);
  s.objects[0] = ObjectDescription{};
  s.objects[0].name = "plant";
  s.objects[0].source = ElementsSource{elements};
  s.camera.width = 160;
  s.camera.height = 120;
  s.render.progress = false;
  return s;
}

std::string pack_path(const std::string& order, int seed) {
  return (std::filesystem::temp_directory_path() /
          ("thicket-order-" + std::to_string(::getpid()) + "-" + order + "-" +
           std::to_string(seed) + ".thkel"))
      .string();
}

// args: 0 random / 1 stratified, 1 / lambda
void BM_OrderRenderError(benchmark::State& state) {
  const bool stratified = state.range(0) == 1;
  const double lambda = 1.0 / static_cast<double>(state.range(1));
  const TriangleSoup soup = generate_sagebrush(SagebrushSettings{});
  std::vector<std::string> files;
  for (int seed = 0; seed < kRenderSeeds; ++seed) {
    PackSettings settings;
    settings.order = stratified ? stochastic::PriorityOrderKind::stratified
                                : stochastic::PriorityOrderKind::random;
    settings.seed = static_cast<uint64_t>(seed + 1);
    files.push_back(pack_path(stratified ? "stratified" : "random", seed));
    pack_elements(soup, "sagebrush", files.back(), settings);
  }
  // The reference: every leaf (the order does not matter unsimplified).
  SceneDescription reference_scene = plant_only(files[0]);
  std::vector<PreparedObject> reference_objects = prepare_scene(reference_scene);
  const render::Image reference = render_frame(reference_objects, reference_scene, false).image;
  // The renderer's own noise: the unsimplified plant with another sampling seed.
  SceneDescription other = reference_scene;
  other.render.seed += 98;
  const render::Image noise_image = render_frame(reference_objects, other, false).image;
  std::vector<uint8_t> noise_mask(reference.object_id.size());
  for (size_t p = 0; p < noise_mask.size(); ++p) {
    noise_mask[p] = reference.object_id[p] == 0 || noise_image.object_id[p] == 0;
  }
  const double noise = render::compare(reference, noise_image, &noise_mask).rmse;
  std::vector<double> errors;
  for (auto _ : state) {
    errors.clear();
    for (const std::string& file : files) {
      SceneDescription s = plant_only(file);
      s.simplification.lambda_override = lambda;
      std::vector<PreparedObject> objects = prepare_scene(s);
      const render::Image image = render_frame(objects, s, true).image;
      std::vector<uint8_t> mask(reference.object_id.size());
      for (size_t p = 0; p < mask.size(); ++p) {
        mask[p] = reference.object_id[p] == 0 || image.object_id[p] == 0;
      }
      errors.push_back(render::compare(reference, image, &mask).rmse);
    }
  }
  double mean = 0, var = 0;
  for (double e : errors) mean += e / errors.size();
  for (double e : errors) var += (e - mean) * (e - mean) / (errors.size() - 1);
  state.counters["rmse"] = mean;
  state.counters["rmse_sd"] = std::sqrt(var);
  state.counters["lambda"] = lambda;
  state.counters["noise_rmse"] = noise;
  for (const std::string& file : files) std::filesystem::remove(file);
}

BENCHMARK(BM_OrderRenderError)
    ->ArgNames({"stratified", "inv_lambda"})
    ->ArgsProduct({{0, 1}, {20, 10, 4}})
    ->Iterations(1)
    ->Unit(benchmark::kSecond);

}  // namespace
}  // namespace thicket::hybrid
