#include "stochastic/scale_block.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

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

constexpr size_t kAcross = 64;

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
bool has_avx() {
  static const bool avx = __builtin_cpu_supports("avx");
  return avx;
}

#endif

}  // namespace

void scale_triangle_elements(const AggregateView& a, size_t first, size_t count, const double* s,
                             float* out) {
#ifdef THICKET_SCALE_BLOCK_AVX
  if (has_avx()) {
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

}  // namespace thicket::stochastic
