// The escape weights of a simplified aggregate's kept elements (render/escape_weights.h),
// measured once per asset with the renderer's ray caster: how much less often a secondary ray
// leaving a point the camera sees escapes the whole aggregate than the kept elements.
//
// Why it is needed: the kept elements are lambda of the whole, each enlarged (Eq 3 / Eq 6), so
// their gaps are larger, and the points the camera sees through them get more sun and sky than
// the whole aggregate's points do (bench/fidelity-causes.md: render::probe_visibility's v_kept /
// v_full tracks the rendered brightening to about 1.5 points at every lambda). The weight of an
// escaping ray is the ratio of the two probabilities, P_full / P_kept, per bin of the ray's angles
// to the view and to the object's up axis; a ray that the kept elements block stays blocked. So the kept
// elements are lit as the whole is, on average over the points the camera sees, while the rays
// that cross the whole aggregate (the camera's, the shadows it casts on the ground) are
// untouched, and they already see its area right (Eq 3 / Eq 6).
//
// What it does not know: the light's azimuth about the asset's up axis (the probe's views and
// rays are isotropic; only the angles between view and ray and between up and ray are kept),
// and the scene around the asset (an escaping ray that the ground or another object blocks
// still counts 0).
#pragma once

#include <cstdint>
#include <vector>

#include "render/escape_weights.h"
#include "render/texture.h"
#include "stochastic/aggregate.h"
#include "stochastic/simplify.h"
#include "stochastic/statistics.h"

namespace thicket::hybrid {

// Probe rays per measurement (the whole aggregate, and each level's kept elements): about 60,000
// hits in a typical bin of the 16, whose visibility then has a standard error under 1 % of itself.
constexpr size_t kEscapeProbeRays = 1000000;
// A bin with fewer probe hits than this (standard error about 1.5 % of a visibility of 0.3) takes
// its view bin's ratio over every elevation, or failing that the level's pooled v_full / v_kept;
// in proportion for another number of rays.
constexpr size_t kEscapeBinMinimumHits = 10000;

// The table, render::kEscapeBins weights per coverage level (stochastic::kCoverageLevels:
// lambda = 2^(-(k + 1) / 2)), in AggregateStatistics::escape_weights' layout: each level's kept
// elements built as frames build them (`frame` with its lambda replaced: the band, Eq 3 / Eq 6
// and the coverage factor; the statistics' own coverage table), probed against themselves, and
// the whole aggregate against itself, through the same probe rays; triangles and curves alike
// (curves as the renderer's flat ribbons, each cosine ray skipping its own curve as the
// renderer's secondary rays do). Every other level is measured (one per halving of lambda; the
// levels between take their neighbours' mean), while a level keeps at least kCalibratedElements
// elements (occluder_calibration.h); lower levels take the last measured row. `prioritized` in
// its final order: one prefix, or with `patch_offsets` (PreparedObject::patch_offsets, more
// than one patch) a prefix per patch, every patch at the level's lambda. `texture`: the
// aggregate's (PreparedObject::aggregate_texture), whose alpha mask makes holes in its cards for
// the probe as for the renderer. Returns an empty table for an aggregate without elements or too
// few. Throws std::invalid_argument for a texture that cannot be read.
std::vector<float> measure_escape_weights(const stochastic::Aggregate& prioritized,
                                          const stochastic::AggregateStatistics& statistics,
                                          const stochastic::SimplifySettings& frame = {},
                                          const std::vector<uint32_t>& patch_offsets = {},
                                          const render::SurfaceTexture& texture = {},
                                          size_t probe_rays = kEscapeProbeRays);

// The weights at lambda from the table: each bin interpolated linearly in log lambda between
// levels, as stochastic::coverage_factor does (weight 1 at lambda = 1). Inactive for an empty
// table. Throws std::invalid_argument for a table of another size.
render::EscapeWeights escape_weights_at(const std::vector<float>& table, double lambda);

}  // namespace thicket::hybrid
