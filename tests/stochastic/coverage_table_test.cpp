// The measured silhouette factor (coverage_table.h): 1 where Eq 6's model holds (elements placed
// independently), below 1 where elements clump, and exact for the views it is fitted on.
#include "stochastic/coverage_table.h"

#include <gtest/gtest.h>

#include <cmath>

#include "stochastic/priority_order.h"
#include "stochastic/random.h"
#include "stochastic/silhouette.h"
#include "test_aggregates.h"

namespace thicket::stochastic {
namespace {

TEST(CoverageTable, InterpolatesInLogLambdaFromOneAtLambdaOne) {
  std::vector<float> t(kCoverageLevels);
  for (int k = 0; k < kCoverageLevels; ++k) t[size_t(k)] = 1.0f - 0.01f * float(k + 1);
  EXPECT_EQ(coverage_factor({}, 0.01), 1.0);  // no table: no factor
  EXPECT_EQ(coverage_factor(t, 1.0), 1.0);
  EXPECT_NEAR(coverage_factor(t, coverage_level_lambda(0)), 0.99, 1e-7);
  EXPECT_NEAR(coverage_factor(t, coverage_level_lambda(9)), 0.90, 1e-7);
  // Halfway between levels 9 and 10 in log lambda.
  EXPECT_NEAR(coverage_factor(t, std::sqrt(coverage_level_lambda(9) * coverage_level_lambda(10))),
              0.895, 1e-6);
  // Between lambda = 1 and the first level, and below the last.
  EXPECT_NEAR(coverage_factor(t, std::pow(2.0, -0.25)), 0.995, 1e-6);
  EXPECT_NEAR(coverage_factor(t, 1e-12), 0.60, 1e-7);
  EXPECT_DOUBLE_EQ(coverage_level_lambda(1), 0.5);
}

// Unit squares facing z, `n` of them: at random in a 100-unit cube, or in clumps of 64 around
// random centres, each clump 3 units across (leaves in a twig).
Aggregate squares(size_t n, bool clumped, uint64_t seed) {
  Aggregate a = testing::make_square_leaves(n, seed);
  if (clumped) {
    Random random(seed + 1);
    for (size_t e = 0; e < n; e += 64) {
      const float centre[3] = {float(random.uniform(0, 100)), float(random.uniform(0, 100)),
                               float(random.uniform(0, 100))};
      for (size_t m = e; m < std::min(n, e + 64); ++m) {
        float mean[3] = {0, 0, 0};
        for (uint32_t v = a.vertex_offsets[m]; v < a.vertex_offsets[m + 1]; ++v) {
          for (int c = 0; c < 3; ++c) mean[c] += 0.25f * a.positions[3 * v + c];
        }
        const float to[3] = {centre[0] + float(random.uniform(-1.5, 1.5)),
                             centre[1] + float(random.uniform(-1.5, 1.5)),
                             centre[2] + float(random.uniform(-1.5, 1.5))};
        for (uint32_t v = a.vertex_offsets[m]; v < a.vertex_offsets[m + 1]; ++v) {
          for (int c = 0; c < 3; ++c) a.positions[3 * v + c] += to[c] - mean[c];
        }
      }
    }
  }
  return reorder(a, random_priority_order(n, seed + 2));
}

TEST(CoverageTable, NearOneForIndependentElementsFarBelowForClumps) {
  // 20,000 squares: depth complexity 2 along z at random. Eq 6 is exact in expectation for
  // independent elements, so their factor stays near 1: within 3 % (the rasterising and
  // sampling noise) at lambda >= 0.1; below that, the enlarged squares near the box's sides
  // (10 units across at 0.01, in a 100-unit box) stick out of the silhouette, which the factor
  // takes back too (measured: 0.94 at 0.03, 0.89 at 0.01). Clumped in 64s, the whole covers far
  // less than at random, and the factor must come out at least 0.15 below the independent one
  // at every lambda <= 0.1 (the sagebrush, in twigs of 64: 0.68 at 0.01).
  const Aggregate independent = squares(20000, false, 3), clumped = squares(20000, true, 3);
  const std::vector<float> i =
      measure_coverage_factors(independent, compute_statistics(independent));
  const std::vector<float> c = measure_coverage_factors(clumped, compute_statistics(clumped));
  ASSERT_EQ(i.size(), size_t(kCoverageLevels));
  ASSERT_EQ(c.size(), size_t(kCoverageLevels));
  for (double lambda : {0.5, 0.3, 0.1})
    EXPECT_NEAR(coverage_factor(i, lambda), 1.0, 0.03) << lambda;
  for (double lambda : {0.1, 0.03, 0.01}) {
    EXPECT_LT(coverage_factor(c, lambda), coverage_factor(i, lambda) - 0.15) << lambda;
  }
}

TEST(CoverageTable, TheFittedFactorKeepsTheSilhouette) {
  // Along z (one of the fitted views), the clumped squares simplified with the table cover what
  // the whole covers, to the solver's 0.2 % plus what the other two views trade against it.
  const Aggregate a = squares(20000, true, 4);
  AggregateStatistics st = compute_statistics(a);
  std::array<float, 3> lo = st.bounds_min, hi = st.bounds_max;
  const double whole =
      rasterise_silhouette(SilhouetteGeometry::of(a), lo, hi, 2, kCoverageResolution).covered;
  SimplifySettings s;
  s.lambda = 0.02;
  const double eq6 = rasterise_silhouette(SilhouetteGeometry::of(simplify(a, st, s)), lo, hi, 2,
                                          kCoverageResolution)
                         .covered;
  st.coverage_factors = measure_coverage_factors(a, st);
  const double fitted = rasterise_silhouette(SilhouetteGeometry::of(simplify(a, st, s)), lo, hi, 2,
                                             kCoverageResolution)
                            .covered;
  EXPECT_GT(eq6 / whole, 1.1);
  EXPECT_NEAR(fitted / whole, 1.0, 0.03);
}

// A mask keeping the diamond with corners at the middles of the texture's sides (half of it),
// or the strip u < 1/4 (a quarter, on the side of the texture's u = 0).
class DiamondMask final : public AlphaMask {
 public:
  bool keeps(float u, float v) const override {
    return std::abs(u - 0.5f) + std::abs(v - 0.5f) <= 0.5f;
  }
};
class StripMask final : public AlphaMask {
 public:
  bool keeps(float u, float) const override { return u < 0.25f; }
};

// The squares as cards: texture coordinates (0, 0) .. (1, 1) over each square (x along u, y
// along v) and the coverage a diamond mask keeps (half).
Aggregate as_cards(Aggregate a) {
  for (size_t e = 0; e < a.element_count(); ++e) {
    for (auto [u, v] : {std::pair{0.f, 0.f}, {1.f, 0.f}, {1.f, 1.f}, {0.f, 1.f}}) {
      a.texcoords.insert(a.texcoords.end(), {u, v});
    }
  }
  a.coverage.assign(a.element_count(), 0.5f);
  return a;
}

TEST(Silhouette, ACardCoversWhatItsMaskKeepsWhereTheMaskKeepsIt) {
  // One 1 x 1 card facing z, rasterised over a 2 x 2 box at 397 x 397 samples (about 200 across
  // the card, an odd count so that no row of samples lies on the diamond's edges): the edges
  // cross ~800 samples, so its area is right to well under 1 %.
  const Aggregate card = as_cards(testing::make_square_leaves(1, 7, 0.f));
  const std::array<float, 3> lo{-1, -1, -1}, hi{1, 1, 1};
  SilhouetteGeometry g = SilhouetteGeometry::of(card);
  ASSERT_NE(g.texcoords, nullptr);
  const double bare = rasterise_silhouette(g, lo, hi, 2, 400).covered;
  EXPECT_NEAR(bare, 1.0, 0.01);
  const DiamondMask diamond;
  g.mask = &diamond;
  const AxisCoverage cut = rasterise_silhouette(g, lo, hi, 2, 397);
  EXPECT_NEAR(cut.covered, 0.5, 0.005);
  EXPECT_NEAR(cut.projected, 1.0, 1e-6);  // the triangles' own area, mask or not
  // The strip u < 1/4 is the quarter at the card's low x (texture u runs along x): its
  // silhouette is inside the box's x < -0.25 half, so rasterising only x in [-1, -0.25] finds
  // all of it, and only x in [-0.25, 1] none.
  const StripMask strip;
  g.mask = &strip;
  EXPECT_NEAR(rasterise_silhouette(g, lo, hi, 2, 400).covered, 0.25, 0.005);
  EXPECT_NEAR(rasterise_silhouette(g, lo, {-0.25f, 1, 1}, 2, 300).covered, 0.25, 0.005);
  EXPECT_EQ(rasterise_silhouette(g, {-0.25f, -1, -1}, hi, 2, 500).covered, 0.0);
}

TEST(CoverageTable, CardsAreFittedThroughTheirMasks) {
  // Clumped cards whose masks keep a diamond: the factor fitted through the masks keeps the
  // masked silhouette (along z, as TheFittedFactorKeepsTheSilhouette), where the factor fitted
  // on the bare rectangles does not. Rectangles in clumps overlap more than their diamonds, so
  // their factor is too small for what the renderer shows (measured: the kept diamonds then
  // cover 16 % too little at lambda 0.1 and 27 % at 0.02; through the masks, within 0.3 %).
  const Aggregate cards = as_cards(squares(20000, true, 5));
  AggregateStatistics st = compute_statistics(cards);
  const DiamondMask mask;
  SilhouetteGeometry whole_g = SilhouetteGeometry::of(cards);
  whole_g.mask = &mask;
  const double whole =
      rasterise_silhouette(whole_g, st.bounds_min, st.bounds_max, 2, kCoverageResolution).covered;
  auto kept = [&](const std::vector<float>& factors, double lambda) {
    AggregateStatistics with = st;
    with.coverage_factors = factors;
    SimplifySettings s;
    s.lambda = lambda;
    const SimplifiedAggregate out = simplify(cards, with, s);
    SilhouetteGeometry g = SilhouetteGeometry::of(out);
    g.mask = &mask;
    return rasterise_silhouette(g, st.bounds_min, st.bounds_max, 2, kCoverageResolution).covered;
  };
  const std::vector<float> masked = measure_coverage_factors(cards, st, {}, &mask);
  const std::vector<float> bare = measure_coverage_factors(cards, st);
  for (double lambda : {0.1, 0.02}) {
    EXPECT_NEAR(kept(masked, lambda) / whole, 1.0, 0.02) << lambda;
    EXPECT_LT(kept(bare, lambda) / whole, 0.95) << lambda;
  }
}

// Squares of two groups (make_square_leaves' e % 2): group 0 at random in the 100-unit cube,
// group 1 in clumps of 32 around random centres, each clump 3 units across: a shrub's scattered
// leaves and its flowers in dense clusters.
Aggregate two_clumpings(size_t n, uint64_t seed) {
  Aggregate a = testing::make_square_leaves(n, seed);
  Random random(seed + 1);
  float centre[3] = {0, 0, 0};
  for (size_t e = 1, m = 0; e < n; e += 2, ++m) {
    if (m % 32 == 0) {
      for (float& c : centre) c = float(random.uniform(0, 100));
    }
    float mean[3] = {0, 0, 0};
    for (uint32_t v = a.vertex_offsets[e]; v < a.vertex_offsets[e + 1]; ++v) {
      for (int c = 0; c < 3; ++c) mean[c] += 0.25f * a.positions[3 * v + c];
    }
    float to[3];
    for (int c = 0; c < 3; ++c) to[c] = centre[c] + float(random.uniform(-1.5, 1.5));
    for (uint32_t v = a.vertex_offsets[e]; v < a.vertex_offsets[e + 1]; ++v) {
      for (int c = 0; c < 3; ++c) a.positions[3 * v + c] += to[c] - mean[c];
    }
  }
  return reorder(a, random_priority_order(n, seed + 2));
}

// The silhouette of group g's elements of `a` alone, along z.
double group_silhouette(const Aggregate& a, uint32_t g, const AggregateStatistics& st) {
  Aggregate alone;
  alone.group_count = a.group_count;
  for (size_t e = 0; e < a.element_count(); ++e) {
    if (a.groups[e] != g) continue;
    const uint32_t base = static_cast<uint32_t>(alone.positions.size() / 3);
    const uint32_t v0 = a.vertex_offsets[e], v1 = a.vertex_offsets[e + 1];
    alone.positions.insert(alone.positions.end(), &a.positions[3 * v0], &a.positions[3 * v1]);
    for (uint32_t t = a.triangle_offsets[e]; t < a.triangle_offsets[e + 1]; ++t) {
      for (int k = 0; k < 3; ++k) alone.indices.push_back(a.indices[3 * t + k] - v0 + base);
    }
    alone.vertex_offsets.push_back(static_cast<uint32_t>(alone.positions.size() / 3));
    alone.triangle_offsets.push_back(static_cast<uint32_t>(alone.indices.size() / 3));
    alone.colors.push_back(a.colors[e]);
    alone.groups.push_back(g);
  }
  return rasterise_silhouette(SilhouetteGeometry::of(alone), st.bounds_min, st.bounds_max, 2,
                              kCoverageResolution)
      .covered;
}

// The simplified elements as an aggregate with their groups: simplify() writes every element it
// renders in prefix order, each with its two triangles, so while it renders every element it
// reads, output element e is input element e.
Aggregate kept_as_aggregate(const Aggregate& a, const SimplifiedAggregate& out) {
  EXPECT_EQ(out.elements_rendered, out.elements_read);
  Aggregate kept;
  kept.group_count = a.group_count;
  kept.positions = out.positions;
  kept.indices = out.indices;
  for (size_t e = 0; e < out.indices.size() / 6; ++e) {
    kept.vertex_offsets.push_back(static_cast<uint32_t>(4 * (e + 1)));
    kept.triangle_offsets.push_back(static_cast<uint32_t>(2 * (e + 1)));
    kept.colors.push_back(a.colors[e]);
    kept.groups.push_back(a.groups[e]);
  }
  return kept;
}

TEST(CoverageTable, EachGroupKeepsItsOwnSilhouetteWithItsOwnTable) {
  // One table fits the whole silhouette, which the scattered group dominates; the clumped group
  // then sticks out by far more (its kept squares no longer overlap as its clumps do). With one
  // table per group each keeps its own silhouette, to the solver's 0.2 % (the squares face z:
  // the other two views see them edge-on) and the rasterising's 1 %; with the one table the
  // clumped group is more than 10 % off at lambda 0.1 and below (measured: +21 % at 0.1, +41 %
  // at 0.03, and the scattered group -6 % and -13 %; with its own tables each within 0.5 %).
  const Aggregate a = two_clumpings(20000, 9);
  AggregateStatistics st = compute_statistics(a);
  st.coverage_factors = measure_coverage_factors(a, st);
  const std::vector<float> groups = measure_group_coverage_factors(a, st);
  ASSERT_EQ(groups.size(), size_t(2 * kCoverageLevels));
  const double whole[2] = {group_silhouette(a, 0, st), group_silhouette(a, 1, st)};
  for (double lambda : {0.1, 0.03}) {
    SimplifySettings s;
    s.lambda = lambda;
    AggregateStatistics with = st;
    const Aggregate one = kept_as_aggregate(a, simplify(a, with, s));
    with.group_coverage_factors = groups;
    const Aggregate own = kept_as_aggregate(a, simplify(a, with, s));
    for (uint32_t g = 0; g < 2; ++g) {
      const double by_one = group_silhouette(one, g, st) / whole[g];
      const double by_own = group_silhouette(own, g, st) / whole[g];
      EXPECT_NEAR(by_own, 1.0, 0.015) << lambda << " group " << g;
      if (g == 1) {
        EXPECT_GT(std::abs(by_one - 1.0), 0.1) << lambda;
      }
    }
  }
}

}  // namespace
}  // namespace thicket::stochastic
