#include "stochastic/priority_order.h"

#include <numeric>
#include <stdexcept>
#include <utility>

#include "stochastic/random.h"

namespace thicket::stochastic {

std::vector<uint32_t> random_priority_order(size_t n, uint64_t seed) {
  if (n > UINT32_MAX) throw std::invalid_argument("random_priority_order: more than 2^32 elements");
  std::vector<uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  Random random(seed);
  for (size_t i = n; i > 1; --i) {
    std::swap(order[i - 1], order[random.below(i)]);
  }
  return order;
}

}  // namespace thicket::stochastic
