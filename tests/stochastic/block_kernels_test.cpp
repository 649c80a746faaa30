#include "stochastic/block_kernels.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "stochastic/random.h"

namespace thicket::stochastic {
namespace {

TEST(BlockKernels, ShiftIndicesAddsTheShiftToEveryIndexAndWritesNoMore) {
  Random random(1);
  for (size_t n = 0; n < 70; ++n) {
    std::vector<uint32_t> in(n), out(n + 1, 7u);
    for (uint32_t& i : in) i = static_cast<uint32_t>(random.below(1u << 31));
    const uint32_t shift = 0xFFFFFFF0u;  // wraps as uint32_t arithmetic does
    shift_indices(in.data(), n, shift, out.data());
    for (size_t j = 0; j < n; ++j) ASSERT_EQ(out[j], in[j] + shift) << "n " << n << " j " << j;
    EXPECT_EQ(out[n], 7u) << "n " << n;
  }
}

TEST(BlockKernels, UniformOffsetsFindsEveryOffsetOutOfStep) {
  for (const uint32_t step : {2u, 4u}) {
    for (size_t count = 0; count < 70; ++count) {
      std::vector<uint32_t> offsets(count + 1);
      for (size_t j = 0; j <= count; ++j) offsets[j] = 1000 + static_cast<uint32_t>(j) * step;
      ASSERT_TRUE(uniform_offsets(offsets.data(), count, step)) << count;
      for (size_t j = 1; j <= count; ++j) {
        ++offsets[j];
        ASSERT_FALSE(uniform_offsets(offsets.data(), count, step)) << count << " at " << j;
        --offsets[j];
      }
    }
  }
}

TEST(BlockKernels, AllPositiveFindsAnyScaleNotAboveZero) {
  for (size_t count = 0; count < 20; ++count) {
    std::vector<double> s(count, 0.5);
    EXPECT_TRUE(all_positive(s.data(), count)) << count;
    for (size_t i = 0; i < count; ++i) {
      for (const double bad : {0.0, -0.0, -1.0, std::nan("")}) {
        s[i] = bad;
        EXPECT_FALSE(all_positive(s.data(), count)) << count << " at " << i << ": " << bad;
      }
      s[i] = 0.5;
    }
  }
}

TEST(BlockKernels, AllAreaFindsAnyWidthKind) {
  std::vector<ElementScaling> kinds(40, ElementScaling::area);
  EXPECT_TRUE(all_area(kinds.data(), kinds.size()));
  for (size_t i = 0; i < kinds.size(); ++i) {
    kinds[i] = ElementScaling::width;
    EXPECT_FALSE(all_area(kinds.data(), kinds.size())) << i;
    EXPECT_TRUE(all_area(kinds.data(), i)) << i;
    kinds[i] = ElementScaling::area;
  }
}

// Eq 13 per element as correct_contrast gives it, to both triangles, for every count (the
// vector path's eight at a time and its tail), groups indexed through the table (up to ten)
// and past it (twelve), an alpha per element.
TEST(BlockKernels, PullQuadColorsIsCorrectContrastOfEachElement) {
  Random random(2);
  for (const size_t group_count : {1u, 2u, 10u, 12u}) {
    AggregateStatistics st;
    st.groups.resize(group_count);
    for (auto& g : st.groups) {
      for (float& m : g.mean) m = static_cast<float>(random.uniform(0, 1));
    }
    const GroupMeans means = group_means(st);
    EXPECT_EQ(means.fits, group_count <= 10);
    for (size_t count = 0; count < 40; ++count) {
      std::vector<Color> colors(count);
      std::vector<uint32_t> groups(count);
      std::vector<float> alpha(count);
      for (size_t i = 0; i < count; ++i) {
        for (float& c : colors[i]) c = static_cast<float>(random.uniform(0, 2));
        groups[i] = static_cast<uint32_t>(random.below(group_count));
        alpha[i] = static_cast<float>(random.uniform(0, 1));
      }
      std::vector<float> out(6 * count + 1, -1.f);
      pull_quad_colors(colors.data(), groups.data(), st, means, alpha.data(), count, out.data());
      for (size_t i = 0; i < count; ++i) {
        const Color want = correct_contrast(colors[i], st.groups[groups[i]].mean, alpha[i]);
        ASSERT_EQ(std::memcmp(&out[6 * i], want.data(), 12), 0) << count << " " << i;
        ASSERT_EQ(std::memcmp(&out[6 * i + 3], want.data(), 12), 0) << count << " " << i;
      }
      EXPECT_EQ(out[6 * count], -1.f);
    }
  }
}

}  // namespace
}  // namespace thicket::stochastic
