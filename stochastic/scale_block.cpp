#include "stochastic/scale_block.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "stochastic/block_kernels.h"
#include "stochastic/element_scaling.h"

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define THICKET_SCALE_BLOCK_AVX 1
#endif

namespace thicket::stochastic {
namespace {

// The portable path: scale_element per element.
void scale_each(const AggregateView& a, size_t first, size_t count, const double* s, float* out) {
  const uint32_t base = a.vertex_offsets[first];
  for (size_t i = 0; i < count; ++i) {
    const size_t e = first + i;
    const uint32_t v0 = a.vertex_offsets[e], v1 = a.vertex_offsets[e + 1];
    const ElementScaling kind = a.scaling ? a.scaling[e] : ElementScaling::area;
    scale_element(&a.positions[3 * size_t{v0}], v1 - v0, s[i], kind, &out[3 * size_t{v0 - base}]);
  }
}

#ifdef THICKET_SCALE_BLOCK_AVX

// scale_element for 4 vertices and ElementScaling::area, one vertex per 4-double register
// (x, y, z and a lane that is computed and dropped). The same IEEE operations in the same order
// as scale_element, so the same bits: the centroid is ((((0 + p0) + p1) + p2) + p3) / 4 per
// axis (the division by 4 is exact, so it is a multiply by 0.25), and a vertex becomes
// float(c + sqrt(s) (p - c)), scale_element's c + along_scale kept + across (d - kept) with
// kept = +0 (no length axis for area scaling). Dropping the + 0 changes nothing: only a -0
// would change, and c is never -0 (a sum that starts at +0 is -0 only if every term and the
// start are; a non-zero sum of floats is at least 2^-149, so a quarter of it does not round
// to zero). No FMA: target "avx" does not contract a * b + c, which would round once where
// scale_element rounds twice.
__attribute__((target("avx"), always_inline)) inline void scale_quad_area(const float* in,
                                                                         double across,
                                                                         float* out) {
  // Four loads inside the element's 12 floats: x0 y0 z0 x1 | x1 y1 z1 x2 | x2 y2 z2 x3 |
  // z2 x3 y3 z3, the last moved down to x3 y3 z3 (z3).
  const __m256d p0 = _mm256_cvtps_pd(_mm_loadu_ps(in));
  const __m256d p1 = _mm256_cvtps_pd(_mm_loadu_ps(in + 3));
  const __m256d p2 = _mm256_cvtps_pd(_mm_loadu_ps(in + 6));
  const __m256d p3 =
      _mm256_cvtps_pd(_mm_permute_ps(_mm_loadu_ps(in + 8), _MM_SHUFFLE(3, 3, 2, 1)));
  const __m256d zero = _mm256_setzero_pd();
  __m256d c = _mm256_add_pd(_mm256_add_pd(_mm256_add_pd(_mm256_add_pd(zero, p0), p1), p2), p3);
  c = _mm256_mul_pd(c, _mm256_set1_pd(0.25));
  const __m256d k = _mm256_set1_pd(across);
  const __m128 o0 = _mm256_cvtpd_ps(_mm256_add_pd(c, _mm256_mul_pd(k, _mm256_sub_pd(p0, c))));
  const __m128 o1 = _mm256_cvtpd_ps(_mm256_add_pd(c, _mm256_mul_pd(k, _mm256_sub_pd(p1, c))));
  const __m128 o2 = _mm256_cvtpd_ps(_mm256_add_pd(c, _mm256_mul_pd(k, _mm256_sub_pd(p2, c))));
  const __m128 o3 = _mm256_cvtpd_ps(_mm256_add_pd(c, _mm256_mul_pd(k, _mm256_sub_pd(p3, c))));
  // Back to 12 packed floats: X0 Y0 Z0 X1 | Y1 Z1 X2 Y2 | Z2 X3 Y3 Z3.
  const __m128 w0 = _mm_blend_ps(o0, _mm_permute_ps(o1, _MM_SHUFFLE(0, 0, 0, 0)), 0x8);
  const __m128 w1 = _mm_shuffle_ps(o1, o2, _MM_SHUFFLE(1, 0, 2, 1));
  const __m128 z2x3 = _mm_shuffle_ps(o2, o3, _MM_SHUFFLE(0, 0, 2, 2));  // Z2 Z2 X3 X3
  const __m128 w2 = _mm_shuffle_ps(z2x3, o3, _MM_SHUFFLE(2, 1, 2, 0));
  _mm_storeu_ps(out, w0);
  _mm_storeu_ps(out + 4, w1);
  _mm_storeu_ps(out + 8, w2);
}

// GCC 12's AVX-512 intrinsics start from _mm512_undefined_*, which -Wmaybe-uninitialized
// reports inside the headers (GCC bug 105593, fixed in 13).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#define THICKET_AVX512 __attribute__((target("avx512f"), always_inline)) inline
// The rounding mode of MXCSR, as scalar code uses.
constexpr int kRound = _MM_FROUND_CUR_DIRECTION;

// r_v: in[3v..3v+2], in[3v], in[12+3v..14+3v], in[12+3v] in doubles, from f = in[0..15] and
// g = in[16..23].
template <int v>
THICKET_AVX512 __m512d pair_vertex(__m512 f, __m512 g) {
  constexpr int a = 3 * v, b = 12 + 3 * v;
  const __m512i idx =
      _mm512_setr_epi32(a, a + 1, a + 2, a, b, b + 1, b + 2, b, 0, 0, 0, 0, 0, 0, 0, 0);
  return _mm512_cvtps_pd(_mm512_castps512_ps256(_mm512_permutex2var_ps(f, idx, g)));
}

// float(c + k (p - c)) for the 8 floats at p.
THICKET_AVX512 __m256 pair_scaled(const float* p, __m512d c, __m512d k) {
  const __m512d d = _mm512_sub_round_pd(_mm512_cvtps_pd(_mm256_loadu_ps(p)), c, kRound);
  return _mm512_cvt_roundpd_ps(_mm512_add_round_pd(c, _mm512_mul_round_pd(k, d, kRound), kRound),
                               kRound);
}

// Two consecutive quads scaled by area, 24 floats in and out, in 8-double (AVX-512) registers
// that hold the floats in their order, so no lane is wasted and the output needs no shuffle:
// q0 = a.x0 a.y0 a.z0 a.x1 a.y1 a.z1 a.x2 a.y2, q1 = a.z2 a.x3 a.y3 a.z3 b.x0 b.y0 b.z0 b.x1,
// q2 = b.y1 ... b.z3. The centroids are summed as scale_quad_area sums them, from four
// registers r_v = (vertex v of a, its x again, vertex v of b, its x again) gathered from the
// loaded floats by permutes, and then spread into q's pattern of axes (c_a x y z x y z x y,
// c_a z x y z, c_b x y z x, c_b y z x y z x y z). Every lane then goes through the same IEEE
// operations as scale_quad_area's (c + k (p - c), in doubles, rounded to float once), so the
// same bits. The arithmetic uses the _round_ forms (in the current rounding mode, as scalar
// code), which a compiler cannot contract into FMA whatever -ffp-contract says.
//
// In two steps, so that a loop can start the next pair's centroids before this pair's output
// (the two dependency chains then overlap: 12-18 % faster on 64 leaves in L1): the centroids
// (a.x a.y a.z - b.x b.y b.z -), and the output from them, with k0 = (k_a x 8),
// k1 = (k_a x 4, k_b x 4), k2 = (k_b x 8), the pair's sqrt(s) in q's pattern.
THICKET_AVX512 __m512d pair_centroids(const float* in) {
  const __m512 f = _mm512_loadu_ps(in);
  const __m512 g = _mm512_castps256_ps512(_mm256_loadu_ps(in + 16));
  __m512d c = _mm512_add_round_pd(_mm512_setzero_pd(), pair_vertex<0>(f, g), kRound);
  c = _mm512_add_round_pd(c, pair_vertex<1>(f, g), kRound);
  c = _mm512_add_round_pd(c, pair_vertex<2>(f, g), kRound);
  c = _mm512_add_round_pd(c, pair_vertex<3>(f, g), kRound);
  return _mm512_mul_round_pd(c, _mm512_set1_pd(0.25), kRound);
}

THICKET_AVX512 void pair_output(const float* in, __m512d c, __m512d k0, __m512d k1, __m512d k2,
                                float* out) {
  const __m512d c0 = _mm512_permutexvar_pd(_mm512_setr_epi64(0, 1, 2, 0, 1, 2, 0, 1), c);
  const __m512d c1 = _mm512_permutexvar_pd(_mm512_setr_epi64(2, 0, 1, 2, 4, 5, 6, 4), c);
  const __m512d c2 = _mm512_permutexvar_pd(_mm512_setr_epi64(5, 6, 4, 5, 6, 4, 5, 6), c);
  _mm256_storeu_ps(out, pair_scaled(in, c0, k0));
  _mm256_storeu_ps(out + 8, pair_scaled(in + 8, c1, k1));
  _mm256_storeu_ps(out + 16, pair_scaled(in + 16, c2, k2));
}

// k_a = across[0], k_b = across[1].
THICKET_AVX512 void scale_quad_pair_area(const float* in, const double* across, float* out) {
  const __m512d k0 = _mm512_set1_pd(across[0]), k2 = _mm512_set1_pd(across[1]);
  pair_output(in, pair_centroids(in), k0, _mm512_mask_blend_pd(0xF0, k0, k2), k2, out);
}

// Scale registers for scale_quad_pairs: one sqrt(s) for every quad, or one per quad from s
// (s > 0: std::sqrt's bits without its errno branch).
struct OneScale {
  __m512d k;
  THICKET_AVX512 void operator()(size_t, __m512d& k0, __m512d& k1, __m512d& k2) const {
    k0 = k1 = k2 = k;
  }
};
struct ScalePerQuad {
  const double* s;
  THICKET_AVX512 void operator()(size_t pair, __m512d& k0, __m512d& k1, __m512d& k2) const {
    const __m128d roots = _mm_sqrt_pd(_mm_loadu_pd(&s[2 * pair]));
    k0 = _mm512_broadcastsd_pd(roots);
    k2 = _mm512_broadcastsd_pd(_mm_unpackhi_pd(roots, roots));
    k1 = _mm512_mask_blend_pd(0xF0, k0, k2);
  }
};

// The pairs of quads [0, 2 * pairs) at in, each one's centroids computed one pair ahead;
// k(i, k0, k1, k2) gives pair i's scale registers.
template <class Scales>
THICKET_AVX512 void scale_quad_pairs(const float* in, size_t pairs, Scales k, float* out) {
  if (pairs == 0) return;
  __m512d c = pair_centroids(in), k0, k1, k2;
  size_t i = 0;
  for (; i + 1 < pairs; ++i) {
    const __m512d next = pair_centroids(in + 24 * (i + 1));
    k(i, k0, k1, k2);
    pair_output(in + 24 * i, c, k0, k1, k2, out + 24 * i);
    c = next;
  }
  k(i, k0, k1, k2);
  pair_output(in + 24 * i, c, k0, k1, k2, out + 24 * i);
}
#undef THICKET_AVX512

constexpr size_t kAcross = 64;

// The AVX-512 block: a block of nothing but area quads by scale_quad_pairs; otherwise pairs of
// area quads by scale_quad_pair_area, a lone one by scale_quad_area, the rest by
// scale_element.
template <bool kKinds>
__attribute__((target("avx512f"))) void scale_each_avx512(const AggregateView& a, size_t first,
                                                         size_t count, const double* s,
                                                         float* out) {
  if (count == 0) return;
  const uint32_t base = a.vertex_offsets[first];
  const uint32_t* offsets = a.vertex_offsets;
  auto area_quad = [&](size_t e) {
    return offsets[e + 1] - offsets[e] == 4 && (!kKinds || a.scaling[e] == ElementScaling::area);
  };
  // Every element an area quad (the common leaf): pairs with no per-element test, and one
  // square root for a block at one scale (before the band).
  if (uniform_offsets(offsets + first, count, 4) &&
      (!kKinds || all_area(a.scaling + first, count))) {
    const float* in = &a.positions[3 * size_t{base}];
    // flat: s[i] == s[0] for every i (not for a NaN).
    const __m512d s0 = _mm512_set1_pd(s[0]);
    __mmask8 differ = 0;
    size_t j = 0;
    for (; j + 8 <= count; j += 8) {
      differ |= _mm512_cmp_pd_mask(_mm512_loadu_pd(&s[j]), s0, _CMP_NEQ_UQ);
    }
    const auto rest = static_cast<__mmask8>((1u << (count - j)) - 1);
    differ |= _mm512_mask_cmp_pd_mask(rest, _mm512_maskz_loadu_pd(rest, &s[j]), s0, _CMP_NEQ_UQ);
    const bool flat = differ == 0;
    const size_t pairs = count / 2;
    if (flat) {
      scale_quad_pairs(in, pairs, OneScale{_mm512_set1_pd(std::sqrt(s[0]))}, out);
    } else {
      scale_quad_pairs(in, pairs, ScalePerQuad{s}, out);
    }
    const size_t i = 2 * pairs;
    if (i < count) scale_quad_area(in + 12 * i, std::sqrt(s[i]), out + 12 * i);
    return;
  }
  for (size_t done = 0; done < count; done += kAcross) {
    const size_t run = std::min(kAcross, count - done);
    // sqrt(s), as in scale_each_avx: s > 0, so std::sqrt's bits without its errno branch.
    alignas(64) double across[kAcross];
    size_t i = 0;
    for (; i + 8 <= run; i += 8) {
      _mm512_store_pd(&across[i], _mm512_sqrt_round_pd(_mm512_loadu_pd(&s[done + i]), kRound));
    }
    for (; i < run; ++i) across[i] = std::sqrt(s[done + i]);
    const size_t e0 = first + done;
    for (i = 0; i < run;) {
      const size_t e = e0 + i;
      const uint32_t v0 = offsets[e];
      const float* in = &a.positions[3 * size_t{v0}];
      float* o = &out[3 * size_t{v0 - base}];
      if (area_quad(e)) {
        if (i + 1 < run && area_quad(e + 1)) {
          scale_quad_pair_area(in, &across[i], o);
          i += 2;
          continue;
        }
        scale_quad_area(in, across[i], o);
      } else {
        const ElementScaling kind = kKinds ? a.scaling[e] : ElementScaling::area;
        scale_element(in, offsets[e + 1] - v0, s[done + i], kind, o);
      }
      ++i;
    }
  }
}

template <bool kKinds>
__attribute__((target("avx"))) void scale_each_avx(const AggregateView& a, size_t first,
                                                   size_t count, const double* s, float* out) {
  const uint32_t base = a.vertex_offsets[first];
  // sqrt(s), four at a time: s > 0, so this is scale_element's std::sqrt without its errno
  // branch (one vector square root costs about what a scalar one does).
  for (size_t done = 0; done < count; done += kAcross) {
    const size_t run = std::min(kAcross, count - done);
    alignas(32) double across[kAcross];
    size_t i = 0;
    for (; i + 4 <= run; i += 4) {
      _mm256_store_pd(&across[i], _mm256_sqrt_pd(_mm256_loadu_pd(&s[done + i])));
    }
    for (; i < run; ++i) across[i] = std::sqrt(s[done + i]);
    for (i = 0; i < run; ++i) {
      const size_t e = first + done + i;
      const uint32_t v0 = a.vertex_offsets[e], v1 = a.vertex_offsets[e + 1];
      const ElementScaling kind = kKinds ? a.scaling[e] : ElementScaling::area;
      const float* in = &a.positions[3 * size_t{v0}];
      float* o = &out[3 * size_t{v0 - base}];
      if (v1 - v0 == 4 && kind == ElementScaling::area) {
        scale_quad_area(in, across[i], o);
      } else {
        scale_element(in, v1 - v0, s[done + i], kind, o);
      }
    }
  }
}
#pragma GCC diagnostic pop

bool has_avx() {
  static const bool avx = __builtin_cpu_supports("avx");
  return avx;
}
bool has_avx512() {
  static const bool avx512 = __builtin_cpu_supports("avx512f");
  return avx512;
}

#endif

}  // namespace

bool scale_path_supported(ScalePath path) {
  switch (path) {
    case ScalePath::portable:
      return true;
#ifdef THICKET_SCALE_BLOCK_AVX
    case ScalePath::avx:
      return has_avx();
    case ScalePath::avx512:
      return has_avx512();
#endif
    default:
      return false;
  }
}

void scale_triangle_elements(const AggregateView& a, size_t first, size_t count, const double* s,
                             float* out, ScalePath path) {
#ifdef THICKET_SCALE_BLOCK_AVX
  if (path == ScalePath::avx512) {
    if (a.scaling) {
      scale_each_avx512<true>(a, first, count, s, out);
    } else {
      scale_each_avx512<false>(a, first, count, s, out);
    }
    return;
  }
  if (path == ScalePath::avx) {
    if (a.scaling) {
      scale_each_avx<true>(a, first, count, s, out);
    } else {
      scale_each_avx<false>(a, first, count, s, out);
    }
    return;
  }
#endif
  scale_each(a, first, count, s, out);
}

void scale_triangle_elements(const AggregateView& a, size_t first, size_t count, const double* s,
                             float* out) {
  static const ScalePath best = scale_path_supported(ScalePath::avx512) ? ScalePath::avx512
                                : scale_path_supported(ScalePath::avx)  ? ScalePath::avx
                                                                        : ScalePath::portable;
  scale_triangle_elements(a, first, count, s, out, best);
}

}  // namespace thicket::stochastic
