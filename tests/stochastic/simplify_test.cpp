#include "stochastic/simplify.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "stochastic/priority_order.h"
#include "stochastic/random.h"
#include "stochastic/statistics.h"
#include "stochastic/transition.h"
#include "test_aggregates.h"

namespace thicket::stochastic {
namespace {

// n unit-area square leaves (two triangles each) scattered in a cube, alternating two groups.
Aggregate make_leaves(size_t n, uint64_t seed) {
  Aggregate a;
  a.group_count = 2;
  Random random(seed);
  for (size_t e = 0; e < n; ++e) {
    const float cx = static_cast<float>(random.uniform(0, 100));
    const float cy = static_cast<float>(random.uniform(0, 100));
    const float cz = static_cast<float>(random.uniform(0, 100));
    const uint32_t base = static_cast<uint32_t>(a.positions.size() / 3);
    for (auto [dx, dy] : {std::pair{-0.5f, -0.5f}, {0.5f, -0.5f}, {0.5f, 0.5f}, {-0.5f, 0.5f}}) {
      a.positions.insert(a.positions.end(), {cx + dx, cy + dy, cz});
    }
    a.indices.insert(a.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
    a.vertex_offsets.push_back(base + 4);
    a.triangle_offsets.push_back(static_cast<uint32_t>(a.indices.size() / 3));
    const float shade = static_cast<float>(random.uniform(0.8, 1.2));
    a.groups.push_back(e % 2);
    a.colors.push_back(e % 2 ? Color{0.2f * shade, 0.6f * shade, 0.1f * shade}
                             : Color{0.9f * shade, 0.8f * shade, 0.2f * shade});
  }
  return a;
}

double total_area(const SimplifiedAggregate& s) {
  return testing::total_area_in_z_planes(s.positions, s.indices);
}

TEST(PriorityOrder, IsASeededPermutation) {
  const auto a = random_priority_order(10000, 1), b = random_priority_order(10000, 1);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, random_priority_order(10000, 2));
  EXPECT_EQ(std::set<uint32_t>(a.begin(), a.end()).size(), 10000u);
  // Uncorrelated with the original index: the first 10 % of the order draw from everywhere, so
  // their mean index is near n/2 (standard error n/sqrt(12*1000) = 0.9 % of n; allow 5 %).
  double mean = 0;
  for (size_t i = 0; i < 1000; ++i) mean += a[i];
  EXPECT_NEAR(mean / 1000, 5000, 500);
}

TEST(Simplify, TotalAreaPreservedForEveryLambda) {
  const Aggregate leaves = reorder(make_leaves(20000, 3), random_priority_order(20000, 9));
  const AggregateStatistics st = compute_statistics(leaves);
  SimplifySettings settings;
  settings.depth_correction = false;  // Eq 3 with the band: area exactly preserved
  for (double lambda : {1.0 / 20000, 0.001, 0.01, 0.1, 0.3, 0.5, 0.9, 0.97, 1.0}) {
    settings.lambda = lambda;
    const SimplifiedAggregate out = simplify(leaves, st, settings);
    // The midpoint sum over the band's ramp equals the integral exactly for a linear ramp, up to
    // the two kinks falling between samples: an error of at most 1/(lambda N) relative, plus
    // float rounding of the scaled vertices (1e-4 relative on coordinates near 100).
    EXPECT_NEAR(total_area(out) / 20000.0, 1.0, 2.0 / (lambda * 20000) + 1e-3) << lambda;
    EXPECT_EQ(out.elements_read, TransitionBand(lambda, 0.1).elements_read(20000));
  }
}

TEST(Simplify, ReadsOnlyThePrefix) {
  Aggregate leaves = make_leaves(1000, 4);
  const AggregateStatistics st = compute_statistics(leaves);
  // Poison everything past the prefix: if simplify touched it, the output would hold NaNs.
  SimplifySettings settings;
  settings.lambda = 0.2;
  const size_t read = TransitionBand(0.2, 0.1).elements_read(1000);
  for (size_t v = leaves.vertex_offsets[read]; v < leaves.positions.size() / 3; ++v) {
    leaves.positions[3 * v] = std::nanf("");
  }
  const SimplifiedAggregate out = simplify(leaves, st, settings);
  EXPECT_EQ(out.elements_read, 300u);  // x < lambda + t = 0.3
  for (float p : out.positions) ASSERT_TRUE(std::isfinite(p));
}

TEST(Simplify, ContrastPerGroupNeverMixesGroups) {
  const Aggregate leaves = make_leaves(4000, 5);
  const AggregateStatistics st = compute_statistics(leaves);
  SimplifySettings settings;
  settings.lambda = 0.25;
  settings.alpha = 0.0;  // the extreme: every colour collapses onto its group's mean
  const SimplifiedAggregate out = simplify(leaves, st, settings);
  std::set<std::array<float, 3>> colors;
  for (size_t t = 0; t < out.face_colors.size(); t += 3) {
    colors.insert({out.face_colors[t], out.face_colors[t + 1], out.face_colors[t + 2]});
  }
  // Exactly the two group means, never a blend of the two groups.
  ASSERT_EQ(colors.size(), 2u);
  EXPECT_TRUE(colors.count(st.groups[0].mean));
  EXPECT_TRUE(colors.count(st.groups[1].mean));
}

TEST(Simplify, StatisticsOfAKnownAsset) {
  const Aggregate leaves = make_leaves(1000, 6);
  const AggregateStatistics st = compute_statistics(leaves);
  EXPECT_NEAR(st.mean_element_area, 1.0, 1e-5);  // unit squares
  EXPECT_EQ(st.groups[0].count, 500u);
  // The estimate: r = (a/2) / (S_box/4) for a ~100^3 box: 0.5 / (6e4/4) = 3.3e-5, within the
  // box's spread.
  EXPECT_NEAR(st.r_estimate, 0.5 / (6.0 * 100 * 100 / 4), 0.1 * st.r_estimate);
  // Measured: 1000 unit squares scattered in the box barely overlap along any axis, so the
  // covered area is about their summed projection and r about 1/N (at least 1/N: overlaps only
  // shrink the covered area).
  EXPECT_GE(st.r, 1.0 / 1000 * 0.99);
  EXPECT_NEAR(st.r, 1.0 / 1000, 0.1 / 1000);
  EXPECT_THROW(simplify(leaves, st, SimplifySettings{0.0}), std::invalid_argument);
}

}  // namespace
}  // namespace thicket::stochastic
