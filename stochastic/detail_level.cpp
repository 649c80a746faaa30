#include "stochastic/detail_level.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace thicket::stochastic {

double lambda_size(double b, double h) {
  if (!(h > 0.0 && h <= 0.5)) {
    throw std::invalid_argument("lambda_size: h must be in (0, 1/2], got " + std::to_string(h));
  }
  if (!(b >= 0.0)) {
    throw std::invalid_argument("lambda_size: b must be >= 0, got " + std::to_string(b));
  }
  if (b >= 1.0) return 1.0;
  if (b == 0.0) return 0.0;
  // Eq 2 in log form: log_h(1/2) = ln(1/2) / ln(h) is in (0, 1] for h in (0, 1/2].
  const double exponent = std::log(0.5) / std::log(h);
  return std::exp(std::log(b) * exponent);
}

double lambda_blur(double blur_relative, double h_blur) {
  if (!(blur_relative >= 0.0)) {
    throw std::invalid_argument("lambda_blur: blur must be >= 0, got " +
                                std::to_string(blur_relative));
  }
  if (blur_relative <= 1.0) return lambda_size(1.0, h_blur);  // validates h_blur too
  return lambda_size(1.0 / blur_relative, h_blur);
}

double combined_lambda(double lambda_size_value, double lambda_blur_value, double element_count) {
  if (!(lambda_size_value >= 0.0 && lambda_size_value <= 1.0) ||
      !(lambda_blur_value >= 0.0 && lambda_blur_value <= 1.0) || !(element_count >= 0.0)) {
    throw std::invalid_argument("combined_lambda: lambda_size and lambda_blur must be in [0, 1] "
                                "and the element count >= 0 (got " +
                                std::to_string(lambda_size_value) + ", " +
                                std::to_string(lambda_blur_value) + ", " +
                                std::to_string(element_count) + ")");
  }
  const double lambda = lambda_size_value * lambda_blur_value;  // Eq 1
  if (element_count < 1.0) return 1.0;
  return std::clamp(lambda, 1.0 / element_count, 1.0);
}

}  // namespace thicket::stochastic
