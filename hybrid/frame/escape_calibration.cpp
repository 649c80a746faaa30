#include "hybrid/frame/escape_calibration.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "hybrid/frame/detail/probe_setup.h"
#include "hybrid/frame/detail/render_scene.h"
#include "hybrid/frame/occluder_calibration.h"  // kCalibratedElements
#include "render/visibility_probe.h"
#include "stochastic/coverage_table.h"
#include "stochastic/patches.h"

namespace thicket::hybrid {
namespace {

constexpr size_t kBins = static_cast<size_t>(render::kEscapeBins);
constexpr double kMinimumEscapeWeight = 1e-3;

double lit_fraction(size_t lit, size_t hits) { return hits > 0 ? double(lit) / double(hits) : 0.0; }

// One level's row: P_full / P_kept per bin; where a bin has too few hits, the same over its view
// bin's elevations, and where that has too few, over every bin (v_full / v_kept).
void weights_row(const render::ProbeResult& full, const render::ProbeResult& kept,
                 size_t minimum_hits, float* row) {
  const double pooled = kept.visibility > 0 ? full.visibility / kept.visibility : 1.0;
  auto ratio = [&](size_t first, size_t count, double fallback) {
    size_t full_hits = 0, full_lit = 0, kept_hits = 0, kept_lit = 0;
    for (size_t b = first; b < first + count; ++b) {
      full_hits += full.bin_hits[b], full_lit += full.bin_lit[b];
      kept_hits += kept.bin_hits[b], kept_lit += kept.bin_lit[b];
    }
    const bool enough = std::min(full_hits, kept_hits) >= minimum_hits && kept_lit > 0;
    return enough ? lit_fraction(full_lit, full_hits) / lit_fraction(kept_lit, kept_hits) : fallback;
  };
  const size_t elevations = size_t(render::kEscapeElevationBins);
  for (size_t v = 0; v < size_t(render::kEscapeViewBins); ++v) {
    const double view_ratio = ratio(v * elevations, elevations, pooled);
    for (size_t e = 0; e < elevations; ++e) {
      // Within the element file's range (stochastic/element_file.h): a bin the whole aggregate
      // closes all but completely (a ratio of 0) or the kept elements nearly so (above 16) is
      // as dark, or as bright, in an image at these bounds.
      const double w = ratio(v * elevations + e, 1, view_ratio);
      row[v * elevations + e] = static_cast<float>(std::clamp(w, kMinimumEscapeWeight, 16.0));
    }
  }
}

// Simplified elements as the probe's geometry: the triangles as a mesh, the curves as the
// renderer's curve set (detail/render_scene.h).
class ProbeScene {
 public:
  ProbeScene(stochastic::SimplifiedAggregate s, const render::SurfaceTexture& texture) {
    mesh_.positions = std::move(s.positions);
    mesh_.indices = std::move(s.indices);
    if (!texture.empty() && !s.texcoords.empty()) {
      mesh_.texcoords = std::move(s.texcoords);
      mesh_.texture = texture;
    }
    if (!s.curve_indices.empty()) {
      curves_ = render_curves(s.curve_basis, std::move(s.curve_points), std::move(s.curve_indices));
    }
  }
  render::ProbeGeometry geometry() const {
    return {mesh_.indices.empty() ? nullptr : &mesh_, curves_.indices.empty() ? nullptr : &curves_};
  }
  bool empty() const { return mesh_.indices.empty() && curves_.indices.empty(); }

 private:
  render::TriangleMesh mesh_;
  render::CurveSet curves_;
};

}  // namespace

std::vector<float> measure_escape_weights(const stochastic::Aggregate& a,
                                          const stochastic::AggregateStatistics& st,
                                          const stochastic::SimplifySettings& frame,
                                          const std::vector<uint32_t>& patch_offsets,
                                          const render::SurfaceTexture& texture,
                                          size_t probe_rays) {
  if (a.element_count() == 0) return {};
  render::VisibilityProbe probe = detail::probe_around(st);
  probe.rays = probe_rays;
  const size_t minimum_hits = std::max<size_t>(
      1, static_cast<size_t>(double(kEscapeBinMinimumHits) * double(probe_rays) /
                             double(kEscapeProbeRays)));
  probe.view_bins = render::kEscapeViewBins;
  probe.elevation_bins = render::kEscapeElevationBins;
  // The whole aggregate as frames render it unsimplified: simplify() at lambda 1 keeps every
  // element at its own size and colour, in the renderer's geometry (curves as its curves).
  stochastic::SimplifySettings all = frame;
  all.lambda = 1.0;
  all.alpha = 1.0;
  ProbeScene whole(stochastic::simplify(a, st, all), texture);
  const render::ProbeResult full = render::probe_visibility(whole.geometry(), whole.geometry(), probe);
  if (full.hits == 0) return {};
  std::vector<float> table(size_t(stochastic::kCoverageLevels) * kBins, 1.f);
  const double n = static_cast<double>(a.element_count());
  const bool patched = patch_offsets.size() > 2;
  // Level k's row, or false when the level keeps too few elements to measure.
  auto measure_level = [&](int k) {
    stochastic::SimplifySettings s = frame;
    s.lambda = stochastic::coverage_level_lambda(k);
    s.alpha = 1.0;  // colours do not change visibility
    if (s.lambda * n < double(kCalibratedElements)) return false;
    // Every patch at the same lambda, each its own prefix, as a frame plans a patched object
    // whose patches share one lambda.
    const std::vector<stochastic::PatchLevel> levels(
        patched ? patch_offsets.size() - 1 : 0, stochastic::PatchLevel{s.lambda, 1.0});
    ProbeScene kept(patched ? stochastic::simplify_patches(stochastic::view_of(a), patch_offsets,
                                                           levels, st, s)
                            : stochastic::simplify(a, st, s),
                    texture);
    if (kept.empty()) return false;
    const render::ProbeResult on_kept =
        render::probe_visibility(kept.geometry(), kept.geometry(), probe);
    if (on_kept.hits == 0) return false;
    weights_row(full, on_kept, minimum_hits, &table[size_t(k) * kBins]);
    return true;
  };
  // Every other level is probed (one per halving of lambda), and the levels between take the
  // mean of their neighbours' rows: linear in log lambda, as escape_weights_at reads the table.
  // The weights change smoothly with lambda (the kept sets are nested prefixes), and half the
  // levels is half the import's probe time.
  int last = -1;
  for (int k = 0; k < stochastic::kCoverageLevels; k += 2) {
    if (measure_level(k)) {
      last = k;
      continue;
    }
    if (k - 1 > last && measure_level(k - 1)) last = k - 1;  // the deepest level still measurable
    break;
  }
  if (last < 0) return {};
  for (int k = 1; k < last; k += 2) {
    for (size_t b = 0; b < kBins; ++b) {
      table[size_t(k) * kBins + b] =
          0.5f * (table[size_t(k - 1) * kBins + b] + table[size_t(k + 1) * kBins + b]);
    }
  }
  for (int k = last + 1; k < stochastic::kCoverageLevels; ++k) {
    std::copy_n(&table[size_t(last) * kBins], kBins, &table[size_t(k) * kBins]);
  }
  return table;
}

render::EscapeWeights escape_weights_at(const std::vector<float>& table, double lambda) {
  render::EscapeWeights w;
  if (table.empty()) return w;
  if (table.size() != size_t(stochastic::kCoverageLevels) * kBins) {
    throw std::invalid_argument("escape weights: a table of " + std::to_string(table.size()) +
                                " values, expected " +
                                std::to_string(stochastic::kCoverageLevels * render::kEscapeBins));
  }
  std::vector<float> column(static_cast<size_t>(stochastic::kCoverageLevels));
  for (size_t b = 0; b < kBins; ++b) {
    for (size_t k = 0; k < column.size(); ++k) column[k] = table[k * kBins + b];
    w.by_bin[b] = static_cast<float>(stochastic::coverage_factor(column, lambda));
  }
  w.active = lambda < 1.0;
  return w;
}

}  // namespace thicket::hybrid
