#include "stochastic/occluders.h"

#include <algorithm>
#include <cmath>

#include "stochastic/coverage_table.h"
#include "stochastic/transition.h"

namespace thicket::stochastic {
namespace {

// Where the band of lambda ends: lambda + t(lambda), t = min(T, lambda, 1 - lambda) with
// T = min(transition, 1/2) (TransitionBand). Increasing in lambda: 2 lambda up to T, then
// lambda + T, then 1 past 1 - T.
double band_end(double lambda, double T) { return lambda + std::min({T, lambda, 1.0 - lambda}); }

// The largest lambda whose band ends by y in [0, 1]: band_end's inverse.
double lambda_ending_at(double y, double T) {
  if (!(y > 0.0)) return 0.0;
  return y <= 2.0 * T ? y / 2.0 : std::min(y - T, 1.0);
}

// The largest occluder lambda whose band fits in what the kept band of room_lambda leaves.
double room(double room_lambda, double T) {
  return lambda_ending_at(1.0 - band_end(room_lambda, T), T);
}

// The largest lambda (1 - sqrt(lambda)) for any lambda <= max_lambda: it peaks at 4/9.
double largest_wanted(double max_lambda) {
  const double x = std::min(max_lambda, 4.0 / 9.0);
  return x * (1.0 - std::sqrt(x));
}

}  // namespace

OccluderLevel occluder_level(double lambda, double transition, double room_lambda,
                             double kept_share) {
  const TransitionBand kept(lambda, transition);  // validates both
  if (room_lambda < lambda) room_lambda = lambda;
  const double T = std::min(transition, 0.5);
  // The share of secondary rays that keeps the kept set's own correlation is sqrt(lambda) (see
  // the header); the rest see occluders, as many in proportion as the rays that use them, and
  // fewer (with a smaller share) where the far end has no room for them.
  OccluderLevel level;
  const double share = kept_share < 0 ? std::sqrt(lambda) : std::min(kept_share, 1.0);
  level.weight = std::min(1.0 - share, room(room_lambda, T) / lambda);
  level.lambda = lambda * level.weight;
  if (!(level.weight > 0.0) || !(level.lambda > 0.0)) return {};
  return level;
}

size_t occluder_elements_read_up_to(size_t n, double max_lambda, double transition) {
  const OccluderLevel level = occluder_level(max_lambda, transition);
  if (!(level.weight > 0.0)) return 0;
  // Every element kept at most at max_lambda, its room that of max_lambda, has an occluder
  // lambda of at most this.
  const double T = std::min(transition, 0.5);
  const double bound = std::min(largest_wanted(max_lambda), room(max_lambda, T));
  const size_t kept = TransitionBand(max_lambda, transition).elements_read(n);
  return std::min(TransitionBand(bound, transition).elements_read(n), n - kept);
}

size_t occluder_elements_read(size_t n, double lambda, double transition, double kept_share) {
  const OccluderLevel level = occluder_level(lambda, transition, 0.0, kept_share);
  if (!(level.weight > 0.0)) return 0;
  const size_t kept = TransitionBand(lambda, transition).elements_read(n);
  return std::min(TransitionBand(level.lambda, transition).elements_read(n), n - kept);
}

double calibrated_share(const std::vector<float>& kept_shares, double lambda) {
  if (kept_shares.empty()) return std::sqrt(std::min(std::max(lambda, 0.0), 1.0));
  // The same levels and interpolation as the coverage table's factors, which are 1 at lambda 1.
  return coverage_factor(kept_shares, lambda);
}

}  // namespace thicket::stochastic
