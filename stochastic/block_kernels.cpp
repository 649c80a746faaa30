#include "stochastic/block_kernels.h"

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define THICKET_BLOCK_KERNELS_AVX512 1
#endif

namespace thicket::stochastic {
namespace {

static_assert(sizeof(Color) == 3 * sizeof(float), "colours are read as packed floats");

void pull_quad_colors_scalar(const Color* colors, const uint32_t* groups,
                             const AggregateStatistics& st, const float* alpha, size_t count,
                             float* out) {
  for (size_t i = 0; i < count; ++i) {
    const Color c = correct_contrast(colors[i], st.groups[groups[i]].mean, alpha[i]);
    for (int k = 0; k < 3; ++k) out[6 * i + k] = out[6 * i + 3 + k] = c[k];
  }
}

#ifdef THICKET_BLOCK_KERNELS_AVX512

bool has_avx512() {
  static const bool avx512 = __builtin_cpu_supports("avx512f");
  return avx512;
}

// GCC 12's AVX-512 intrinsics start from _mm512_undefined_*, which -Wmaybe-uninitialized
// reports inside the headers (GCC bug 105593, fixed in 13).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

__attribute__((target("avx512f"))) bool uniform_offsets_avx512(const uint32_t* offsets,
                                                               size_t count, uint32_t step) {
  const __m512i base = _mm512_set1_epi32(static_cast<int>(offsets[0]));
  const __m512i iota = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
  const __m512i stride = _mm512_set1_epi32(static_cast<int>(16 * step));
  __m512i want = _mm512_add_epi32(base, _mm512_mullo_epi32(iota, _mm512_set1_epi32(step)));
  const size_t n = count + 1;
  __mmask16 wrong = 0;
  size_t j = 0;
  for (; j + 16 <= n; j += 16, want = _mm512_add_epi32(want, stride)) {
    wrong |= _mm512_cmpneq_epi32_mask(_mm512_loadu_si512(offsets + j), want);
  }
  const auto rest = static_cast<__mmask16>((1u << (n - j)) - 1);
  wrong |= _mm512_mask_cmpneq_epi32_mask(rest, _mm512_maskz_loadu_epi32(rest, offsets + j), want);
  return wrong == 0;
}

__attribute__((target("avx512f"))) bool all_positive_avx512(const double* s, size_t count) {
  const __m512d zero = _mm512_setzero_pd();
  __mmask8 positive = 0xFF;
  size_t i = 0;
  for (; i + 8 <= count; i += 8) {
    positive &= _mm512_cmp_pd_mask(_mm512_loadu_pd(s + i), zero, _CMP_GT_OQ);
  }
  const auto rest = static_cast<__mmask8>((1u << (count - i)) - 1);
  const __mmask8 tail =
      _mm512_mask_cmp_pd_mask(rest, _mm512_maskz_loadu_pd(rest, s + i), zero, _CMP_GT_OQ);
  return positive == 0xFF && tail == rest;
}

__attribute__((target("avx512f"))) void shift_indices_avx512(const uint32_t* in, size_t n,
                                                             uint32_t shift, uint32_t* out) {
  const __m512i s = _mm512_set1_epi32(static_cast<int>(shift));
  size_t j = 0;
  for (; j + 16 <= n; j += 16) {
    _mm512_storeu_si512(out + j, _mm512_add_epi32(_mm512_loadu_si512(in + j), s));
  }
  const auto rest = static_cast<__mmask16>((1u << (n - j)) - 1);  // masked: no access past n
  _mm512_mask_storeu_epi32(out + j, rest,
                           _mm512_add_epi32(_mm512_maskz_loadu_epi32(rest, in + j), s));
}

// Eight elements at a time: their 24 colour floats in two registers, and the 48 output floats
// (r g b r g b per element) as three registers of 16 lanes, lane L of the eight elements'
// output being component L % 3 of element L / 6. Each lane gathers its colour, its group's
// mean (from the table: index 3 g + k) and its alpha by permutes, then computes
// m + alpha (c - m) in floats: correct_contrast's operations, so its bits.
__attribute__((target("avx512f"))) void pull_quad_colors_avx512(
    const Color* colors, const uint32_t* groups, const AggregateStatistics& st,
    const GroupMeans& means, const float* alpha, size_t count, float* out) {
  const __m512 table0 = _mm512_load_ps(means.rgb), table1 = _mm512_load_ps(means.rgb + 16);
  __m512i element[3], component[3], colour[3];
  for (int j = 0; j < 3; ++j) {
    alignas(64) int32_t e[16], k[16], c[16];
    for (int l = 0; l < 16; ++l) {
      const int lane = 16 * j + l;
      e[l] = lane / 6, k[l] = lane % 3, c[l] = 3 * (lane / 6) + lane % 3;
    }
    element[j] = _mm512_load_si512(e);
    component[j] = _mm512_load_si512(k);
    colour[j] = _mm512_load_si512(c);
  }
  const float* in = reinterpret_cast<const float*>(colors);  // Color: 3 floats, no padding
  size_t i = 0;
  for (; i + 8 <= count; i += 8) {
    const __m512 c0 = _mm512_loadu_ps(in + 3 * i);
    const __m512 c1 = _mm512_castps256_ps512(_mm256_loadu_ps(in + 3 * i + 16));
    const __m512i g =
        _mm512_castsi256_si512(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(groups + i)));
    const __m512 a = _mm512_castps256_ps512(_mm256_loadu_ps(alpha + i));
    for (int j = 0; j < 3; ++j) {
      const __m512 c = _mm512_permutex2var_ps(c0, colour[j], c1);
      const __m512i gj = _mm512_permutexvar_epi32(element[j], g);
      const __m512i index =
          _mm512_add_epi32(_mm512_add_epi32(gj, _mm512_slli_epi32(gj, 1)), component[j]);
      const __m512 m = _mm512_permutex2var_ps(table0, index, table1);
      const __m512 aj = _mm512_permutexvar_ps(element[j], a);
      const __m512 pulled = _mm512_add_round_ps(
          m,
          _mm512_mul_round_ps(aj, _mm512_sub_round_ps(c, m, _MM_FROUND_CUR_DIRECTION),
                              _MM_FROUND_CUR_DIRECTION),
          _MM_FROUND_CUR_DIRECTION);
      _mm512_storeu_ps(out + 6 * i + 16 * j, pulled);
    }
  }
  pull_quad_colors_scalar(colors + i, groups + i, st, alpha + i, count - i, out + 6 * i);
}

#pragma GCC diagnostic pop

#endif

}  // namespace

bool uniform_offsets(const uint32_t* offsets, size_t count, uint32_t step) {
#ifdef THICKET_BLOCK_KERNELS_AVX512
  if (has_avx512()) return uniform_offsets_avx512(offsets, count, step);
#endif
  bool uniform = true;  // offsets[j] - offsets[0] wraps as the offsets do (uint32_t)
  for (size_t j = 0; j <= count; ++j) {
    uniform &= offsets[j] - offsets[0] == static_cast<uint32_t>(j * step);
  }
  return uniform;
}

bool all_positive(const double* s, size_t count) {
#ifdef THICKET_BLOCK_KERNELS_AVX512
  if (has_avx512()) return all_positive_avx512(s, count);
#endif
  bool positive = true;
  for (size_t i = 0; i < count; ++i) positive &= s[i] > 0.0;
  return positive;
}

bool all_area(const ElementScaling* kinds, size_t count) {
  bool area = true;
  for (size_t i = 0; i < count; ++i) area &= kinds[i] == ElementScaling::area;
  return area;
}

void shift_indices(const uint32_t* in, size_t n, uint32_t shift, uint32_t* out) {
#ifdef THICKET_BLOCK_KERNELS_AVX512
  if (has_avx512()) {
    shift_indices_avx512(in, n, shift, out);
    return;
  }
#endif
  for (size_t j = 0; j < n; ++j) out[j] = in[j] + shift;
}

GroupMeans group_means(const AggregateStatistics& st) {
  GroupMeans m;
  m.fits = st.groups.size() <= 10;
  for (size_t g = 0; g < st.groups.size() && g < 10; ++g) {
    for (int k = 0; k < 3; ++k) m.rgb[3 * g + k] = st.groups[g].mean[k];
  }
  return m;
}

void pull_quad_colors(const Color* colors, const uint32_t* groups, const AggregateStatistics& st,
                      const GroupMeans& means, const float* alpha, size_t count, float* out) {
#ifdef THICKET_BLOCK_KERNELS_AVX512
  if (means.fits && has_avx512()) {
    pull_quad_colors_avx512(colors, groups, st, means, alpha, count, out);
    return;
  }
#endif
  pull_quad_colors_scalar(colors, groups, st, alpha, count, out);
}

}  // namespace thicket::stochastic
