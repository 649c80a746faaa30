#include "hybrid/io/weld.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_map>

namespace thicket::hybrid {
namespace {

struct CellHash {
  size_t operator()(const std::array<int64_t, 3>& c) const {
    uint64_t h = static_cast<uint64_t>(c[0]) * 0x9E3779B97F4A7C15ull;
    h ^= static_cast<uint64_t>(c[1]) * 0xC2B2AE3D27D4EB4Full + (h << 6) + (h >> 2);
    h ^= static_cast<uint64_t>(c[2]) * 0x165667B19E3779F9ull + (h << 6) + (h >> 2);
    return static_cast<size_t>(h);
  }
};

}  // namespace

size_t weld_vertices(TriangleSoup& soup, double relative_tolerance) {
  const size_t n = soup.vertex_count();
  if (n == 0) return 0;
  double lo[3], hi[3];
  for (int a = 0; a < 3; ++a) {
    lo[a] = std::numeric_limits<double>::infinity();
    hi[a] = -lo[a];
  }
  for (size_t v = 0; v < n; ++v) {
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min<double>(lo[a], soup.positions[3 * v + a]);
      hi[a] = std::max<double>(hi[a], soup.positions[3 * v + a]);
    }
  }
  const double diagonal = std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) +
                                    (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                                    (hi[2] - lo[2]) * (hi[2] - lo[2]));
  // The tolerance is also never finer than float resolution at the soup's magnitude.
  double magnitude = 0;
  for (int a = 0; a < 3; ++a) magnitude = std::max({magnitude, std::abs(lo[a]), std::abs(hi[a])});
  const double tolerance = std::max(relative_tolerance * diagonal, 4.0 * magnitude * 1.2e-7);
  if (!(tolerance > 0)) return 0;

  // Grid of cells one tolerance wide: two vertices within the tolerance lie in the same or
  // adjacent cells, so each vertex checks the 27 cells around it.
  std::unordered_map<std::array<int64_t, 3>, std::vector<uint32_t>, CellHash> grid;
  grid.reserve(n);
  std::vector<uint32_t> remap(n);
  std::vector<uint32_t> kept;  // representatives, in index order
  std::vector<uint32_t> placed_at;  // of each representative: the vertex whose position it takes
  kept.reserve(n);
  placed_at.reserve(n);
  const bool colored = soup.vertex_colors.size() == 3 * n;
  auto same_color = [&](size_t a, size_t b) {
    return !colored || std::equal(&soup.vertex_colors[3 * a], &soup.vertex_colors[3 * a] + 3,
                                  &soup.vertex_colors[3 * b]);
  };
  const double t2 = tolerance * tolerance;
  for (size_t v = 0; v < n; ++v) {
    const float* p = &soup.positions[3 * v];
    std::array<int64_t, 3> cell;
    for (int a = 0; a < 3; ++a) {
      cell[a] = static_cast<int64_t>(std::floor((p[a] - lo[a]) / tolerance));
    }
    uint32_t match = UINT32_MAX, near = UINT32_MAX;  // near: within the tolerance, any colour
    for (int dx = -1; dx <= 1 && match == UINT32_MAX; ++dx) {
      for (int dy = -1; dy <= 1 && match == UINT32_MAX; ++dy) {
        for (int dz = -1; dz <= 1 && match == UINT32_MAX; ++dz) {
          auto it = grid.find({cell[0] + dx, cell[1] + dy, cell[2] + dz});
          if (it == grid.end()) continue;
          for (uint32_t k : it->second) {
            const float* q = &soup.positions[3 * size_t{placed_at[k]}];
            const double d2 = (double(p[0]) - q[0]) * (double(p[0]) - q[0]) +
                              (double(p[1]) - q[1]) * (double(p[1]) - q[1]) +
                              (double(p[2]) - q[2]) * (double(p[2]) - q[2]);
            if (d2 > t2) continue;
            if (near == UINT32_MAX) near = k;
            if (same_color(v, kept[k])) {
              match = k;
              break;
            }
          }
        }
      }
    }
    if (match == UINT32_MAX) {
      match = static_cast<uint32_t>(kept.size());
      kept.push_back(static_cast<uint32_t>(v));
      // A colour seam's copy stands exactly where the vertex it is a copy of stands.
      placed_at.push_back(near == UINT32_MAX ? static_cast<uint32_t>(v) : placed_at[near]);
      grid[cell].push_back(match);
    }
    remap[v] = match;
  }
  // Compact: keep representatives that a face uses, in order.
  std::vector<uint32_t> final_index(kept.size(), UINT32_MAX);
  for (uint32_t& i : soup.indices) i = remap[i];
  std::vector<float> positions, colors;
  positions.reserve(3 * kept.size());
  for (uint32_t& i : soup.indices) {
    if (final_index[i] == UINT32_MAX) {
      final_index[i] = static_cast<uint32_t>(positions.size() / 3);
      positions.insert(positions.end(), &soup.positions[3 * size_t{placed_at[i]}],
                       &soup.positions[3 * size_t{placed_at[i]}] + 3);
      if (colored) {
        colors.insert(colors.end(), &soup.vertex_colors[3 * size_t{kept[i]}],
                      &soup.vertex_colors[3 * size_t{kept[i]}] + 3);
      }
    }
    i = final_index[i];
  }
  const size_t removed = n - positions.size() / 3;
  soup.positions = std::move(positions);
  if (colored) soup.vertex_colors = std::move(colors);
  return removed;
}

}  // namespace thicket::hybrid
