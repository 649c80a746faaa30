#include "stochastic/patches.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "stochastic/transition.h"
#include "test_aggregates.h"

namespace thicket::stochastic {
namespace {

// 6000 unit leaves in [0, 90]^3; patch = which 30-wide slab of x the leaf's centre is in.
struct PatchedLeaves {
  Aggregate prioritized;
  std::vector<uint32_t> offsets;
};

PatchedLeaves make_patched() {
  const Aggregate leaves = testing::make_square_leaves(6000, 21, 90.0f);
  std::vector<uint32_t> patch(6000);
  for (size_t e = 0; e < 6000; ++e) {
    const float cx = 0.25f * (leaves.positions[12 * e] + leaves.positions[12 * e + 3] +
                              leaves.positions[12 * e + 6] + leaves.positions[12 * e + 9]);
    patch[e] = std::min(2u, static_cast<uint32_t>(cx / 30.0f));
  }
  PatchedLeaves p;
  const std::vector<uint32_t> order = patch_priority_order(leaves, patch, 3, 4, &p.offsets);
  p.prioritized = reorder(leaves, order);
  return p;
}

TEST(Patches, OrderGroupsByPatchAndIsAPermutation) {
  const PatchedLeaves p = make_patched();
  ASSERT_EQ(p.offsets.size(), 4u);
  EXPECT_EQ(p.offsets.back(), 6000u);
  for (uint32_t q = 0; q < 3; ++q) {
    for (uint32_t e = p.offsets[q]; e < p.offsets[q + 1]; ++e) {
      const float x = p.prioritized.positions[3 * size_t{p.prioritized.vertex_offsets[e]}];
      ASSERT_GE(x + 0.5f, 30.0f * q - 1e-3f);  // vertex 0 is the centre minus half a side
      ASSERT_LE(x + 0.5f, 30.0f * (q + 1) + 1e-3f);
    }
  }
  // About a third of the leaves in each slab (binomial sd sqrt(6000 * 2/9) = 37; allow 200).
  for (uint32_t q = 0; q < 3; ++q) EXPECT_NEAR(p.offsets[q + 1] - p.offsets[q], 2000.0, 200.0);
}

TEST(Patches, EachPatchKeepsItsAreaAtItsOwnLambda) {
  const PatchedLeaves p = make_patched();
  const AggregateStatistics st = compute_statistics(p.prioritized);
  SimplifySettings settings;
  settings.depth_correction = false;  // Eq 3 with the band: area exactly preserved per patch
  const std::vector<PatchLevel> levels = {{1.0, 1.0}, {0.3, 0.6}, {0.02, 0.2}};
  const SimplifiedAggregate out =
      simplify_patches(view_of(p.prioritized), p.offsets, levels, st, settings);
  double area[3] = {0, 0, 0};
  for (size_t t = 0; t < out.indices.size(); t += 3) {
    const float* a = &out.positions[3 * size_t{out.indices[t]}];
    const float* b = &out.positions[3 * size_t{out.indices[t + 1]}];
    const float* c = &out.positions[3 * size_t{out.indices[t + 2]}];
    // A triangle (v0, v1, v2) or (v0, v2, v3) of a square leaf has the leaf's diagonal v0-v2
    // as its edge a-b or a-c; the leaf centre, the diagonal's midpoint, decides the slab.
    const bool first = (t / 3) % 2 == 0;
    const double centre_x = 0.5 * (a[0] + (first ? c[0] : b[0]));
    const int slab = std::min(2, static_cast<int>(centre_x / 30.0));
    area[slab] += 0.5 * std::abs((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]));
  }
  size_t expected_read = 0;
  for (int q = 0; q < 3; ++q) {
    const size_t n = p.offsets[q + 1] - p.offsets[q];
    expected_read += TransitionBand(levels[q].lambda, 0.1).elements_read(n);
    // Unit leaves: the patch's area is its element count. Midpoint rule over the band's ramp
    // (error ~1/(lambda N) relative) plus float rounding of coordinates near 90: 2/(lambda N).
    EXPECT_NEAR(area[q] / n, 1.0, 2.0 / (levels[q].lambda * n) + 1e-3) << "patch " << q;
  }
  EXPECT_EQ(out.elements_read, expected_read);
  // The patch at lambda = 1 is untouched (s = 1, alpha = 1): its leaves are exactly the input.
  for (size_t i = 0; i < 12 * size_t{p.offsets[1]}; ++i) {
    ASSERT_EQ(out.positions[i], p.prioritized.positions[i]);
  }
}

TEST(Patches, ReadsOnlyEachPatchsPrefix) {
  PatchedLeaves p = make_patched();
  const AggregateStatistics st = compute_statistics(p.prioritized);
  const std::vector<PatchLevel> levels = {{0.05, 1}, {0.5, 1}, {0.01, 1}};
  for (int q = 0; q < 3; ++q) {
    const size_t n = p.offsets[q + 1] - p.offsets[q];
    const size_t read = TransitionBand(levels[q].lambda, 0.1).elements_read(n);
    for (uint32_t e = p.offsets[q] + static_cast<uint32_t>(read); e < p.offsets[q + 1]; ++e) {
      for (uint32_t v = p.prioritized.vertex_offsets[e]; v < p.prioritized.vertex_offsets[e + 1];
           ++v) {
        p.prioritized.positions[3 * size_t{v}] = std::nanf("");
      }
    }
  }
  const SimplifiedAggregate out =
      simplify_patches(view_of(p.prioritized), p.offsets, levels, st, SimplifySettings{});
  for (float x : out.positions) ASSERT_TRUE(std::isfinite(x));
  EXPECT_THROW(simplify_patches(view_of(p.prioritized), p.offsets, {{0.5, 1}}, st,
                                SimplifySettings{}),
               std::invalid_argument);
  EXPECT_THROW(simplify_patches(view_of(p.prioritized), {0, 10}, {{0.5, 1}}, st,
                                SimplifySettings{}),
               std::invalid_argument);
}

}  // namespace
}  // namespace thicket::stochastic
