#include "stochastic/simplify.h"

#include <sys/mman.h>

#ifdef __SSE2__
#include <emmintrin.h>
#endif

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include "stochastic/area.h"
#include "stochastic/block_kernels.h"
#include "stochastic/coverage_table.h"
#include "stochastic/occluders.h"
#include "stochastic/scale_block.h"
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

// Where the next kept element's arrays go in the output, and how many have been written.
struct Cursor {
  size_t vertex = 0, triangle = 0, point = 0, segment = 0, rendered = 0;
};

// Elements are written in blocks whose levels are computed first, into arrays on the stack:
// a block of kept triangle (or curve) elements is then written array by array, each a
// straight pass (the positions by scale_triangle_elements, the indices one shift for the
// whole block, the colours), and only a block that drops an element or mixes triangles and
// curves goes element by element.
// 64 elements: two to four times faster than 256 or 1024 on the development machine at 1e6
// elements (bench/stochastic.md), where every block's arrays stay in L1.
constexpr size_t kBlock = 64;

// Eq 13 for element e at alpha (a float, as correct_contrast rounds it), and with texture
// means (kPulled) the multiplier and offset of SimplifiedAggregate::face_offsets.
template <bool kPulled>
void element_color(const AggregateView& a, const AggregateStatistics& st, size_t e, float alpha,
                   Color& color, Color& offset) {
  const Color& mean = st.groups[a.groups[e]].mean;
  color = correct_contrast(a.colors[e], mean, alpha);
  if (kPulled) {  // albedo = offset + color * texel (SimplifiedAggregate::face_offsets)
    const Color& t = a.texture_means[e];
    for (int k = 0; k < 3; ++k) {
      offset[k] = (1.f - alpha) * mean[k];
      color[k] = t[k] > 0.f ? alpha * a.colors[e][k] / t[k] : 0.f;
    }
  }
}

#ifdef __SSE2__
// x, y, z and 0, without reading past z.
inline __m128 load3(const float* p) {
  return _mm_movelh_ps(_mm_castpd_ps(_mm_load_sd(reinterpret_cast<const double*>(p))),
                       _mm_load_ss(p + 2));
}
#endif

// Eq 13 for an element of two triangles (a quad), written to both: 6 floats. correct_contrast's
// operations lane by lane, so the same bits.
inline void quad_color(const Color& c, const Color& mean, float alpha, float* out) {
#ifdef __SSE2__
  const __m128 m = load3(mean.data());
  const __m128 pulled =
      _mm_add_ps(m, _mm_mul_ps(_mm_set1_ps(alpha), _mm_sub_ps(load3(c.data()), m)));
  _mm_storeu_ps(out, _mm_shuffle_ps(pulled, pulled, _MM_SHUFFLE(0, 2, 1, 0)));  // r g b r
  _mm_storel_pi(reinterpret_cast<__m64*>(out + 4),
                _mm_shuffle_ps(pulled, pulled, _MM_SHUFFLE(0, 0, 2, 1)));  // g b
#else
  const Color color = correct_contrast(c, mean, alpha);
  out[0] = out[3] = color[0];
  out[1] = out[4] = color[1];
  out[2] = out[5] = color[2];
#endif
}

// One element with a positive scale s, of either kind: the general case.
template <bool kColors, bool kPulled>
void write_element(const AggregateView& a, const AggregateStatistics& st, size_t e, double s,
                   float alpha, Cursor& c, SimplifiedAggregate& out) {
  ++c.rendered;
  if (a.has_curves() && a.curve_point_offsets[e + 1] > a.curve_point_offsets[e]) {
    // A curve: one-dimensional, its radii times s (a curve element has no triangles).
    const uint32_t p0 = a.curve_point_offsets[e], p1 = a.curve_point_offsets[e + 1];
    scale_curve(&a.curve_points[4 * size_t{p0}], p1 - p0, s, &out.curve_points[4 * c.point]);
    Color color{}, unused{};
    if (kColors) element_color<false>(a, st, e, alpha, color, unused);
    const uint32_t shift = static_cast<uint32_t>(c.point) - p0;
    for (size_t g = a.curve_segment_offsets[e]; g < a.curve_segment_offsets[e + 1]; ++g) {
      out.curve_indices[c.segment] = a.curve_indices[g] + shift;
      if (kColors) {
        for (int k = 0; k < 3; ++k) out.curve_segment_colors[3 * c.segment + k] = color[k];
      }
      ++c.segment;
    }
    c.point += p1 - p0;
    return;
  }
  const uint32_t v0 = a.vertex_offsets[e], v1 = a.vertex_offsets[e + 1];
  const ElementScaling kind = a.scaling ? a.scaling[e] : ElementScaling::area;
  scale_element(&a.positions[3 * size_t{v0}], v1 - v0, s, kind, &out.positions[3 * c.vertex]);
  if (a.texcoords) {
    std::copy(&a.texcoords[2 * size_t{v0}], &a.texcoords[2 * size_t{v1}],
              &out.texcoords[2 * c.vertex]);
  }
  Color color{}, offset{};
  if (kColors) element_color<kPulled>(a, st, e, alpha, color, offset);
  const uint32_t shift = static_cast<uint32_t>(c.vertex) - v0;
  for (size_t t = a.triangle_offsets[e]; t < a.triangle_offsets[e + 1]; ++t) {
    for (int k = 0; k < 3; ++k) {
      out.indices[3 * c.triangle + k] = a.indices[3 * t + k] + shift;
      if (kColors) out.face_colors[3 * c.triangle + k] = color[k];
      if (kPulled) out.face_offsets[3 * c.triangle + k] = offset[k];
    }
    ++c.triangle;
  }
  c.vertex += v1 - v0;
}

// Elements [first, first + count), every one kept and none a curve.
template <bool kColors, bool kPulled>
void write_kept_triangles(const AggregateView& a, const AggregateStatistics& st,
                          const GroupMeans& means, size_t first, size_t count, const double* s,
                          const float* alpha, Cursor& c, SimplifiedAggregate& out) {
  const size_t last = first + count;
  const uint32_t v_begin = a.vertex_offsets[first], v_end = a.vertex_offsets[last];
  const uint32_t t_begin = a.triangle_offsets[first], t_end = a.triangle_offsets[last];
  scale_triangle_elements(a, first, count, s, &out.positions[3 * c.vertex]);
  if (a.texcoords) {
    std::copy(&a.texcoords[2 * size_t{v_begin}], &a.texcoords[2 * size_t{v_end}],
              &out.texcoords[2 * c.vertex]);
  }
  // Nothing dropped: every index moves by the same shift.
  const uint32_t shift = static_cast<uint32_t>(c.vertex) - v_begin;
  shift_indices(&a.indices[3 * size_t{t_begin}], 3 * size_t{t_end - t_begin}, shift,
                &out.indices[3 * c.triangle]);
  if (kColors) {
    float* colors = &out.face_colors[3 * c.triangle];
    float* offsets = kPulled ? &out.face_offsets[3 * c.triangle] : nullptr;
    // Two triangles each (the common leaf): one pass for the block.
    if (!kPulled && uniform_offsets(&a.triangle_offsets[first], count, 2)) {
      pull_quad_colors(&a.colors[first], &a.groups[first], st, means, alpha, count, colors);
      c.vertex += v_end - v_begin;
      c.triangle += t_end - t_begin;
      c.rendered += count;
      return;
    }
    for (size_t i = 0; i < count; ++i) {
      const size_t e = first + i;
      const uint32_t t0 = a.triangle_offsets[e] - t_begin, t1 = a.triangle_offsets[e + 1] - t_begin;
      if (!kPulled && t1 - t0 == 2) {
        quad_color(a.colors[e], st.groups[a.groups[e]].mean, alpha[i], &colors[3 * size_t{t0}]);
        continue;
      }
      Color color, offset;
      element_color<kPulled>(a, st, e, alpha[i], color, offset);
      for (uint32_t t = t0; t < t1; ++t) {
        for (int k = 0; k < 3; ++k) colors[3 * size_t{t} + k] = color[k];
        if (kPulled) {
          for (int k = 0; k < 3; ++k) offsets[3 * size_t{t} + k] = offset[k];
        }
      }
    }
  }
  c.vertex += v_end - v_begin;
  c.triangle += t_end - t_begin;
  c.rendered += count;
}

// Elements [first, first + count), every one kept and none with triangles.
template <bool kColors>
void write_kept_curves(const AggregateView& a, const AggregateStatistics& st, size_t first,
                       size_t count, const double* s, const float* alpha, Cursor& c,
                       SimplifiedAggregate& out) {
  const size_t last = first + count;
  const uint32_t p_begin = a.curve_point_offsets[first], p_end = a.curve_point_offsets[last];
  const uint32_t g_begin = a.curve_segment_offsets[first], g_end = a.curve_segment_offsets[last];
  float* points = &out.curve_points[4 * c.point];
  for (size_t i = 0; i < count; ++i) {
    const uint32_t p0 = a.curve_point_offsets[first + i], p1 = a.curve_point_offsets[first + i + 1];
    scale_curve(&a.curve_points[4 * size_t{p0}], p1 - p0, s[i], &points[4 * size_t{p0 - p_begin}]);
  }
  const uint32_t shift = static_cast<uint32_t>(c.point) - p_begin;
  const uint32_t* in_indices = &a.curve_indices[g_begin];
  uint32_t* out_indices = &out.curve_indices[c.segment];
  for (size_t j = 0; j < size_t{g_end - g_begin}; ++j) out_indices[j] = in_indices[j] + shift;
  if (kColors) {
    float* colors = &out.curve_segment_colors[3 * c.segment];
    for (size_t i = 0; i < count; ++i) {
      const size_t e = first + i;
      Color color, unused;
      element_color<false>(a, st, e, alpha[i], color, unused);
      for (uint32_t g = a.curve_segment_offsets[e] - g_begin;
           g < a.curve_segment_offsets[e + 1] - g_begin; ++g) {
        for (int k = 0; k < 3; ++k) colors[3 * size_t{g} + k] = color[k];
      }
    }
  }
  c.point += p_end - p_begin;
  c.segment += g_end - g_begin;
  c.rendered += count;
}

template <bool kColors, bool kPulled, class FillLevels>
void write_blocks(const AggregateView& a, const AggregateStatistics& st, size_t begin, size_t end,
                  FillLevels& fill, Cursor& c, SimplifiedAggregate& out) {
  const GroupMeans means = kColors ? group_means(st) : GroupMeans{};
  double s[kBlock];
  float alpha[kBlock];
  for (size_t first = begin; first < end; first += kBlock) {
    const size_t count = std::min(kBlock, end - first), last = first + count;
    fill(first, count, s, alpha);
    // s is zero past the element's band, or if the factor underflows: the element is dropped.
    const bool kept = all_positive(s, count);
    const bool curves =
        a.has_curves() && a.curve_point_offsets[last] > a.curve_point_offsets[first];
    const bool triangles = a.vertex_offsets[last] > a.vertex_offsets[first] ||
                           a.triangle_offsets[last] > a.triangle_offsets[first];
    if (kept && !curves) {
      write_kept_triangles<kColors, kPulled>(a, st, means, first, count, s, alpha, c, out);
    } else if (kept && !triangles) {
      write_kept_curves<kColors>(a, st, first, count, s, alpha, c, out);
    } else {
      for (size_t i = 0; i < count; ++i) {
        if (s[i] > 0.0) write_element<kColors, kPulled>(a, st, first + i, s[i], alpha[i], c, out);
      }
    }
  }
}

// Writes the kept elements of [begin, end): element e enlarged so its area is multiplied by
// s_e and recoloured by Eq 13 at alpha_e, where fill(first, count, s, alpha) writes s and alpha
// of elements [first, first + count) (count at most kBlock). One loop for the object-wide and
// the per-element levels and the occluders, so all scale and recolour exactly alike.
// elements_read is end - begin. Without `colors` (occluders, which no ray shades) Eq 13 is
// skipped and the colour arrays are left empty.
template <class FillLevels>
void write_range(const AggregateView& a, const AggregateStatistics& st, size_t begin, size_t end,
                 FillLevels fill, SimplifiedAggregate& out, bool colors = true) {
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

  Cursor c;
  if (pulled) {
    write_blocks<true, true>(a, st, begin, end, fill, c, out);
  } else if (colors) {
    write_blocks<true, false>(a, st, begin, end, fill, c, out);
  } else {
    write_blocks<false, false>(a, st, begin, end, fill, c, out);
  }
  out.elements_rendered = c.rendered;
  out.positions.resize(3 * c.vertex);
  out.indices.resize(3 * c.triangle);
  out.face_colors.resize(colors ? 3 * c.triangle : 0);
  out.texcoords.resize(textured ? 2 * c.vertex : 0);
  out.face_offsets.resize(pulled ? 3 * c.triangle : 0);
  out.curve_points.resize(4 * c.point);
  out.curve_indices.resize(c.segment);
  out.curve_segment_colors.resize(colors ? 3 * c.segment : 0);
}

// A fill for write_range from level_of(e), a (scale, alpha) pair per element.
template <class LevelOf>
auto each_element(LevelOf level_of) {
  return [level_of](size_t first, size_t count, double* s, float* alpha) mutable {
    for (size_t i = 0; i < count; ++i) {
      const auto [scale, a] = level_of(first + i);
      s[i] = scale;
      alpha[i] = static_cast<float>(a);
    }
  };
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
  const auto alpha_f = static_cast<float>(alpha);
  write_range(
      a, st, 0, band.elements_read(n),
      [&](size_t first, size_t count, double* s, float* alphas) {
        band.scales(first, count, n, s);
        if (factor.by_group.empty()) {
          for (size_t i = 0; i < count; ++i) s[i] *= factor.common, alphas[i] = alpha_f;
        } else {  // one silhouette factor per group
          for (size_t i = 0; i < count; ++i) s[i] *= factor.of(a, first + i), alphas[i] = alpha_f;
        }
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
  write_range(a, st, 0, levels.size(), each_element([&](size_t e) {
                const DetailLevel& l = levels[e];
                if (!band || band->lambda() != l.lambda) {
                  band.emplace(l.lambda, settings.transition);  // validates lambda
                  factor = area_factor(settings, l.lambda, st);
                }
                const double s = factor.of(a, e) * band->scale_at(TransitionBand::position(e, n));
                return std::pair{s, settings.contrast_correction ? l.alpha : 1.0};
              }),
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
    write_range(a, st, a.first, a.first, each_element([](size_t) {
                  return std::pair{0.0, 1.0};
                }),
                out, false);
    return;
  }
  const TransitionBand band(level.lambda, settings.transition);
  const AreaFactor factor = area_factor(settings, level.lambda, st);
  // Element e sits at x = position(e) in the kept order and at 1 - x in the occluders' order
  // (the order read from its far end). No colours: no ray shades an occluder.
  write_range(a, st, n - read, n, each_element([&](size_t e) {
                return std::pair{
                    factor.of(a, e) * band.scale_at(TransitionBand::position(n - 1 - e, n)), 1.0};
              }),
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
  write_range(a, st, first, n, each_element([&](size_t e) {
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
                return std::pair{
                    factor.of(a, e) * band->scale_at(TransitionBand::position(n - 1 - e, n)), 1.0};
              }),
              out, false);
}

}  // namespace thicket::stochastic
