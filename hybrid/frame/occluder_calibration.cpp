#include "hybrid/frame/occluder_calibration.h"

#include <algorithm>
#include <cmath>

#include "hybrid/frame/detail/probe_setup.h"
#include "render/visibility_probe.h"
#include "stochastic/coverage_table.h"
#include "stochastic/occluders.h"
#include "stochastic/simplify.h"

namespace thicket::hybrid {
namespace {

// The share at one level: the kept set and an independent set at the occluders' full weight.
double share_at(const stochastic::Aggregate& a, const stochastic::AggregateStatistics& st,
                double lambda, bool coverage, double v_full, const render::VisibilityProbe& probe) {
  stochastic::SimplifySettings s;
  s.lambda = lambda;
  s.coverage_correction = coverage;
  s.occluder_share = 0.0;  // every secondary ray on the independent set: as many as the kept
  const stochastic::SimplifiedAggregate kept = stochastic::simplify(a, st, s);
  stochastic::SimplifiedAggregate independent;
  stochastic::simplify_occluders_into(stochastic::view_of(a), st, s, independent);
  if (kept.indices.empty() || independent.indices.empty()) return 1.0;
  const render::TriangleMesh k = detail::probe_mesh(kept.positions, kept.indices);
  const render::TriangleMesh i = detail::probe_mesh(independent.positions, independent.indices);
  const render::ProbeResult on_kept = render::probe_visibility(k, k, probe);
  const render::ProbeResult on_independent = render::probe_visibility(k, i, probe);
  const double spread = on_kept.visibility - on_independent.visibility;
  // The two sets see the same points through the same probe rays, so their difference is far
  // less noisy than either; below 4 standard errors it is not there, and the kept set does.
  if (!(std::abs(spread) > 4 * on_kept.standard_error)) return 1.0;
  return std::clamp((v_full - on_independent.visibility) / spread, 0.0, 1.0);
}

}  // namespace

std::vector<float> measure_kept_shares(const stochastic::Aggregate& a,
                                       const stochastic::AggregateStatistics& st, bool coverage) {
  if (a.triangle_count() == 0) return {};
  const render::TriangleMesh full = detail::probe_mesh(a.positions, a.indices);
  const render::VisibilityProbe probe = detail::probe_around(st);
  const double v_full = render::probe_visibility(full, full, probe).visibility;
  // Measured at the odd levels (lambda 1/2, 1/4, ...), each even level between its neighbours.
  std::vector<float> shares(stochastic::kCoverageLevels, -1.f);
  const double n = static_cast<double>(a.element_count());
  int last = -1;
  for (int k = 1; k < stochastic::kCoverageLevels; k += 2) {
    const double lambda = stochastic::coverage_level_lambda(k);
    if (lambda * n < double(kCalibratedElements)) break;
    shares[size_t(k)] = static_cast<float>(share_at(a, st, lambda, coverage, v_full, probe));
    last = k;
  }
  if (last < 0) return {};
  for (int k = 0; k < stochastic::kCoverageLevels; ++k) {
    if (shares[size_t(k)] >= 0) continue;
    if (k > last) {
      shares[size_t(k)] = shares[size_t(last)];
    } else {
      const float before = k == 0 ? 1.f : shares[size_t(k - 1)];  // lambda = 1 before level 0
      shares[size_t(k)] = 0.5f * (before + shares[size_t(k + 1)]);
    }
  }
  return shares;
}

}  // namespace thicket::hybrid
