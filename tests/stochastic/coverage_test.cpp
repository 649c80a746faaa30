// Eq 4 = Eq 5 on real geometry, not just as formulas: squares dropped uniformly at random on a
// unit torus (so no boundary), the visible fraction measured by point sampling, for the whole
// asset and for a simplified one whose elements are enlarged by Eq 6 or by Eq 3.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "stochastic/area.h"
#include "stochastic/random.h"
#include "stochastic/statistics.h"

namespace thicket::stochastic {
namespace {

constexpr int kGrid = 128;  // sample points per side

// Mean covered fraction over `trials` of `count` squares of area `area` on the unit torus.
// Each trial's grid fraction is an unbiased estimate of its covered area (the placement is
// uniform, so every sample point is covered with the same probability as any other point).
double mean_coverage(int count, double area, int trials, uint64_t seed, double* standard_error) {
  Random random(seed);
  std::vector<unsigned char> covered(kGrid * kGrid);
  const double side = std::sqrt(area);
  double sum = 0, sum2 = 0;
  for (int trial = 0; trial < trials; ++trial) {
    std::fill(covered.begin(), covered.end(), 0);
    for (int e = 0; e < count; ++e) {
      const double x0 = random.uniform(), y0 = random.uniform();
      // Sample points are cell centres (i + 0.5)/kGrid; the square covers [x0, x0 + side).
      const int i0 = static_cast<int>(std::ceil(x0 * kGrid - 0.5));
      const int i1 = static_cast<int>(std::ceil((x0 + side) * kGrid - 0.5));
      const int j0 = static_cast<int>(std::ceil(y0 * kGrid - 0.5));
      const int j1 = static_cast<int>(std::ceil((y0 + side) * kGrid - 0.5));
      for (int j = j0; j < j1; ++j) {
        for (int i = i0; i < i1; ++i) covered[(j % kGrid) * kGrid + (i % kGrid)] = 1;
      }
    }
    double fraction = 0;
    for (unsigned char c : covered) fraction += c;
    fraction /= kGrid * kGrid;
    sum += fraction, sum2 += fraction * fraction;
  }
  const double mean = sum / trials;
  *standard_error = std::sqrt((sum2 / trials - mean * mean) / trials);
  return mean;
}

TEST(Coverage, Eq6KeepsTheVisibleFractionEq3DoesNot) {
  // N = 1000 elements of area a = 1e-3 on a unit visible area: r = 1e-3, depth complexity 1,
  // Eq 4 coverage 1 - (1 - r)^N = 0.632. Keep lambda = 0.02 (20 elements).
  const int n = 1000, trials = 8000;
  const double r = 1e-3, lambda = 0.02;
  const int kept = static_cast<int>(lambda * n);
  const double eq4 = -std::expm1(n * std::log1p(-r));
  double se_full, se_eq6, se_eq3;
  const double full = mean_coverage(n, r, trials / 8, 1, &se_full);
  const double eq6 = mean_coverage(kept, r * area_scale_eq6(lambda, r), trials, 2, &se_eq6);
  const double eq3 = mean_coverage(kept, r * area_scale_eq3(lambda), trials, 3, &se_eq3);
  // Each within 4 standard errors of Eq 4 (a false failure about once in 15,000 runs; the
  // seeds are fixed, so the test is deterministic anyway).
  EXPECT_NEAR(full, eq4, 4 * se_full + 1e-4) << "the unsimplified asset follows Eq 4";
  EXPECT_NEAR(eq6, eq4, 4 * se_eq6) << "Eq 6 keeps the expected coverage";
  // Eq 3 (s = 1/lambda) over-covers by 1 - 0.95^20 - 0.632 = 0.0094, about 8 standard errors
  // here: it must be measurably too large, as Figure 8 says.
  EXPECT_GT(eq3 - eq4, 4 * se_eq3) << "eq3=" << eq3 << " eq4=" << eq4 << " se=" << se_eq3;
  EXPECT_NEAR(eq3, -std::expm1(kept * std::log1p(-r / lambda)), 4 * se_eq3);
}

// A k x k tiling of unit squares in the plane z = 0, `layers` times over at z = 0, 1, ...
Aggregate tiling(int k, int layers) {
  Aggregate a;
  a.group_count = 1;
  for (int l = 0; l < layers; ++l) {
    for (int j = 0; j < k; ++j) {
      for (int i = 0; i < k; ++i) {
        const uint32_t b = static_cast<uint32_t>(a.positions.size() / 3);
        const float x = static_cast<float>(i), y = static_cast<float>(j), z = static_cast<float>(l);
        a.positions.insert(a.positions.end(), {x, y, z, x + 1, y, z, x + 1, y + 1, z, x, y + 1, z});
        a.indices.insert(a.indices.end(), {b, b + 1, b + 2, b, b + 2, b + 3});
        a.vertex_offsets.push_back(b + 4);
        a.triangle_offsets.push_back(static_cast<uint32_t>(a.indices.size() / 3));
        a.colors.push_back({1, 1, 1});
        a.groups.push_back(0);
      }
    }
  }
  return a;
}

TEST(Coverage, CoverageREstimatesDOverN) {
  // One layer of 10 x 10 unit squares seen along z: D = 1, N = 100, r = 0.01 exactly (the
  // squares tile the box, and half-open edges count every sample once). Three layers: D = 3,
  // N = 300, still r = 0.01. Seen along x, every square is edge-on: nothing covered, 0.
  EXPECT_DOUBLE_EQ(coverage_r(tiling(10, 1), 2, 200), 0.01);
  EXPECT_NEAR(coverage_r(tiling(10, 3), 2, 200), 0.01, 1e-15);
  EXPECT_EQ(coverage_r(tiling(10, 1), 0, 200), 0.0);
  // Half of the tiling: squares with i < 5 only; V halves with a, r stays 1/N = 1/50.
  Aggregate half;
  half.group_count = 1;
  const Aggregate full = tiling(10, 1);
  std::vector<uint32_t> keep;
  for (uint32_t e = 0; e < 100; ++e) {
    if (e % 10 < 5) keep.push_back(e);
  }
  for (uint32_t e : keep) {
    const uint32_t b = static_cast<uint32_t>(half.positions.size() / 3);
    half.positions.insert(half.positions.end(), full.positions.begin() + 12 * e,
                          full.positions.begin() + 12 * e + 12);
    half.indices.insert(half.indices.end(), {b, b + 1, b + 2, b, b + 2, b + 3});
    half.vertex_offsets.push_back(b + 4);
    half.triangle_offsets.push_back(static_cast<uint32_t>(half.indices.size() / 3));
    half.colors.push_back({1, 1, 1});
    half.groups.push_back(0);
  }
  EXPECT_DOUBLE_EQ(coverage_r(half, 2, 200), 1.0 / 50);
  EXPECT_THROW(coverage_r(half, 3, 200), std::invalid_argument);
}

}  // namespace
}  // namespace thicket::stochastic
