// Stochastic simplification of one aggregate for one detail level: read the first elements in
// priority order, enlarge them to keep the area, pull their colours toward their group's mean
// to keep the contrast, and fade the last ones over the transition band.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "stochastic/aggregate.h"
#include "stochastic/statistics.h"

namespace thicket::stochastic {

// One lambda and its contrast alpha: an object's, a patch's (patches.h) or one element's.
struct DetailLevel {
  double lambda = 1.0;  // Eq 1, in (0, 1]
  double alpha = 1.0;   // Eq 23
};

struct SimplifySettings {
  double lambda = 1.0;             // fraction kept, in (0, 1] (Eq 1)
  double transition = 0.1;         // half-width of the fade band (section 3.5; the paper's 0.1)
  bool area_correction = true;     // Eq 3: enlarge kept elements by 1/lambda
  bool depth_correction = true;    // Eq 6 in place of Eq 3, with the asset's r
  // The asset's measured silhouette factor on top (statistics coverage_factors, coverage_table.h)
  bool coverage_correction = true;
  // The share of secondary rays that sees the kept elements, for the occluder set
  // (occluders.h, occluder_level's kept_share): negative for the model's sqrt(lambda).
  double occluder_share = -1.0;
  bool contrast_correction = true; // Eq 13 with alpha below
  double alpha = 1.0;              // Eq 23 (contrast_alpha), from the renderer's k_max and b
};

// Triangles and curves ready for a renderer: kept elements, scaled and recoloured. The kept
// elements appear in priority order, triangle elements in the triangle arrays and curve
// elements in the curve arrays.
struct SimplifiedAggregate {
  std::vector<float> positions;     // 3 per vertex
  std::vector<uint32_t> indices;    // 3 per triangle
  std::vector<float> face_colors;   // 3 per triangle
  // Textured elements (Aggregate::texcoords): 2 per vertex, or empty.
  std::vector<float> texcoords;
  // Elements with texture_means: Eq 13 pulls every texel, not only the element's mean, toward
  // the group's mean. The renderer's albedo is then face_offsets + face_colors * texel
  // (per channel), with face_colors = alpha c / t (c the element's colour, t its texture_mean)
  // and face_offsets = (1 - alpha) c_mean: the element's mean albedo is Eq 13's c' and each
  // texel's deviation from c_mean shrinks by alpha, as an element's colour does. 3 per
  // triangle, or empty (then face_colors is c' itself).
  std::vector<float> face_offsets;
  size_t elements_read = 0;         // the prefix that was touched: (lambda + t) N
  size_t elements_rendered = 0;     // those with a non-zero scale (triangles and curves)
  // Curves, in the layout of curves.h, ready to hand to Embree as they are: curve_points is
  // an RTC_FORMAT_FLOAT4 vertex buffer (x, y, z, radius; the radius already scaled) and
  // curve_indices an RTC_FORMAT_UINT index buffer (first control point of each segment, into
  // curve_points) for the geometry type of curve_basis (flat or round: the renderer's choice).
  // Empty when no curve element was kept.
  CurveBasis curve_basis = CurveBasis::bezier;
  std::vector<float> curve_points;          // 4 per control point
  std::vector<uint32_t> curve_indices;      // 1 per segment
  std::vector<float> curve_segment_colors;  // 3 per segment (linear RGB, contrast-corrected)
};

// `prioritized` must be stored in priority order (see reorder()); `statistics` are those of the
// whole asset (group means, r). Only elements [0, elements_read) are accessed. Each kept element
// is enlarged so that its area is multiplied by s (the band's s(x) times Eq 6's correction):
// a triangle element about its vertex centroid, by sqrt(s) in both directions of its plane, or
// by s across its length for elements whose scaling kind is ElementScaling::width
// (element_scaling.h); a curve element by s in width, every radius times s (curves.h
// scale_curve). Colours (per triangle, per curve segment) by Eq 13 toward the element's group
// mean. Throws std::invalid_argument for lambda outside (0, 1].
SimplifiedAggregate simplify(const Aggregate& prioritized, const AggregateStatistics& statistics,
                             const SimplifySettings& settings);

// The same from a view (an Aggregate, or the prefix of a memory-mapped element file). The view
// must hold at least TransitionBand(lambda, transition).elements_read(total_elements) elements;
// throws std::invalid_argument otherwise.
SimplifiedAggregate simplify(const AggregateView& prioritized,
                             const AggregateStatistics& statistics,
                             const SimplifySettings& settings);

// The same into `out`, reusing its buffers' capacity: a renderer that keeps one
// SimplifiedAggregate per object across frames allocates (and page-faults) only when an object
// grows, which is most of the cost of a fresh output on large prefixes (bench/stochastic.md).
void simplify_into(const AggregateView& prioritized, const AggregateStatistics& statistics,
                   const SimplifySettings& settings, SimplifiedAggregate& out);

// The same with a level per element, for lambda that varies over an object (patches.h): the
// first levels.size() elements are read, and element e is scaled, faded and recoloured at its
// own levels[e] (settings.lambda and settings.alpha are ignored) at its priority position
// (e + 0.5) / total_elements. An element's level must not depend on its place in the order
// (a function of where it is, say): each element's expected area is then preserved, as Eq 3
// preserves the whole's. Elements past their own band (x >= lambda_e + t) are skipped. Throws
// std::invalid_argument if the view holds fewer elements or a lambda is outside (0, 1].
void simplify_into(const AggregateView& prioritized, const AggregateStatistics& statistics,
                   const SimplifySettings& settings, const std::vector<DetailLevel>& levels,
                   SimplifiedAggregate& out);

}  // namespace thicket::stochastic
