// Textured elements (cards, Aggregate::texcoords, coverage, texture_means) through the
// statistics, the priority order and simplify.
#include <gtest/gtest.h>

#include "stochastic/priority_order.h"
#include "stochastic/random.h"
#include "stochastic/simplify.h"
#include "stochastic/statistics.h"

namespace thicket::stochastic {
namespace {

// n unit squares (two triangles each), uv (0,0)..(1,1), in two groups; element e covers
// coverage(e) of its square and its texture's mean under the mask is means(e).
float coverage_of(size_t e) { return 0.25f + 0.5f * static_cast<float>(e % 3) / 2.f; }
Color mean_of(size_t e) { return {0.5f + 0.1f * (e % 4), 1.f, 0.8f}; }

Aggregate make_cards(size_t n) {
  Aggregate a;
  a.group_count = 2;
  Random random(3);
  for (size_t e = 0; e < n; ++e) {
    const float cx = static_cast<float>(random.uniform(0, 50)), cz = static_cast<float>(e);
    const uint32_t base = static_cast<uint32_t>(a.positions.size() / 3);
    const float uv[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    for (int k = 0; k < 4; ++k) {
      a.positions.insert(a.positions.end(), {cx + uv[k][0], uv[k][1], cz});
      a.texcoords.insert(a.texcoords.end(), {uv[k][0], uv[k][1]});
    }
    a.indices.insert(a.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
    a.vertex_offsets.push_back(base + 4);
    a.triangle_offsets.push_back(static_cast<uint32_t>(a.indices.size() / 3));
    a.groups.push_back(e % 2);
    const Color kd = e % 2 ? Color{0.2f, 0.6f, 0.1f} : Color{0.9f, 0.8f, 0.2f};
    const Color t = mean_of(e);
    a.colors.push_back({kd[0] * t[0], kd[1] * t[1], kd[2] * t[2]});  // multiplier x mean
    a.coverage.push_back(coverage_of(e));
    a.texture_means.push_back(t);
  }
  return a;
}

// Eq 3/6's a is the covered area: the squares' unit area times each card's coverage.
TEST(Cards, MeanElementAreaIsTheCoveredArea) {
  const Aggregate a = make_cards(300);
  double expected = 0;
  for (size_t e = 0; e < 300; ++e) expected += coverage_of(e);
  // 1e-6: float area sums of unit squares.
  EXPECT_NEAR(compute_statistics(a).mean_element_area, expected / 300, 1e-6);
}

// The priority order carries every card's texture coordinates, coverage and mean with it, and
// simplify pulls each texel toward the group mean by alpha: the renderer's albedo
// offset + colour x texel has, at the card's mean texel, Eq 13's colour.
TEST(Cards, SimplifyPullsTheTextureByEq13) {
  const Aggregate a = reorder(make_cards(300), random_priority_order(300, 5));
  const AggregateStatistics st = compute_statistics(a);
  SimplifySettings s;
  s.lambda = 0.5;
  s.alpha = 0.6;
  const SimplifiedAggregate out = simplify(a, st, s);
  ASSERT_EQ(out.texcoords.size(), 2 * (out.positions.size() / 3));
  ASSERT_EQ(out.face_offsets.size(), out.face_colors.size());
  ASSERT_GT(out.elements_rendered, 100u);
  for (size_t e = 0; e < out.elements_read; ++e) {
    const Color expected = correct_contrast(a.colors[e], st.groups[a.groups[e]].mean, s.alpha);
    const float* c = &out.face_colors[6 * e];
    const float* o = &out.face_offsets[6 * e];
    for (int k = 0; k < 3; ++k) {
      // 1e-5: float rounding of the division by the mean and the products.
      EXPECT_NEAR(o[k] + c[k] * a.texture_means[e][k], expected[k], 1e-5) << e;
      // A texel at the group mean stays there; one elsewhere moves alpha of the way.
      const float m = st.groups[a.groups[e]].mean[k];
      const float kd = a.colors[e][k] / a.texture_means[e][k];
      EXPECT_NEAR(o[k] + c[k] * (m / kd), m, 1e-5);
    }
    for (int k = 0; k < 8; ++k) {  // the card's uv came along
      EXPECT_EQ(out.texcoords[8 * e + k], a.texcoords[2 * a.vertex_offsets[e] + k]);
    }
  }
}

TEST(Cards, ValidateRejectsMismatchedCardArrays) {
  Aggregate a = make_cards(4);
  a.coverage.push_back(0.5f);
  EXPECT_THROW(validate(a), std::invalid_argument);
  a = make_cards(4);
  a.coverage[1] = 0.f;
  EXPECT_THROW(validate(a), std::invalid_argument);
  a = make_cards(4);
  a.texcoords.pop_back();
  EXPECT_THROW(validate(a), std::invalid_argument);
}

}  // namespace
}  // namespace thicket::stochastic
