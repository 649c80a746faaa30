// Per-asset statistics the method needs, computed once when the asset is imported or packed.
#pragma once

#include <array>
#include <vector>

#include "stochastic/aggregate.h"
#include "stochastic/contrast.h"

namespace thicket::stochastic {

struct AggregateStatistics {
  size_t element_count = 0;
  std::vector<GroupColorStatistics> groups;
  // a: one-sided area of an element, mean over elements. A curve's area is its length times
  // twice its radius (the integral of 2 r ds, curves.h measure_curve): what it covers seen
  // side-on, a tube's silhouette or a ray-facing ribbon.
  double mean_element_area = 0;
  double element_size = 0;       // sqrt(a): the element's linear size
  // The mean over elements of each element's length: a triangle element's diameter (its two
  // farthest vertices), a curve's arc length. length / element_size sets how an element's
  // footprint on screen shrinks with b (footprint.h). 0: not known (element files of format
  // version 2 and older), which the planner reads as the paper's linear model.
  double element_length = 0;
  // Over the triangle vertices and the curve control points widened by their radii.
  std::array<float, 3> bounds_min{0, 0, 0}, bounds_max{0, 0, 0};
  // r = a/V = D/N (section 3.3, Eq 4-6), measured by rasterising the aggregate along the three
  // axes (coverage_r, averaged), which sees the aggregate's own silhouette, its clumping and
  // holes. r_estimate is the geometric estimate it replaces, kept for reports: a flat element's
  // mean projected area is a/2 (a curve's pi/4 a: it shows |sin| of its side-on area where a
  // flat element shows |cos|), and by Cauchy's formula a convex body's mean projected area is
  // its surface area / 4, here that of the bounding box; it takes the whole box as covered, so
  // it underestimates r (2.3x on the sagebrush). Both clamped to [0, 1]. Where nothing covers
  // a sample (every element edge-on along every axis) r is the estimate.
  double r = 0;
  double r_estimate = 0;
  // k1 (section 3.4): elements touching a covered pixel at b = 1, where an element's area is one
  // pixel: N mean(max(1, length / sqrt(a))) / (V / a), V the covered area measured with r, so
  // that k = k1 / footprint_size(b) (footprint.h) at any b. At least 1.
  double k1 = 1;
  // One factor on Eq 6's area per level of lambda, measured so that the kept elements' silhouette
  // is the whole's (coverage_table.h); empty: not measured (compute_statistics does not; the
  // importers and thicket pack do), which applies no factor.
  std::vector<float> coverage_factors;
  // The same for each group, each fitted on its group's own silhouette (coverage_table.h
  // measure_group_coverage_factors): kCoverageLevels factors for group 0, then group 1, and so
  // on; empty: not measured (the importers measure it with simplification.coverage, thicket
  // pack always, into the element file's group records). When present it replaces
  // coverage_factors, which is then not measured either, so that groups that
  // clump differently keep their own share of the silhouette (flowers, wider and in dense
  // clusters at a crown's top, gain on scattered leaves when all share one factor).
  std::vector<float> group_coverage_factors;
  // The share of secondary rays that should see the kept elements rather than the occluder set,
  // per coverage level (occluders.h calibrated_share), measured with the renderer (hybrid's
  // occluder calibration); empty: not measured, the model's sqrt(lambda).
  std::vector<float> kept_shares;
  // What an escaping secondary ray from a kept element is worth, per coverage level and bin of
  // the angle between view and ray: kCoverageLevels rows of render::kEscapeBins weights, measured
  // with the renderer (hybrid's escape calibration, escape_calibration.h); empty: not measured
  // (the scene key simplification.visibility_correction measures it), every ray worth 1.
  std::vector<float> escape_weights;
  // Whether escape_weights were measured on kept elements enlarged with the silhouette factor
  // (simplification.coverage) or without it: the factor's smaller kept elements let more light
  // through, so weights measured one way under- or over-correct frames built the other way.
  // Element files before version 6 hold weights measured without it.
  bool escape_weights_with_silhouette = false;
  double max_extent() const;  // the bounding box's largest side
};

// Throws std::invalid_argument if the aggregate is inconsistent (see validate()).
AggregateStatistics compute_statistics(const Aggregate& aggregate);

// r = a/V = D/N measured the way section 3.3 suggests, by rendering: the aggregate is
// rasterised orthographically along `axis` (0 = x, 1 = y, 2 = z) onto resolution x resolution
// sample points over its bounding box; V is the covered area (the fraction of points covered
// by any element, times the box's projected area) and a the mean projected element area (a
// curve drawn as the quads of its chords, measure_curve's, 2 r wide across their projection), so
// that a/V = (total projected area / V) / N = D/N. Unlike compute_statistics' geometric
// estimate it sees clumping (elements hiding each other) and holes. Returns 0 when nothing is
// covered (every element edge-on). Throws std::invalid_argument for axis > 2, resolution < 1
// or an inconsistent aggregate.
double coverage_r(const Aggregate& aggregate, int axis, int resolution = 512);

// The resolution compute_statistics rasterises at (per axis).
constexpr int kCoverageResolution = 512;

}  // namespace thicket::stochastic
