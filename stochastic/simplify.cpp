#include "stochastic/simplify.h"

#include <sys/mman.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include "stochastic/area.h"
#include "stochastic/coverage_table.h"
#include "stochastic/occluders.h"
#include "stochastic/transition.h"

namespace thicket::stochastic {
namespace {

// Fresh memory is the dominant cost of a large output: on the development VM (paravirtualised
// page tables) the first touch of a 4 KB page costs about 12 us, 0.3 GB/s, against 10 GB/s for
// 2 MB transparent huge pages and 20 GB/s for memory already faulted in (BM_FirstTouch in
// bench/stochastic.md); a 1e8-leaf landscape frame writes 3 GB of outputs. THP is in madvise
// mode on Debian's kernels, so a large buffer asks for it, on the 2 MB-aligned part of the new
// allocation, before anything touches it (the vector is empty: reserve() copies nothing).
constexpr size_t kHugePage = size_t{2} << 20;
constexpr size_t kHugeAdviceBytes = kHugePage;  // smaller outputs keep 4 KB pages

void advise_huge_pages(void* data, size_t bytes) {
#ifdef MADV_HUGEPAGE
  if (bytes < kHugeAdviceBytes) return;
  const uintptr_t begin = (reinterpret_cast<uintptr_t>(data) + kHugePage - 1) & ~(kHugePage - 1);
  const uintptr_t end = (reinterpret_cast<uintptr_t>(data) + bytes) & ~(kHugePage - 1);
  // Advice only: refused (no THP in this kernel) the buffer keeps 4 KB pages.
  if (end > begin) ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#else
  (void)data, (void)bytes;
#endif
}

// Makes room for `n` elements in `v`, whose contents are about to be overwritten: a buffer
// that must grow is freed first (nothing is copied) and the new one advised as above.
template <class T>
void make_room(std::vector<T>& v, size_t n) {
  if (v.capacity() >= n) return;
  std::vector<T>().swap(v);
  v.reserve(n);
  advise_huge_pages(v.data(), v.capacity() * sizeof(T));
}

}  // namespace

SimplifiedAggregate simplify(const Aggregate& a, const AggregateStatistics& st,
                             const SimplifySettings& settings) {
  return simplify(view_of(a), st, settings);
}

SimplifiedAggregate simplify(const AggregateView& a, const AggregateStatistics& st,
                             const SimplifySettings& settings) {
  SimplifiedAggregate out;
  simplify_into(a, st, settings, out);
  return out;
}

namespace {

// The area factor that multiplies the band's s(x) (which contains Eq 3's 1/lambda): Eq 6
// replaces 1/lambda by multiplying with s_hat = lambda * s_Eq6 (Eq 7), and the asset's measured
// silhouette factor (coverage_table.h) multiplies that, one for the aggregate or one per group;
// without area correction the 1/lambda is divided out again, leaving the band's fade alone.
struct AreaFactor {
  double common = 1.0;
  std::vector<double> by_group;  // empty: `common` for every element
  double of(const AggregateView& a, size_t e) const {
    return by_group.empty() ? common : by_group[a.groups[e]];
  }
};

AreaFactor area_factor(const SimplifySettings& settings, double lambda,
                       const AggregateStatistics& st) {
  if (!settings.area_correction) return {lambda, {}};
  const double eq6 = settings.depth_correction ? depth_correction(lambda, st.r) : 1.0;
  if (!settings.coverage_correction) return {eq6, {}};
  AreaFactor f{eq6 * coverage_factor(st.coverage_factors, lambda), {}};
  if (!st.group_coverage_factors.empty()) {
    f.by_group.resize(st.groups.size());
    for (size_t g = 0; g < st.groups.size(); ++g) {
      f.by_group[g] = eq6 * group_coverage_factor(st, g, lambda);
    }
  }
  return f;
}

void check_groups(const AggregateView& a, const AggregateStatistics& st) {
  if (st.groups.size() < a.group_count) {
    throw std::invalid_argument("simplify: statistics have " + std::to_string(st.groups.size()) +
                                " groups, the aggregate " + std::to_string(a.group_count));
  }
}

// Writes the kept elements of [begin, end): element e enlarged so its area is multiplied by
// level.first and recoloured by Eq 13 at alpha level.second, where level = level_of(e). One loop
// for the object-wide and the per-element levels and the occluders, so all scale and recolour
// exactly alike. elements_read is end - begin. Without `colors` (occluders, which no ray
// shades) Eq 13 is skipped and the colour arrays are left empty.
template <class LevelOf>
void write_range(const AggregateView& a, const AggregateStatistics& st, size_t begin, size_t end,
                 LevelOf level_of, SimplifiedAggregate& out, bool colors = true) {
  out.elements_rendered = 0;
  out.elements_read = end - begin;
  if (end > a.available || begin < a.first) {
    throw std::invalid_argument("simplify: the level needs elements " + std::to_string(begin) +
                                "-" + std::to_string(end) + ", the view holds " +
                                std::to_string(a.first) + "-" + std::to_string(a.available));
  }
  out.curve_basis = a.curve_basis;
  if (end == begin) {
    out.positions.clear();
    out.indices.clear();
    out.face_colors.clear();
    out.texcoords.clear();
    out.face_offsets.clear();
    out.curve_points.clear();
    out.curve_indices.clear();
    out.curve_segment_colors.clear();
    return;
  }
  // The range's own sizes: a view of one patch (patches.h) has offsets into the whole
  // aggregate's arrays, which need not start at 0.
  const size_t vertices = a.vertex_offsets[end] - a.vertex_offsets[begin];
  const size_t triangles = a.triangle_offsets[end] - a.triangle_offsets[begin];
  const bool curves = a.has_curves();
  const size_t points = curves ? a.curve_point_offsets[end] - a.curve_point_offsets[begin] : 0;
  const size_t segments =
      curves ? a.curve_segment_offsets[end] - a.curve_segment_offsets[begin] : 0;
  // At most the range is kept, so the output is sized once and written in place (no
  // per-element reallocation). One spare float: renderers that load vertices 16 bytes at a
  // time (Embree) can then share the buffer.
  make_room(out.positions, 3 * vertices + 1);
  make_room(out.indices, 3 * triangles);
  const size_t colored_triangles = colors ? triangles : 0, colored_segments = colors ? segments : 0;
  make_room(out.face_colors, 3 * colored_triangles);
  make_room(out.curve_points, 4 * points);
  make_room(out.curve_indices, segments);
  make_room(out.curve_segment_colors, 3 * colored_segments);
  const bool textured = a.texcoords != nullptr;
  const bool pulled = colors && a.texture_means != nullptr;
  make_room(out.texcoords, textured ? 2 * vertices : 0);
  make_room(out.face_offsets, pulled ? 3 * triangles : 0);
  out.positions.resize(3 * vertices);
  out.indices.resize(3 * triangles);
  out.face_colors.resize(3 * colored_triangles);
  out.texcoords.resize(textured ? 2 * vertices : 0);
  out.face_offsets.resize(pulled ? 3 * triangles : 0);
  out.curve_points.resize(4 * points);
  out.curve_indices.resize(segments);
  out.curve_segment_colors.resize(3 * colored_segments);

  size_t vertex_cursor = 0, triangle_cursor = 0, point_cursor = 0, segment_cursor = 0;
  for (size_t e = begin; e < end; ++e) {
    const auto [s, alpha] = level_of(e);
    // Zero past the element's band, or if the factor underflows: the element vanishes.
    if (!(s > 0.0)) continue;
    ++out.elements_rendered;
    if (curves && a.curve_point_offsets[e + 1] > a.curve_point_offsets[e]) {
      // A curve: one-dimensional, its radii times s (a curve element has no triangles).
      const uint32_t p0 = a.curve_point_offsets[e], p1 = a.curve_point_offsets[e + 1];
      scale_curve(&a.curve_points[4 * size_t{p0}], p1 - p0, s, &out.curve_points[4 * point_cursor]);
      const Color color =
          colors ? correct_contrast(a.colors[e], st.groups[a.groups[e]].mean, alpha) : Color{};
      const uint32_t shift = static_cast<uint32_t>(point_cursor) - p0;
      for (size_t g = a.curve_segment_offsets[e]; g < a.curve_segment_offsets[e + 1]; ++g) {
        out.curve_indices[segment_cursor] = a.curve_indices[g] + shift;
        if (colors) {
          for (int k = 0; k < 3; ++k) out.curve_segment_colors[3 * segment_cursor + k] = color[k];
        }
        ++segment_cursor;
      }
      point_cursor += p1 - p0;
      continue;
    }
    const uint32_t v0 = a.vertex_offsets[e], v1 = a.vertex_offsets[e + 1];
    const ElementScaling kind = a.scaling ? a.scaling[e] : ElementScaling::area;
    scale_element(&a.positions[3 * size_t{v0}], v1 - v0, s, kind,
                  &out.positions[3 * vertex_cursor]);
    if (textured) {
      std::copy(&a.texcoords[2 * size_t{v0}], &a.texcoords[2 * size_t{v1}],
                &out.texcoords[2 * vertex_cursor]);
    }
    Color color =
        colors ? correct_contrast(a.colors[e], st.groups[a.groups[e]].mean, alpha) : Color{};
    Color offset{0, 0, 0};
    if (pulled) {  // albedo = offset + color * texel (SimplifiedAggregate::face_offsets)
      const Color& mean = st.groups[a.groups[e]].mean;
      const Color& t = a.texture_means[e];
      const float al = static_cast<float>(alpha);
      for (int k = 0; k < 3; ++k) {
        offset[k] = (1.f - al) * mean[k];
        color[k] = t[k] > 0.f ? al * a.colors[e][k] / t[k] : 0.f;
      }
    }
    const uint32_t shift = static_cast<uint32_t>(vertex_cursor) - v0;
    for (size_t t = a.triangle_offsets[e]; t < a.triangle_offsets[e + 1]; ++t) {
      for (int k = 0; k < 3; ++k) {
        out.indices[3 * triangle_cursor + k] = a.indices[3 * t + k] + shift;
        if (colors) out.face_colors[3 * triangle_cursor + k] = color[k];
        if (pulled) out.face_offsets[3 * triangle_cursor + k] = offset[k];
      }
      ++triangle_cursor;
    }
    vertex_cursor += v1 - v0;
  }
  out.positions.resize(3 * vertex_cursor);
  out.indices.resize(3 * triangle_cursor);
  out.face_colors.resize(colors ? 3 * triangle_cursor : 0);
  out.texcoords.resize(textured ? 2 * vertex_cursor : 0);
  out.face_offsets.resize(pulled ? 3 * triangle_cursor : 0);
  out.curve_points.resize(4 * point_cursor);
  out.curve_indices.resize(segment_cursor);
  out.curve_segment_colors.resize(colors ? 3 * segment_cursor : 0);
}

}  // namespace

void simplify_into(const AggregateView& a, const AggregateStatistics& st,
                   const SimplifySettings& settings, SimplifiedAggregate& out) {
  const TransitionBand band(settings.lambda, settings.transition);  // validates lambda
  check_groups(a, st);
  const size_t n = a.total_elements;
  // Every element read has x < lambda + t, where s(x) > 0.
  const AreaFactor factor = area_factor(settings, settings.lambda, st);
  const double alpha = settings.contrast_correction ? settings.alpha : 1.0;
  write_range(
      a, st, 0, band.elements_read(n),
      [&](size_t e) {
        return std::pair{factor.of(a, e) * band.scale_at(TransitionBand::position(e, n)), alpha};
      },
      out);
}

void simplify_into(const AggregateView& a, const AggregateStatistics& st,
                   const SimplifySettings& settings, const std::vector<DetailLevel>& levels,
                   SimplifiedAggregate& out) {
  check_groups(a, st);
  const size_t n = a.total_elements;
  // Most elements of a patch share its own level (the blend reaches only its border zone): the
  // band and Eq 6's factor are rebuilt only when lambda changes.
  std::optional<TransitionBand> band;
  AreaFactor factor;
  write_range(
      a, st, 0, levels.size(),
      [&](size_t e) {
        const DetailLevel& l = levels[e];
        if (!band || band->lambda() != l.lambda) {
          band.emplace(l.lambda, settings.transition);  // validates lambda
          factor = area_factor(settings, l.lambda, st);
        }
        const double s = factor.of(a, e) * band->scale_at(TransitionBand::position(e, n));
        return std::pair{s, settings.contrast_correction ? l.alpha : 1.0};
      },
      out);
}

void simplify_occluders_into(const AggregateView& a, const AggregateStatistics& st,
                             const SimplifySettings& settings, SimplifiedAggregate& out) {
  check_groups(a, st);
  const size_t n = a.total_elements;
  const OccluderLevel level =
      occluder_level(settings.lambda, settings.transition, 0.0, settings.occluder_share);
  const size_t read =
      occluder_elements_read(n, settings.lambda, settings.transition, settings.occluder_share);
  if (read == 0) {
    write_range(
        a, st, a.first, a.first,
        [](size_t) {
          return std::pair{0.0, 1.0};
        },
        out, false);
    return;
  }
  const TransitionBand band(level.lambda, settings.transition);
  const AreaFactor factor = area_factor(settings, level.lambda, st);
  // Element e sits at x = position(e) in the kept order and at 1 - x in the occluders' order
  // (the order read from its far end). No colours: no ray shades an occluder.
  write_range(
      a, st, n - read, n,
      [&](size_t e) {
        return std::pair{factor.of(a, e) * band.scale_at(TransitionBand::position(n - 1 - e, n)),
                         1.0};
      },
      out, false);
}

void simplify_occluders_into(const AggregateView& a, const AggregateStatistics& st,
                             const SimplifySettings& settings,
                             const std::vector<DetailLevel>& far_levels, double room_lambda,
                             SimplifiedAggregate& out) {
  check_groups(a, st);
  const size_t n = a.total_elements;
  if (far_levels.size() > n) {
    throw std::invalid_argument("simplify_occluders_into: more levels than elements");
  }
  const size_t first = n - far_levels.size();
  // Most elements share their patch's level: the occluder level, its band and Eq 6's factor
  // are rebuilt only when lambda changes.
  double lambda = -1;
  AreaFactor factor;
  std::optional<TransitionBand> band;
  write_range(
      a, st, first, n,
      [&](size_t e) {
        const DetailLevel& l = far_levels[e - first];
        if (l.lambda != lambda) {
          lambda = l.lambda;
          const OccluderLevel level =
              occluder_level(l.lambda, settings.transition, room_lambda);  // validates
          band.reset();
          if (level.weight > 0.0) {
            band.emplace(level.lambda, settings.transition);
            factor = area_factor(settings, level.lambda, st);
          }
        }
        if (!band) return std::pair{0.0, 1.0};
        return std::pair{factor.of(a, e) * band->scale_at(TransitionBand::position(n - 1 - e, n)),
                         1.0};
      },
      out, false);
}

}  // namespace thicket::stochastic
