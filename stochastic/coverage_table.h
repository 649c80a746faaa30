// The silhouette kept at every lambda: a factor on Eq 6's area, measured once per asset.
//
// Eq 4-6 take the elements as independent: the silhouette of lambda N elements enlarged by Eq 6
// matches that of all N on average only if elements overlap at random. Real aggregates are
// clumped (leaves in twigs overlap each other far more than at random), so the whole covers
// less than Eq 4 says, while a random subset, spread over the same volume, overlaps at random:
// enlarged by Eq 6 it sticks out (+19 % coverage at lambda 0.01 on the sagebrush, with Eq 6's r
// measured or estimated alike). The factor that removes this is measured, per asset, by
// rasterising the kept prefix as simplify() builds it against the whole aggregate, along the
// three axes, at levels of lambda in steps of sqrt(2), and kept in its statistics (and its
// element file) like the rest. Groups of elements (colour groups: leaves and flowers, green and
// dead leaves) clump differently, so one factor for the whole leaves each group's share of the
// silhouette wrong (the denser clumps gain, in what the camera sees and in the mean colour): the
// importers measure one table per group too, each on its group's own silhouette.
#pragma once

#include <vector>

#include "stochastic/aggregate.h"
#include "stochastic/alpha_mask.h"
#include "stochastic/simplify.h"
#include "stochastic/statistics.h"

namespace thicket::stochastic {

// The levels: lambda_k = 2^(-(k + 1) / 2), k = 0 .. kCoverageLevels - 1 (0.71 down to 1e-6).
constexpr int kCoverageLevels = 40;
double coverage_level_lambda(int k);

// The factor at lambda from a table of one factor per level (AggregateStatistics::
// coverage_factors): 1 for an empty table and at lambda = 1, interpolated linearly in log
// lambda between levels (and between lambda = 1 and the first level), the last level's below it.
double coverage_factor(const std::vector<float>& factors, double lambda);
double coverage_factor(const float* factors, size_t size, double lambda);

// The factor of element group g at lambda: its own table's (group_coverage_factors) when
// measured, else the aggregate's (coverage_factors).
double group_coverage_factor(const AggregateStatistics& statistics, size_t g, double lambda);

// Measures the table: at each level, the factor f on simplify()'s area (Eq 3 or 6 with
// `settings`' band and corrections, the elements' own scaling) for which the kept prefix covers
// as much as the whole aggregate, the covered area summed over the three axis-aligned views
// (rasterise_silhouette at kCoverageResolution over the aggregate's box, widened so that
// enlarged elements stay inside), solved to 0.2 % of the covered area. Levels
// that keep fewer than kMinimumCalibrated elements take the last measured factor; f stays in
// [1/8, 2]. `prioritized` must be in its final priority order with one prefix for the whole
// aggregate (not patch by patch, patches.h); `statistics` its own (r, groups), whose
// coverage_factors are ignored. Cards (elements with texture coordinates) are rasterised as
// `mask` cuts them, when given: without it a card covers its whole rectangle, kept and whole
// alike, and the factor that matches rectangles shrinks the kept leaves too much (the kept cards
// overlap each other less than the whole tree's, as leaves do, but their rectangles' overlap is
// not the leaves'). Returns an empty table for an aggregate without elements.
constexpr size_t kMinimumCalibrated = 16;
std::vector<float> measure_coverage_factors(const Aggregate& prioritized,
                                            const AggregateStatistics& statistics,
                                            const SimplifySettings& settings = {},
                                            const AlphaMask* mask = nullptr);

// Measures one table per group (AggregateStatistics::group_coverage_factors), as
// measure_coverage_factors does for the whole, with each group's elements alone (in their
// priority order) against that group's own silhouette, over the whole aggregate's box. A group
// too small to calibrate at the first level takes the whole aggregate's table (measured then,
// once). Returns an empty table for an aggregate of one group: measure_coverage_factors' table
// is then its table.
std::vector<float> measure_group_coverage_factors(const Aggregate& prioritized,
                                                  const AggregateStatistics& statistics,
                                                  const SimplifySettings& settings = {},
                                                  const AlphaMask* mask = nullptr);

// What an importer stores (thicket pack into the element file, the scene importers into the
// prepared cache): one table per group for an aggregate of several groups
// (statistics.group_coverage_factors), else the whole aggregate's (statistics.coverage_factors),
// so that an asset is enlarged the same way whatever it came from.
void measure_silhouette_factors(const Aggregate& prioritized, AggregateStatistics& statistics,
                                const AlphaMask* mask = nullptr);

}  // namespace thicket::stochastic
