// Occluders: a second subset of an aggregate's elements, disjoint from the kept ones, that a
// share of the shadow and sky rays sees in their place (the renderer's RayVisibility,
// render/ray_visibility.h).
//
// Why (bench/fidelity-causes.md). Eq 3-6 keep an aggregate's area, so rays that cross it
// independently of the camera (a ground point's shadow ray) see the same mean occlusion. A
// secondary ray that leaves a point the camera sees is not independent of the camera's ray: the
// camera found free space towards itself, and the same gaps let light in from nearby directions
// (the hot spot of foliage). How far that correlation reaches scales with the size of the
// elements and the gaps between them, and the kept elements are 1/sqrt(lambda) larger: a point
// seen by the camera is too often lit as well. Measured on the sagebrush (leaves in twigs of 64):
// +4 to +13 % mean luminance at lambda 0.3 to 0.03 with the kept leaves as their own occluders.
// An independent set (the same lambda, other elements) has no correlation with the camera at
// all, and is as much too dark (-3 % at lambda 0.3).
//
// The model: the camera-light covariance is proportional to the correlation length of the
// occluding structure, which is the elements' size. The kept set's is 1/sqrt(lambda) times the
// original's, the independent set's is zero, so a share sqrt(lambda) of the secondary rays that
// sees the kept set and 1 - sqrt(lambda) that sees an independent set has, in expectation, the
// original covariance; both sets keep the area, so rays independent of the camera see the
// original mean occlusion either way. Measured (occluders as many as the kept elements): +0.6 /
// +1.2 / +4.1 % at lambda 0.3 / 0.1 / 0.03
// (the last with the coverage +8 % of Eq 6 at small lambda), and within 1.3 % for the same leaves
// unclumped, which had no bias to remove. It is not general: leaves in dense clumps (256 a twig)
// come out far too dark with it (-0.6 -> -12.3 % at lambda 0.1), twigs of 16 gain only a third,
// and it over-corrects where lambda is far below what the element's size on screen asks for
// (lambda 0.1 at b = 0.5: -4 to -6 %; the kept set alone is unbiased there). So scenes have it
// off unless they ask (hybrid's SimplificationSettings::occluders).
//
// The share can instead be measured for each asset (calibrated_share, from a table that hybrid's
// occluder calibration fills with the renderer's ray caster): on the plant the model was fitted
// on it finds the model again, and it gives dense clumps more of the kept set (256 a twig, lambda
// 0.1: -12.3 -> -9.1 %), which is better but not enough to turn the occluders on by default.
//
// The independent set is a uniformly random subset, disjoint from the kept prefix: the far end
// of the priority order, read backwards with the transition band mirrored (element i at
// x = (i + 0.5) / N sits at 1 - x in the occluders' order), enlarged by Eq 3 or Eq 6 like the
// kept ones. Its lambda is the kept lambda times the share of rays that see it: the occluders
// are sampled in proportion to their use (measured: the same bias as a set of the kept set's
// size within the spread over orders, +0.3 / +1.0 / +4.1 % at lambda 0.3 / 0.1 / 0.03, at 45 /
// 68 / 83 % of its memory; a quarter of the kept lambda is too coarse at 0.03, +7.4 %). Only the
// prefix and the far end of an element file are read, never its middle.
//
// Where the far end has no room for that many (the kept band reaches past what the occluders'
// band needs, towards lambda = 1), the set shrinks to the room and its share with it, so the
// share is continuous in lambda (a dolly never pops in its shadows) and reaches 0 where the kept
// band covers the whole order: near lambda = 1 the kept elements are barely enlarged and are
// their own occluders.
#pragma once

#include <vector>

#include "stochastic/aggregate.h"
#include "stochastic/simplify.h"
#include "stochastic/statistics.h"

namespace thicket::stochastic {

struct OccluderLevel {
  // Share of secondary rays that see the occluders instead of the kept elements:
  // min(1 - kept_share, room / lambda), kept_share sqrt(lambda) by the model above or measured
  // for the asset (calibrated_share), room the largest occluder lambda that fits beside the
  // kept band (0: none are built).
  double weight = 0.0;
  double lambda = 0.0;  // the occluder set's own Eq 1 fraction: lambda * weight
};

// The occluders for an aggregate kept at `lambda` with band half-width `transition`
// (TransitionBand's arguments; lambda in (0, 1], transition >= 0). `room_lambda` (at least
// lambda): the room is what the kept band of this larger lambda leaves (patches.h: a patch reads
// up to its largest neighbour's lambda). Throws std::invalid_argument for arguments
// TransitionBand refuses.
// `kept_share` in [0, 1], or negative for the model's sqrt(lambda).
OccluderLevel occluder_level(double lambda, double transition, double room_lambda = 0.0,
                             double kept_share = -1.0);

// The share of secondary rays that should see the kept elements at `lambda`, from an asset's
// measured table (AggregateStatistics::kept_shares, one per coverage level of coverage_table.h;
// interpolated linearly in log lambda, 1 at lambda = 1, the last level's below it), or the
// model's sqrt(lambda) for an empty table.
double calibrated_share(const std::vector<float>& kept_shares, double lambda);

// The occluder set for `settings` (the kept set's: lambda, transition, Eq 3/6 as for simplify();
// no colours, which no ray shades: face_colors and curve_segment_colors are left empty):
// elements [N - m, N) with m = TransitionBand(level.lambda, t).elements_read(N), never more
// than the kept band leaves, element e enlarged by the band at 1 - x_e. The view
// must hold those elements (view.first <= N - m, view.available = N); throws
// std::invalid_argument otherwise. With weight 0 the output is empty.
void simplify_occluders_into(const AggregateView& prioritized,
                             const AggregateStatistics& statistics,
                             const SimplifySettings& settings, SimplifiedAggregate& out);

// The same with a level per element of the far end, for lambda that varies over an object
// (patches.h): element e of [N - m, N), m = far_levels.size(), is enlarged at the occluder level
// of its own kept level far_levels[e - (N - m)] (occluder_level of its lambda, with the room
// that room_lambda's kept band leaves; its alpha is unused), and left out where that level
// has no weight. The caller keeps the range disjoint from the kept prefix of room_lambda
// (occluder_elements_read_up_to).
void simplify_occluders_into(const AggregateView& prioritized,
                             const AggregateStatistics& statistics,
                             const SimplifySettings& settings,
                             const std::vector<DetailLevel>& far_levels, double room_lambda,
                             SimplifiedAggregate& out);

// The elements simplify_occluders_into reads from the end of an aggregate of n elements
// (kept_share as for occluder_level).
size_t occluder_elements_read(size_t n, double lambda, double transition,
                              double kept_share = -1.0);

// The elements from the end that hold the occluders of every element whose kept lambda is at
// most max_lambda, disjoint from the kept band of max_lambda: a bound for per-element levels.
size_t occluder_elements_read_up_to(size_t n, double max_lambda, double transition);

}  // namespace thicket::stochastic
