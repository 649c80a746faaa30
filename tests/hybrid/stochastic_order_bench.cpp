// Random vs stratified priority order (section 3.2), at equal lambda: the image error of the
// simplified sagebrush against the unsimplified one, mean and spread over seeds. Reported as
// benchmark counters (the time is that of one simplify + splat). Results: bench/stochastic.md.
//
// The image is a splat, not a ray-traced render: each triangle adds area x colour to the pixel
// under its centroid in an orthographic view along -z, so a pixel holds the coverage-weighted
// colour of the elements over it, without occlusion. That is the quantity area preservation
// (Eq 3) and the priority order control; with elements far below a pixel (the regime where
// lambda < 1) the centroid splat is what a box-filtered render converges to, minus occlusion.
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <vector>

#include "hybrid/assets/classify.h"
#include "hybrid/assets/generators.h"
#include "stochastic/priority_order.h"
#include "stochastic/simplify.h"
#include "stochastic/statistics.h"

namespace thicket::hybrid {
namespace {

constexpr int kPixels = 64;  // 64 x 64 pixels over the shrub's x-y extent
constexpr int kSeeds = 8;

struct Shrub {
  stochastic::Aggregate imported;
  float lo[2], hi[2];
  std::vector<double> reference;
};

std::vector<double> splat(const std::vector<float>& positions, const std::vector<uint32_t>& indices,
                          const std::vector<float>& colors, const Shrub& s) {
  std::vector<double> image(3 * kPixels * kPixels, 0.0);
  for (size_t t = 0; t < indices.size() / 3; ++t) {
    const float* p[3];
    for (int k = 0; k < 3; ++k) p[k] = &positions[3 * size_t{indices[3 * t + k]}];
    const double ux = p[1][0] - p[0][0], uy = p[1][1] - p[0][1];
    const double vx = p[2][0] - p[0][0], vy = p[2][1] - p[0][1];
    const double area = 0.5 * std::abs(ux * vy - uy * vx);
    const double cx = (p[0][0] + p[1][0] + p[2][0]) / 3.0, cy = (p[0][1] + p[1][1] + p[2][1]) / 3.0;
    const int px = std::min(kPixels - 1, std::max(0, static_cast<int>((cx - s.lo[0]) /
                                                                      (s.hi[0] - s.lo[0]) * kPixels)));
    const int py = std::min(kPixels - 1, std::max(0, static_cast<int>((cy - s.lo[1]) /
                                                                      (s.hi[1] - s.lo[1]) * kPixels)));
    for (int c = 0; c < 3; ++c) image[3 * (py * kPixels + px) + c] += area * colors[3 * t + c];
  }
  return image;
}

double rms_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double sum = 0, ref = 0;
  for (size_t i = 0; i < a.size(); ++i) sum += (a[i] - b[i]) * (a[i] - b[i]), ref += b[i] * b[i];
  return std::sqrt(sum / ref);  // relative to the reference image's RMS
}

const Shrub& shrub() {
  static std::unique_ptr<Shrub> s;
  if (!s) {
    s = std::make_unique<Shrub>();
    SagebrushSettings settings;
    settings.leaves = 100000;
    const TriangleSoup soup = generate_sagebrush(settings);
    s->imported = extract_aggregate(soup, classify(soup), {0.5f, 0.5f, 0.5f});
    const stochastic::AggregateStatistics st = stochastic::compute_statistics(s->imported);
    for (int k = 0; k < 2; ++k) s->lo[k] = st.bounds_min[k], s->hi[k] = st.bounds_max[k];
    std::vector<float> colors;
    for (size_t e = 0; e < s->imported.element_count(); ++e) {
      for (size_t t = s->imported.triangle_offsets[e]; t < s->imported.triangle_offsets[e + 1];
           ++t) {
        colors.insert(colors.end(), s->imported.colors[e].begin(), s->imported.colors[e].end());
      }
    }
    s->reference = splat(s->imported.positions, s->imported.indices, colors, *s);
  }
  return *s;
}

// args: 0 random / 1 stratified, 1/lambda
void BM_OrderImageError(benchmark::State& state) {
  const Shrub& s = shrub();
  const bool stratified = state.range(0) == 1;
  stochastic::SimplifySettings settings;
  settings.lambda = 1.0 / static_cast<double>(state.range(1));
  settings.depth_correction = false;   // the splat has no occlusion: Eq 3 is exact for it
  settings.contrast_correction = false;  // the same for both orders; not what is compared
  std::vector<double> errors;
  for (int seed = 0; seed < kSeeds; ++seed) {
    const std::vector<uint32_t> order =
        stratified ? stochastic::stratified_priority_order(s.imported, seed)
                   : stochastic::random_priority_order(s.imported.element_count(), seed);
    const stochastic::Aggregate prioritized = stochastic::reorder(s.imported, order);
    const stochastic::AggregateStatistics st = stochastic::compute_statistics(prioritized);
    const stochastic::SimplifiedAggregate out = stochastic::simplify(prioritized, st, settings);
    errors.push_back(rms_difference(splat(out.positions, out.indices, out.face_colors, s),
                                    s.reference));
  }
  for (auto _ : state) {
    const stochastic::SimplifiedAggregate out = stochastic::simplify(
        s.imported, stochastic::compute_statistics(s.imported), settings);
    benchmark::DoNotOptimize(splat(out.positions, out.indices, out.face_colors, s).data());
  }
  double mean = 0, var = 0;
  for (double e : errors) mean += e / kSeeds;
  for (double e : errors) var += (e - mean) * (e - mean) / (kSeeds - 1);
  state.counters["rel_rmse_mean"] = mean;
  state.counters["rel_rmse_sd"] = std::sqrt(var);
  state.counters["lambda"] = settings.lambda;
}
BENCHMARK(BM_OrderImageError)
    ->ArgsProduct({{0, 1}, {100, 20, 5, 2}})
    ->ArgNames({"stratified", "inv_lambda"})
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace thicket::hybrid

BENCHMARK_MAIN();
