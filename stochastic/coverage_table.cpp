#include "stochastic/coverage_table.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "stochastic/silhouette.h"
#include "stochastic/transition.h"

namespace thicket::stochastic {

double coverage_level_lambda(int k) { return std::exp2(-0.5 * (k + 1)); }

double coverage_factor(const std::vector<float>& factors, double lambda) {
  return coverage_factor(factors.data(), factors.size(), lambda);
}

double group_coverage_factor(const AggregateStatistics& st, size_t g, double lambda) {
  const size_t levels = kCoverageLevels;
  if (st.group_coverage_factors.size() >= (g + 1) * levels) {
    return coverage_factor(st.group_coverage_factors.data() + g * levels, levels, lambda);
  }
  return coverage_factor(st.coverage_factors, lambda);
}

double coverage_factor(const float* factors, size_t size, double lambda) {
  if (size == 0 || !(lambda < 1.0)) return 1.0;
  // Position in the table: lambda_k = 2^(-(k + 1) / 2), so k = -2 log2(lambda) - 1, and
  // k = -1 stands for lambda = 1 (factor 1).
  const double k = -2.0 * std::log2(std::max(lambda, 1e-300)) - 1.0;
  const int last = static_cast<int>(size) - 1;
  if (k >= last) return factors[size - 1];
  const int k0 = static_cast<int>(std::floor(k));
  const double w = k - k0;
  const double f0 = k0 < 0 ? 1.0 : factors[size_t(k0)];
  return f0 + w * (double(factors[size_t(k0 + 1)]) - f0);
}

namespace {

// The box the views rasterise over: the aggregate's, widened by a quarter on every side so
// that enlarged elements near its faces still count.
struct ViewBox {
  std::array<float, 3> lo, hi;
  explicit ViewBox(const AggregateStatistics& st) {
    for (int c = 0; c < 3; ++c) {
      const float margin = 0.25f * (st.bounds_max[c] - st.bounds_min[c]);
      lo[c] = st.bounds_min[c] - margin;
      hi[c] = st.bounds_max[c] + margin;
    }
  }
};

double covered_area(SilhouetteGeometry g, const ViewBox& box, const AlphaMask* mask) {
  if (g.texcoords) g.mask = mask;
  double covered = 0;
  for (int axis = 0; axis < 3; ++axis) {
    covered += rasterise_silhouette(g, box.lo, box.hi, axis, kCoverageResolution).covered;
  }
  return covered;
}

// The covered area of the prefix simplified at `lambda` with its area times f (a one-entry
// table that applies f at every lambda).
struct PrefixCoverage {
  AggregateView prioritized;
  AggregateStatistics statistics;
  SimplifySettings settings;
  const ViewBox& box;
  const AlphaMask* mask;
  SimplifiedAggregate out;
  double operator()(double lambda, double f) {
    statistics.coverage_factors.assign(1, static_cast<float>(f));
    statistics.group_coverage_factors.clear();
    settings.lambda = lambda;
    settings.coverage_correction = true;
    simplify_into(prioritized, statistics, settings, out);
    return covered_area(SilhouetteGeometry::of(out), box, mask);
  }
};

// The factor in [1/8, 2] at which coverage(f) = target (coverage grows with f), to 0.2 % of the
// target: from `start` (the previous level's factor, usually within a few per cent), steps of
// 10 % that double until the root is bracketed, then regula falsi on log f with the Illinois
// step. Three or four evaluations a level.
template <class Coverage>
double solve_factor(Coverage& coverage, double lambda, double target, double start) {
  const double lo = std::log(0.125), hi = std::log(2.0), tolerance = 0.002 * target;
  double a = std::clamp(std::log(start), lo, hi);
  double fa = coverage(lambda, std::exp(a)) - target;
  if (std::abs(fa) <= tolerance) return std::exp(a);
  const double direction = fa < 0 ? 1.0 : -1.0;  // below the target: grow
  double b = a, fb = fa;
  for (double step = std::log(1.1); fa * fb > 0; step *= 2) {
    a = b, fa = fb;
    if (a == (direction > 0 ? hi : lo)) return std::exp(a);  // the limit does not reach it
    b = std::clamp(a + direction * step, lo, hi);
    fb = coverage(lambda, std::exp(b)) - target;
    if (std::abs(fb) <= tolerance) return std::exp(b);
  }
  int side = 0;
  double x = b;
  for (int iteration = 0; iteration < 30; ++iteration) {
    x = (a * fb - b * fa) / (fb - fa);
    const double fx = coverage(lambda, std::exp(x)) - target;
    if (std::abs(fx) <= tolerance) break;
    if ((fx < 0) == (fa < 0)) {
      a = x, fa = fx;
      if (side == -1) fb *= 0.5;  // Illinois: the same end twice, halve the other's weight
      side = -1;
    } else {
      b = x, fb = fx;
      if (side == 1) fa *= 0.5;
      side = 1;
    }
  }
  return std::exp(x);
}

// The table of the elements `prioritized` holds (total_elements of them, in priority order),
// whose silhouette alone is `target`.
std::vector<float> measure_table(const AggregateView& prioritized, double target,
                                 const AggregateStatistics& statistics,
                                 const SimplifySettings& settings, const ViewBox& box,
                                 const AlphaMask* mask) {
  const size_t n = prioritized.total_elements;
  PrefixCoverage coverage{prioritized, statistics, settings, box, mask, {}};
  std::vector<float> factors;
  double f = 1.0;
  for (int k = 0; k < kCoverageLevels; ++k) {
    const double lambda = coverage_level_lambda(k);
    if (lambda * double(n) >= double(kMinimumCalibrated)) {
      f = solve_factor(coverage, lambda, target, f);  // the previous level's is a good start
    }
    factors.push_back(static_cast<float>(f));
  }
  return factors;
}

}  // namespace

std::vector<float> measure_coverage_factors(const Aggregate& prioritized,
                                            const AggregateStatistics& statistics,
                                            const SimplifySettings& settings,
                                            const AlphaMask* mask) {
  const size_t n = prioritized.element_count();
  if (n == 0) return {};
  const ViewBox box(statistics);
  const double target = covered_area(SilhouetteGeometry::of(prioritized), box, mask);
  if (target <= 0) return {};  // every element edge-on along every axis: nothing to keep
  return measure_table(view_of(prioritized), target, statistics, settings, box, mask);
}

std::vector<float> measure_group_coverage_factors(const Aggregate& prioritized,
                                                  const AggregateStatistics& statistics,
                                                  const SimplifySettings& settings,
                                                  const AlphaMask* mask) {
  const size_t n = prioritized.element_count(), groups = prioritized.group_count;
  if (n == 0 || groups <= 1) return {};
  std::vector<float> whole;  // measured only for a group that needs it
  const ViewBox box(statistics);
  std::vector<float> tables;
  tables.reserve(groups * kCoverageLevels);
  for (size_t g = 0; g < groups; ++g) {
    // The group's elements first, in their priority order (a random order of the whole is one
    // of each group), the rest after them; the view holds only the group's.
    std::vector<uint32_t> order;
    order.reserve(n);
    for (size_t e = 0; e < n; ++e) {
      if (prioritized.groups[e] == g) order.push_back(static_cast<uint32_t>(e));
    }
    const size_t count = order.size();
    double target = 0;
    Aggregate grouped;
    if (double(count) * coverage_level_lambda(0) >= double(kMinimumCalibrated)) {
      for (size_t e = 0; e < n; ++e) {
        if (prioritized.groups[e] != g) order.push_back(static_cast<uint32_t>(e));
      }
      grouped = reorder(prioritized, order);
      SilhouetteGeometry alone = SilhouetteGeometry::of(grouped);
      alone.triangles = grouped.triangle_offsets[count];
      alone.curve_segments = grouped.has_curves() ? grouped.curve_segment_offsets[count] : 0;
      target = covered_area(alone, box, mask);
    }
    if (target <= 0) {  // too few to calibrate, or edge-on along every axis
      if (whole.empty()) whole = measure_coverage_factors(prioritized, statistics, settings, mask);
      if (whole.empty()) whole.assign(kCoverageLevels, 1.f);  // nothing covers: no factor
      tables.insert(tables.end(), whole.begin(), whole.end());
      continue;
    }
    AggregateView view = view_of(grouped);
    view.total_elements = view.available = count;
    const std::vector<float> table = measure_table(view, target, statistics, settings, box, mask);
    tables.insert(tables.end(), table.begin(), table.end());
  }
  return tables;
}

void measure_silhouette_factors(const Aggregate& prioritized, AggregateStatistics& statistics,
                                const AlphaMask* mask) {
  statistics.group_coverage_factors =
      measure_group_coverage_factors(prioritized, statistics, SimplifySettings{}, mask);
  statistics.coverage_factors.clear();
  if (statistics.group_coverage_factors.empty()) {
    statistics.coverage_factors =
        measure_coverage_factors(prioritized, statistics, SimplifySettings{}, mask);
  }
}

}  // namespace thicket::stochastic
