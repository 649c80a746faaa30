#include "stochastic/footprint.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace thicket::stochastic {

double footprint_size(double b, double length_ratio) {
  if (!(b >= 0.0) || !(length_ratio >= 0.0)) {
    throw std::invalid_argument("footprint_size: need b >= 0 and length_ratio >= 0 (got b=" +
                                std::to_string(b) + ", length_ratio=" +
                                std::to_string(length_ratio) + ")");
  }
  if (b >= 1.0) return 1.0;
  const double c = std::max(1.0, length_ratio);
  if (c * b >= 1.0) {
    // Longer than a pixel: b^2 c / (c b) = b, written so that c = infinity stays exact.
    return b;
  }
  return c * b * b;  // b^2 c / 1: shorter than a pixel, its count is what covers
}

}  // namespace thicket::stochastic
