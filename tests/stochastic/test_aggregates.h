// Small hand-made aggregates for the stochastic tests and benchmarks.
#pragma once

#include <cstddef>
#include <cstdint>
#include <utility>

#include "stochastic/aggregate.h"
#include "stochastic/random.h"

namespace thicket::stochastic::testing {

// n square leaves of side `side` (two triangles each, in z = const planes) with centres
// uniform in [0, extent]^3, alternating two groups (yellow-ish 0, green-ish 1), each leaf with
// its own shade in [0.8, 1.2] of its group's colour.
inline Aggregate make_square_leaves(size_t n, uint64_t seed, float extent = 100.0f,
                                    float side = 1.0f) {
  Aggregate a;
  a.group_count = 2;
  a.positions.reserve(12 * n);
  a.indices.reserve(6 * n);
  a.vertex_offsets.reserve(n + 1);
  a.triangle_offsets.reserve(n + 1);
  a.colors.reserve(n);
  a.groups.reserve(n);
  Random random(seed);
  const float h = 0.5f * side;
  for (size_t e = 0; e < n; ++e) {
    const float cx = static_cast<float>(random.uniform(0, extent));
    const float cy = static_cast<float>(random.uniform(0, extent));
    const float cz = static_cast<float>(random.uniform(0, extent));
    const uint32_t base = static_cast<uint32_t>(a.positions.size() / 3);
    for (auto [dx, dy] : {std::pair{-h, -h}, {h, -h}, {h, h}, {-h, h}}) {
      a.positions.insert(a.positions.end(), {cx + dx, cy + dy, cz});
    }
    a.indices.insert(a.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
    a.vertex_offsets.push_back(base + 4);
    a.triangle_offsets.push_back(static_cast<uint32_t>(a.indices.size() / 3));
    const float shade = static_cast<float>(random.uniform(0.8, 1.2));
    a.groups.push_back(static_cast<uint32_t>(e % 2));
    a.colors.push_back(e % 2 ? Color{0.2f * shade, 0.6f * shade, 0.1f * shade}
                             : Color{0.9f * shade, 0.8f * shade, 0.2f * shade});
  }
  return a;
}

}  // namespace thicket::stochastic::testing
