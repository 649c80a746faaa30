// The share of an aggregate's secondary rays that should see its kept elements rather than its
// occluder set (stochastic/occluders.h), measured once per asset with the renderer's ray caster
// instead of taken from the model's sqrt(lambda).
//
// The model (the camera-light covariance proportional to the elements' size) fits the demo
// plant's twigs of 64 and not others: leaves in dense clumps came out far too dark with it, and
// twigs of 16 gained a third of their bias back (bench/fidelity-causes.md). What it stands for
// can be measured directly: render::probe_visibility gives the mean cosine-weighted visibility
// of the points rays from random directions see, for the whole aggregate against itself
// (v_full), for the kept elements against themselves (v_kept) and against an independent set
// (v_independent). A share w of secondary rays seeing the kept set gives
// w v_kept + (1 - w) v_independent in expectation, which equals v_full at
// w = (v_full - v_independent) / (v_kept - v_independent), clamped to [0, 1].
#pragma once

#include <vector>

#include "stochastic/aggregate.h"
#include "stochastic/statistics.h"

namespace thicket::hybrid {

// One share per coverage level (stochastic::kCoverageLevels: lambda = 2^(-(k + 1) / 2)),
// measured at every other level while the kept set has at least kCalibratedElements elements
// and interpolated in between; levels below take the last measured share. `prioritized` in its
// final order, one prefix for the whole aggregate; `statistics` its own. The kept and occluder
// sets are built as frames build them: with the coverage table when `coverage_correction`
// (SimplificationSettings::coverage), else Eq 6 alone. Only its triangle elements count.
// Returns an empty table (the model) for an aggregate without triangles.
constexpr size_t kCalibratedElements = 64;
std::vector<float> measure_kept_shares(const stochastic::Aggregate& prioritized,
                                       const stochastic::AggregateStatistics& statistics,
                                       bool coverage_correction = false);

}  // namespace thicket::hybrid
