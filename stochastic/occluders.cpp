#include "stochastic/occluders.h"

#include <algorithm>
#include <cmath>

#include "stochastic/transition.h"

namespace thicket::stochastic {
namespace {

// Where the band of lambda ends: lambda + t(lambda), t = min(T, lambda, 1 - lambda) with
// T = min(transition, 1/2) (TransitionBand). Increasing in lambda: 2 lambda up to T, then
// lambda + T, then 1 past 1 - T.
double band_end(double lambda, double T) { return lambda + std::min({T, lambda, 1.0 - lambda}); }

// The largest lambda whose band ends by y (y <= 1/2): band_end's inverse on [0, 1/2].
double lambda_ending_at(double y, double T) { return y <= 2.0 * T ? y / 2.0 : y - T; }

}  // namespace

OccluderLevel occluder_level(double lambda, double transition) {
  const TransitionBand kept(lambda, transition);  // validates both
  const double T = std::min(transition, 0.5);
  const double start = lambda_ending_at(0.5, T);  // the largest lambda with band_end <= 1/2
  // The share of secondary rays that keeps the kept set's own correlation (see the header).
  const double independent = 1.0 - std::sqrt(lambda);
  if (band_end(lambda, T) <= 0.5) return {independent, lambda};
  OccluderLevel level;
  level.weight =
      independent * std::clamp(1.0 - (lambda - start) / kOccluderBlendWidth, 0.0, 1.0);
  level.lambda = lambda_ending_at(1.0 - band_end(lambda, T), T);
  // Below 1e-12 the share is rounding of a ramp that ends at 0 (no secondary ray would see it).
  if (!(level.lambda > 0.0) || !(level.weight > 1e-12)) return {};
  return level;
}

size_t occluder_elements_read_up_to(size_t n, double max_lambda, double transition) {
  const OccluderLevel level = occluder_level(max_lambda, transition);
  if (!(level.weight > 0.0)) return 0;
  // An element's occluder lambda is its own lambda up to `start` and below `start` past it.
  const double T = std::min(transition, 0.5);
  const double bound = std::min(max_lambda, lambda_ending_at(0.5, T));
  const size_t kept = TransitionBand(max_lambda, transition).elements_read(n);
  return std::min(TransitionBand(bound, transition).elements_read(n), n - kept);
}

size_t occluder_elements_read(size_t n, double lambda, double transition) {
  const OccluderLevel level = occluder_level(lambda, transition);
  if (!(level.weight > 0.0)) return 0;
  const size_t kept = TransitionBand(lambda, transition).elements_read(n);
  return std::min(TransitionBand(level.lambda, transition).elements_read(n), n - kept);
}

}  // namespace thicket::stochastic
