// Smooth animation (section 3.5): elements fade out by shrinking over a band around
// x = lambda instead of disappearing at once, so a change of lambda never pops.
// The paper's appendix is garbled; this is the reconstruction in paper/FORMULAS.md.
#pragma once

#include <cstddef>

namespace thicket::stochastic {

class TransitionBand {
 public:
  // lambda in (0, 1]; trans >= 0 the band's half-width (the paper uses 0.1).
  // Throws std::invalid_argument otherwise.
  TransitionBand(double lambda, double trans);

  // Area scale of the element at priority position x in [0, 1): sMax for x < lambda - t, falling
  // linearly to sMin at lambda + t, 0 past it. It contains Eq 3's 1/lambda, and its integral
  // over [0, 1] is 1 for every lambda (total area preserved).
  double scale_at(double x) const;

  // scale_at(position(first + i, n)) for i in [0, count), into out: the same values, without
  // a branch per element, and without a division where the whole range is before the band.
  void scales(size_t first, size_t count, size_t n, double* out) const;

  // Position in priority order of element i of n: x = (i + 0.5) / n.
  static double position(size_t i, size_t n) {
    return (static_cast<double>(i) + 0.5) / static_cast<double>(n);
  }

  // How many of n elements are read: those with x < lambda + t, which is every element with a
  // non-zero scale. At least one when n > 0.
  size_t elements_read(size_t n) const;

  double lambda() const { return lambda_; }
  double half_width() const { return t_; }  // t = min(trans, lambda, 1 - lambda)
  double s_max() const { return s_max_; }
  double s_min() const { return s_min_; }

 private:
  double lambda_, trans_, t_, s_max_, s_min_;
};

}  // namespace thicket::stochastic
