// Rendering priority (section 3.2): a fixed order in which elements are excluded, uncorrelated
// with position, size, normal or colour, so that removing the tail removes a random subset.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace thicket::stochastic {

// A seeded uniformly random permutation of [0, n) (Fisher-Yates). order[i] is the index of the
// element with priority i: element order[0] is the last to be excluded. The same (n, seed)
// gives the same order on every platform.
std::vector<uint32_t> random_priority_order(size_t n, uint64_t seed);

}  // namespace thicket::stochastic
