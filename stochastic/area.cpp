#include "stochastic/area.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace thicket::stochastic {
namespace {
void check_lambda(double lambda) {
  if (!(lambda > 0.0 && lambda <= 1.0)) {
    throw std::invalid_argument("area scale: lambda must be in (0, 1], got " +
                                std::to_string(lambda));
  }
}
}  // namespace

double area_scale_eq3(double lambda) {
  check_lambda(lambda);
  return 1.0 / lambda;  // Eq 3
}

double area_scale_eq6(double lambda, double r) {
  check_lambda(lambda);
  if (!(r >= 0.0 && r <= 1.0)) {
    throw std::invalid_argument("area scale: r must be in [0, 1], got " + std::to_string(r));
  }
  if (r == 0.0) return 1.0 / lambda;  // the limit of Eq 6 is Eq 3
  if (r == 1.0) return 1.0;           // one element already covers everything
  // Eq 6 in stable form: (1-r)^(1/lambda) = exp(log1p(-r)/lambda); 1 - exp(y) = -expm1(y).
  return -std::expm1(std::log1p(-r) / lambda) / r;
}

double depth_correction(double lambda, double r) {
  // Eq 7: s_hat = lambda * s, <= 1 exactly; the product can round to 1 + 1 ulp for r -> 0.
  return std::min(1.0, lambda * area_scale_eq6(lambda, r));
}

}  // namespace thicket::stochastic
