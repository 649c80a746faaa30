#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <set>
#include <vector>

#include "stochastic/priority_order.h"
#include "stochastic/random.h"
#include "test_aggregates.h"

namespace thicket::stochastic {
namespace {

// One point per cell of a 16 x 16 x 16 grid, jittered inside its cell, in scrambled index order
// (so that the input order says nothing about position). Normal and colour features constant.
std::vector<StratificationFeatures> grid_points(uint64_t seed, std::vector<int>* cell_of) {
  Random random(seed);
  std::vector<StratificationFeatures> f;
  const auto shuffle = random_priority_order(4096, seed + 1);
  cell_of->assign(4096, 0);
  for (size_t i = 0; i < 4096; ++i) {
    const int cell = static_cast<int>(shuffle[i]);
    const int x = cell % 16, y = (cell / 16) % 16, z = cell / 256;
    f.push_back({static_cast<float>((x + random.uniform(0.05, 0.95)) / 16),
                 static_cast<float>((y + random.uniform(0.05, 0.95)) / 16),
                 static_cast<float>((z + random.uniform(0.05, 0.95)) / 16), 0.5f, 0.5f, 0.5f});
    (*cell_of)[i] = cell;
  }
  return f;
}

// How many blocks of 2x2x2 grid cells (512 blocks of 8 points) the first m priorities miss.
int empty_blocks(const std::vector<uint32_t>& order, const std::vector<int>& cell_of, size_t m) {
  std::set<int> hit;
  for (size_t i = 0; i < m; ++i) {
    const int cell = cell_of[order[i]];
    const int x = cell % 16, y = (cell / 16) % 16, z = cell / 256;
    hit.insert(x / 2 + 8 * (y / 2) + 64 * (z / 2));
  }
  return 512 - static_cast<int>(hit.size());
}

TEST(StratifiedOrder, IsASeededPermutation) {
  std::vector<int> cells;
  const auto f = grid_points(3, &cells);
  const auto a = stratified_priority_order(f, 7), b = stratified_priority_order(f, 7);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, stratified_priority_order(f, 8));
  EXPECT_EQ(std::set<uint32_t>(a.begin(), a.end()).size(), 4096u);
  EXPECT_TRUE(stratified_priority_order(std::vector<StratificationFeatures>{}, 1).empty());
  EXPECT_EQ(stratified_priority_order(std::vector<StratificationFeatures>(1), 1),
            std::vector<uint32_t>{0});
}

TEST(StratifiedOrder, EveryPrefixCoversSpaceEvenly) {
  // 4096 points sorted along the Morton curve form runs of 8 that are exactly the 2x2x2 blocks;
  // the first 512 = 4096/8 priorities take exactly one from each run, for every seed. A random
  // order misses a block with probability (1 - 1/512)^... ~ (7/8)^8 = 34 %.
  std::vector<int> cells;
  const auto f = grid_points(5, &cells);
  for (uint64_t seed : {1, 2, 3, 4}) {
    const auto order = stratified_priority_order(f, seed);
    EXPECT_EQ(empty_blocks(order, cells, 512), 0) << "seed " << seed;
    // Prefixes of 64 and 8: one point in each 4x4x4 and 8x8x8 block.
    std::set<int> coarse;
    for (size_t i = 0; i < 64; ++i) {
      const int c = cells[order[i]];
      coarse.insert((c % 16) / 4 + 4 * (((c / 16) % 16) / 4) + 16 * ((c / 256) / 4));
    }
    EXPECT_EQ(coarse.size(), 64u);
    // The random order, same prefix: at least a quarter of the blocks empty (the expectation
    // is 34 %; its standard deviation over 512 blocks is about 2 %).
    EXPECT_GT(empty_blocks(random_priority_order(4096, seed), cells, 512), 128);
  }
}

TEST(StratifiedOrder, SeparatesColoursAtTheSamePlace) {
  // 512 places on a line, two elements of different colour at each. Position decides the
  // coarse strata and colour the finest, so the two at one place are siblings at the deepest
  // level of the bisection: their priorities differ by exactly N/2 = 512, the farthest apart
  // two elements can be that still leaves every prefix of N/2 covering every place once.
  std::vector<StratificationFeatures> f;
  for (int i = 0; i < 1024; ++i) {
    const float x = static_cast<float>(i / 2) / 512.0f;
    f.push_back({x, 0.5f, 0.5f, 0.5f, 0.5f, (i % 2) ? 1.0f : 0.0f});
  }
  for (uint64_t seed : {11, 12}) {
    const auto order = stratified_priority_order(f, seed);
    std::vector<int> rank(1024);
    for (int i = 0; i < 1024; ++i) rank[order[i]] = i;
    for (int place = 0; place < 512; ++place) {
      ASSERT_EQ(std::abs(rank[2 * place] - rank[2 * place + 1]), 512) << "place " << place;
    }
    std::set<int> places;
    for (int i = 0; i < 512; ++i) places.insert(static_cast<int>(order[i]) / 2);
    EXPECT_EQ(places.size(), 512u);
  }
}

TEST(StratifiedOrder, FeaturesOfAnAggregateAreNormalised) {
  const Aggregate a = testing::make_square_leaves(500, 2);
  const auto f = stratification_features(a);
  ASSERT_EQ(f.size(), 500u);
  for (const auto& e : f) {
    for (float x : e) {
      EXPECT_GE(x, 0.0f);
      EXPECT_LE(x, 1.0f);
    }
    // The squares lie in z = const planes: normal (0, 0, +-1) folds to (0, 0, 1), and the
    // feature is (n_x + 1)/2 = 0.5, (n_z + 1)/2 = 1.
    EXPECT_FLOAT_EQ(e[3], 0.5f);
    EXPECT_FLOAT_EQ(std::abs(e[4] - 0.5f), 0.5f);
  }
  const auto order = stratified_priority_order(a, 1);
  EXPECT_EQ(std::set<uint32_t>(order.begin(), order.end()).size(), 500u);
}

}  // namespace
}  // namespace thicket::stochastic
