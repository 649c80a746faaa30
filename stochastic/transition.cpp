#include "stochastic/transition.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#endif

namespace thicket::stochastic {

TransitionBand::TransitionBand(double lambda, double trans) : lambda_(lambda), trans_(trans) {
  if (!(lambda > 0.0 && lambda <= 1.0)) {
    throw std::invalid_argument("transition band: lambda must be in (0, 1], got " +
                                std::to_string(lambda));
  }
  if (!(trans >= 0.0 && std::isfinite(trans))) {
    throw std::invalid_argument("transition band: trans must be >= 0, got " +
                                std::to_string(trans));
  }
  // The band shrinks near the ends so it never reaches below x = 0 or past x = 1.
  t_ = std::min({trans_, lambda_, 1.0 - lambda_});
  if (lambda_ + trans_ <= 1.0) {
    s_max_ = 1.0 / lambda_;
    s_min_ = 0.0;
  } else {
    // Near lambda = 1 the band is cut at x = 1, so the tail keeps a floor sMin > 0 that rises to
    // sMax = 1 at lambda = 1; sMax is chosen so that the area under s(x) stays 1.
    s_max_ = 1.0 / (lambda_ + t_ - t_ * t_ / trans_);
    s_min_ = s_max_ * (1.0 - t_ / trans_);
  }
}

double TransitionBand::scale_at(double x) const {
  double s_lerp;
  if (x < lambda_ - t_) {
    s_lerp = 1.0;
  } else if (x < lambda_ + t_) {
    s_lerp = (lambda_ + t_ - x) / (2.0 * t_);
  } else {
    return 0.0;  // past the band: excluded, never read
  }
  return s_min_ + (s_max_ - s_min_) * s_lerp;
}

namespace {

// The band's arithmetic for elements first + i, i < run: scale_at term by term, so the same
// bits.
struct BandTerms {
  double low, high, width, s_min, range, n;
};

void band_scales(const BandTerms& b, double first, int32_t run, double* o) {
  for (int32_t i = 0; i < run; ++i) {
    const double x = (first + static_cast<double>(i) + 0.5) / b.n;
    const double ramp = (b.high - x) / b.width;  // unused (and maybe 0 / 0) outside the band
    const double s_lerp = x < b.low ? 1.0 : ramp;
    o[i] = x < b.high ? b.s_min + b.range * s_lerp : 0.0;
  }
}

#if defined(__x86_64__) && defined(__GNUC__)
// Eight lanes at a time, the same operations lane by lane (the _round_ forms in the current
// rounding mode, which no compiler contracts into FMA); the comparisons are the scalar ones,
// false for NaN.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"  // GCC 12's headers (bug 105593)
__attribute__((target("avx512f"))) void band_scales_avx512(const BandTerms& b, double first,
                                                           int32_t run, double* o) {
  constexpr int kRound = _MM_FROUND_CUR_DIRECTION;
  const __m512d low = _mm512_set1_pd(b.low), high = _mm512_set1_pd(b.high),
                width = _mm512_set1_pd(b.width), s_min = _mm512_set1_pd(b.s_min),
                range = _mm512_set1_pd(b.range), n = _mm512_set1_pd(b.n), f = _mm512_set1_pd(first),
                half = _mm512_set1_pd(0.5), one = _mm512_set1_pd(1.0);
  const __m256i step = _mm256_set1_epi32(8);
  __m256i index = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  int32_t i = 0;
  for (; i + 8 <= run; i += 8, index = _mm256_add_epi32(index, step)) {
    const __m512d x = _mm512_div_round_pd(
        _mm512_add_round_pd(_mm512_add_round_pd(f, _mm512_cvtepi32_pd(index), kRound), half,
                            kRound),
        n, kRound);
    const __m512d ramp = _mm512_div_round_pd(_mm512_sub_round_pd(high, x, kRound), width, kRound);
    const __m512d s_lerp = _mm512_mask_blend_pd(_mm512_cmp_pd_mask(x, low, _CMP_LT_OQ), ramp, one);
    const __m512d s =
        _mm512_add_round_pd(s_min, _mm512_mul_round_pd(range, s_lerp, kRound), kRound);
    _mm512_storeu_pd(o + i, _mm512_maskz_mov_pd(_mm512_cmp_pd_mask(x, high, _CMP_LT_OQ), s));
  }
  band_scales(b, first + static_cast<double>(i), run - i, o + i);
}
#pragma GCC diagnostic pop

bool has_avx512() {
  static const bool avx512 = __builtin_cpu_supports("avx512f");
  return avx512;
}
#endif

}  // namespace

void TransitionBand::scales(size_t first, size_t count, size_t n, double* out) const {
  if (count == 0) return;
  const BandTerms b{lambda_ - t_, lambda_ + t_,    2.0 * t_,
                    s_min_,       s_max_ - s_min_, static_cast<double>(n)};
  // x grows with i (a correctly rounded division by n is monotone): the last element before
  // the band puts the whole range there.
  if (position(first + count - 1, n) < b.low) {
    const double flat = s_min_ + b.range * 1.0;
    for (size_t i = 0; i < count; ++i) out[i] = flat;
    return;
  }
  // (first + i) + 0.5 in doubles is exact (integers below 2^52 and their halves are), and i
  // as a 32-bit integer converts in vector registers.
  constexpr size_t kRun = size_t{1} << 30;
  for (size_t done = 0; done < count; done += kRun) {
    const double first_d = static_cast<double>(first + done);
    const auto run = static_cast<int32_t>(std::min(kRun, count - done));
#if defined(__x86_64__) && defined(__GNUC__)
    if (has_avx512()) {
      band_scales_avx512(b, first_d, run, out + done);
      continue;
    }
#endif
    band_scales(b, first_d, run, out + done);
  }
}

size_t TransitionBand::elements_read(size_t n) const {
  if (n == 0) return 0;
  // x_i = (i + 0.5)/n < lambda + t  <=>  i < (lambda + t) n - 0.5.
  const double bound = (lambda_ + t_) * static_cast<double>(n) - 0.5;
  const double count = std::ceil(bound);
  return std::clamp<size_t>(count <= 0.0 ? 0 : static_cast<size_t>(count), 1, n);
}

}  // namespace thicket::stochastic
