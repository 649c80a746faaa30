#include "stochastic/blur.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "stochastic/detail_level.h"

namespace thicket::stochastic {

double relative_blur(const BlurAmounts& b) {
  if (!(b.motion >= 0.0) || !(b.defocus >= 0.0)) {
    throw std::invalid_argument("blur: motion and defocus must be >= 0 pixels (got " +
                                std::to_string(b.motion) + ", " + std::to_string(b.defocus) +
                                ")");
  }
  if (!(b.element > 0.0)) {
    throw std::invalid_argument("blur: the element size on screen must be > 0 pixels, got " +
                                std::to_string(b.element));
  }
  // hypot does not overflow for blurs near the largest double.
  return std::hypot(b.motion, b.defocus) / b.element;
}

double lambda_blur(const BlurAmounts& blur, double h_blur) {
  return lambda_blur(relative_blur(blur), h_blur);
}

double circle_of_confusion(double aperture, double f, double focus, double depth,
                           double pixels_per_unit) {
  if (!(f > 0.0 && focus > f && depth > 0.0 && aperture >= 0.0 && pixels_per_unit > 0.0) ||
      !std::isfinite(focus) || !std::isfinite(depth)) {
    throw std::invalid_argument("circle_of_confusion: need 0 < focal length < focus distance, "
                                "depth > 0, aperture >= 0, pixels per unit > 0");
  }
  return aperture * (f / (focus - f)) * (std::abs(depth - focus) / depth) * pixels_per_unit;
}

}  // namespace thicket::stochastic
