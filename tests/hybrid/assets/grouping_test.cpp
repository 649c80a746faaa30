#include "hybrid/assets/grouping.h"

#include <gtest/gtest.h>

#include <map>

#include "hybrid/assets/classify.h"
#include "hybrid/assets/generators.h"
#include "stochastic/random.h"

namespace thicket::hybrid {
namespace {

// n triangles of side `size` at random places, colour drawn by `color(i, random)`, one group.
template <typename ColorFn>
stochastic::Aggregate make(size_t n, ColorFn color, float size = 0.01f) {
  stochastic::Aggregate a;
  stochastic::Random random(5);
  for (size_t e = 0; e < n; ++e) {
    const float x = static_cast<float>(random.uniform()), y = static_cast<float>(random.uniform());
    const uint32_t base = static_cast<uint32_t>(a.positions.size() / 3);
    a.positions.insert(a.positions.end(), {x, y, 0, x + size, y, 0, x, y + size, 0});
    a.indices.insert(a.indices.end(), {base, base + 1, base + 2});
    a.vertex_offsets.push_back(base + 3);
    a.triangle_offsets.push_back(static_cast<uint32_t>(e + 1));
    a.colors.push_back(color(e, random));
    a.groups.push_back(0);
  }
  return a;
}

TEST(Grouping, FindsTwoColourPopulationsWithoutMaterials) {
  // Green leaves and yellow flowers, each with its own +-10 % shade: two populations.
  stochastic::Aggregate a = make(3000, [](size_t e, stochastic::Random& r) {
    const float s = static_cast<float>(r.uniform(0.9, 1.1));
    return e % 4 == 0 ? stochastic::Color{0.8f * s, 0.65f * s, 0.1f * s}
                      : stochastic::Color{0.2f * s, 0.35f * s, 0.12f * s};
  });
  std::vector<std::string> names = {"leaf"};
  group_by_appearance(a, {}, &names);
  ASSERT_EQ(a.group_count, 2u);
  std::map<uint32_t, size_t> count;
  for (size_t e = 0; e < a.element_count(); ++e) {
    ++count[a.groups[e]];
    // Every element is with its own population: group ids agree with how it was made.
    EXPECT_EQ(a.groups[e], e % 4 == 0 ? a.groups[0] : a.groups[1]) << e;
  }
  EXPECT_EQ(count[a.groups[0]], 750u);
  EXPECT_EQ(names, (std::vector<std::string>{"leaf", "leaf/2"}));
}

TEST(Grouping, OneSpreadOutPopulationStaysOneGroup) {
  // A uniform spread of shades has no gap: cutting it in half would pull each half's colours
  // toward a mean that is not the object's, a visible shift.
  stochastic::Aggregate a = make(3000, [](size_t, stochastic::Random& r) {
    const float s = static_cast<float>(r.uniform(0.4, 1.6));
    return stochastic::Color{0.2f * s, 0.35f * s, 0.12f * s};
  });
  group_by_appearance(a);
  EXPECT_EQ(a.group_count, 1u);
}

TEST(Grouping, SplitsBySizeToo) {
  // Same colour, two sizes (blades and seed heads), so two populations.
  stochastic::Aggregate small = make(1000, [](size_t, stochastic::Random&) {
    return stochastic::Color{0.3f, 0.5f, 0.2f};
  }, 0.01f);
  const stochastic::Aggregate large = make(1000, [](size_t, stochastic::Random&) {
    return stochastic::Color{0.3f, 0.5f, 0.2f};
  }, 0.05f);
  // Append `large` to `small`.
  const uint32_t vbase = static_cast<uint32_t>(small.positions.size() / 3);
  const uint32_t tbase = static_cast<uint32_t>(small.indices.size() / 3);
  small.positions.insert(small.positions.end(), large.positions.begin(), large.positions.end());
  for (uint32_t i : large.indices) small.indices.push_back(i + vbase);
  for (size_t e = 1; e < large.vertex_offsets.size(); ++e) {
    small.vertex_offsets.push_back(large.vertex_offsets[e] + vbase);
    small.triangle_offsets.push_back(large.triangle_offsets[e] + tbase);
  }
  small.colors.insert(small.colors.end(), large.colors.begin(), large.colors.end());
  small.groups.insert(small.groups.end(), large.groups.begin(), large.groups.end());
  ASSERT_NO_THROW(stochastic::validate(small));
  group_by_appearance(small);
  ASSERT_EQ(small.group_count, 2u);
  EXPECT_NE(small.groups.front(), small.groups.back());
}

TEST(Grouping, TheDemoPlantKeepsItsTwoMaterialGroups) {
  // The sagebrush's leaves vary continuously in shade: grouping must not invent groups.
  SagebrushSettings s;
  s.leaves = 20000;
  const TriangleSoup soup = generate_sagebrush(s);
  std::vector<std::string> names;
  stochastic::Aggregate a = extract_aggregate(soup, classify(soup), {0, 0, 0}, &names);
  ASSERT_EQ(a.group_count, 2u);
  group_by_appearance(a, {}, &names);
  EXPECT_EQ(a.group_count, 2u);
  EXPECT_EQ(names.size(), 2u);
}

}  // namespace
}  // namespace thicket::hybrid
