// Rendering priority (section 3.2): a fixed order in which elements are excluded, uncorrelated
// with position, size, normal or colour, so that removing the tail removes a random subset.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "stochastic/aggregate.h"

namespace thicket::stochastic {

// A seeded uniformly random permutation of [0, n) (Fisher-Yates). order[i] is the index of the
// element with priority i: element order[0] is the last to be excluded. The same (n, seed)
// gives the same order on every platform.
std::vector<uint32_t> random_priority_order(size_t n, uint64_t seed);

// What makes two elements similar for the stratified order, each in [0, 1]: position (3),
// normal (2) and colour (1). Elements close in all six should be far apart in the order.
using StratificationFeatures = std::array<float, 6>;

// The features of an aggregate's elements: vertex centroid (a curve's: the mean of its control
// points) relative to the aggregate's bounds; the first triangle's normal (a curve's: the unit
// direction from its first to its last control point) folded onto the hemisphere n_y >= 0
// (elements are two-sided), its x and z mapped to [0, 1]; Rec. 709 luminance relative to the
// aggregate's range.
std::vector<StratificationFeatures> stratification_features(const Aggregate& aggregate);

// Stratified order (section 3.2: "stratified or Poisson-disk ordering keeps similar elements
// apart in the order"). Elements are sorted along a Morton (Z-order) curve through position,
// then normal and colour within the finest position cells (an element is most like those next
// to it), so neighbours in the sorted list are similar; the list is then bisected
// recursively and the two halves of every range interleaved, the half that goes first chosen
// by the seed (a randomly flipped bit-reversal). Any prefix of length m therefore takes one
// element from every run of about N/m consecutive similar elements: exactly one from each
// aligned run of N/m when N and m are powers of two. Deterministic for (features, seed).
std::vector<uint32_t> stratified_priority_order(
    const std::vector<StratificationFeatures>& features, uint64_t seed);

// stratified_priority_order(stratification_features(aggregate), seed).
std::vector<uint32_t> stratified_priority_order(const Aggregate& aggregate, uint64_t seed);

}  // namespace thicket::stochastic
