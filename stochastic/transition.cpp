#include "stochastic/transition.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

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

void TransitionBand::scales(size_t first, size_t count, size_t n, double* out) const {
  if (count == 0) return;
  // scale_at's arithmetic term by term, so the same bits.
  const double low = lambda_ - t_, high = lambda_ + t_, width = 2.0 * t_;
  const double range = s_max_ - s_min_;
  // x grows with i (a correctly rounded division by n is monotone): the last element before
  // the band puts the whole range there.
  if (position(first + count - 1, n) < low) {
    const double flat = s_min_ + range * 1.0;
    for (size_t i = 0; i < count; ++i) out[i] = flat;
    return;
  }
  // (first + i) + 0.5 in doubles is exact (integers below 2^52 and their halves are), and i
  // as a 32-bit integer converts in vector registers.
  const double n_d = static_cast<double>(n);
  constexpr size_t kRun = size_t{1} << 30;
  for (size_t done = 0; done < count; done += kRun) {
    const double first_d = static_cast<double>(first + done);
    const auto run = static_cast<int32_t>(std::min(kRun, count - done));
    double* o = out + done;
    for (int32_t i = 0; i < run; ++i) {
      const double x = (first_d + static_cast<double>(i) + 0.5) / n_d;
      const double ramp = (high - x) / width;  // unused (and maybe 0 / 0) outside the band
      const double s_lerp = x < low ? 1.0 : ramp;
      o[i] = x < high ? s_min_ + range * s_lerp : 0.0;
    }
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
