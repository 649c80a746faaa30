#include "hybrid/assets/classify.h"

#include <gtest/gtest.h>

#include "hybrid/assets/generators.h"

namespace thicket::hybrid {
namespace {

// A closed box (12 triangles, 8 shared vertices): one connected component.
void add_box(TriangleSoup& soup, float x, float y, float z, float size, uint32_t group) {
  const uint32_t base = static_cast<uint32_t>(soup.vertex_count());
  for (int i = 0; i < 8; ++i) {
    soup.positions.insert(soup.positions.end(), {x + size * (i & 1), y + size * ((i >> 1) & 1),
                                                 z + size * ((i >> 2) & 1)});
  }
  const uint32_t faces[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                                 {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  for (const auto& f : faces) {
    soup.indices.insert(soup.indices.end(), {base + f[0], base + f[1], base + f[2]});
    soup.face_groups.push_back(group);
    const float g = static_cast<float>(group);
    soup.face_colors.insert(soup.face_colors.end(), {0.2f + 0.6f * g, 0.5f, 0.1f});
  }
}

TEST(Classify, PlantIsAggregateTerrainIsElementDetail) {
  SagebrushSettings plant;
  plant.leaves = 5000;
  const TriangleSoup leaves = generate_sagebrush(plant);
  const Classification c = classify(leaves);
  EXPECT_EQ(c.components.size(), 5000u);  // every leaf is its own component
  EXPECT_EQ(c.aggregate.size(), 5000u);
  EXPECT_TRUE(c.element_detail.empty());

  TerrainSettings t;
  t.resolution = 64;
  const Classification terrain = classify(generate_terrain(t));
  EXPECT_EQ(terrain.components.size(), 1u);
  ASSERT_EQ(terrain.element_detail.size(), 1u);
  EXPECT_EQ(terrain.components[0].faces, 2u * 63 * 63);
  EXPECT_TRUE(terrain.aggregate.empty());
}

TEST(Classify, MixedObjectSplitsAndGroupsByMaterial) {
  TriangleSoup soup;
  soup.group_names = {"trunk", "leaf", "flower"};
  add_box(soup, 0, 0, 0, 10, 0);  // a big connected piece: element detail
  for (int i = 0; i < 300; ++i) add_box(soup, float(i % 17), 12.f + float(i / 17), 0, 0.1f, 1 + (i % 3 == 0));
  const Classification c = classify(soup);
  EXPECT_EQ(c.components.size(), 301u);
  ASSERT_EQ(c.element_detail.size(), 1u);
  EXPECT_EQ(c.components[c.element_detail[0]].faces, 12u);
  EXPECT_EQ(c.aggregate.size(), 300u);

  std::vector<std::string> names;
  const stochastic::Aggregate a = extract_aggregate(soup, c, {0, 0, 0}, &names);
  EXPECT_EQ(a.element_count(), 300u);
  EXPECT_EQ(a.group_count, 2u);
  EXPECT_EQ(names, (std::vector<std::string>{"flower", "leaf"}));  // first seen first
  size_t flowers = 0;
  for (uint32_t g : a.groups) flowers += g == 0;
  EXPECT_EQ(flowers, 100u);  // i % 3 == 0
  EXPECT_FLOAT_EQ(a.colors[0][0], 0.2f + 0.6f * 2);  // element colour = its faces' colour
  EXPECT_NO_THROW(stochastic::validate(a));

  const meshlod::Mesh mesh = extract_element_detail(soup, c);
  EXPECT_EQ(mesh.face_count(), 12u);
  EXPECT_EQ(mesh.vertex_count(), 8u);
  EXPECT_EQ(mesh.vertex_colors.size(), 24u);
}

TEST(Classify, FewSmallPiecesStayElementDetail) {
  // Ten small boxes are not an aggregate: too few to simplify stochastically.
  TriangleSoup soup;
  add_box(soup, 0, 0, 0, 100, 0);
  for (int i = 0; i < 10; ++i) add_box(soup, float(i), 101, 0, 0.5f, 0);
  const Classification c = classify(soup);
  EXPECT_TRUE(c.aggregate.empty());
  EXPECT_EQ(c.element_detail.size(), 11u);
}

TEST(Classify, EverythingOneKindComesOutAsThatKind) {
  // Only small pieces and no big one: all aggregate, no element detail.
  TriangleSoup soup;
  for (int i = 0; i < 200; ++i) add_box(soup, float(i % 20) * 3, float(i / 20) * 3, 0, 0.5f, 0);
  const Classification c = classify(soup);
  EXPECT_EQ(c.aggregate.size(), 200u);
  EXPECT_TRUE(c.element_detail.empty());
}

}  // namespace
}  // namespace thicket::hybrid
