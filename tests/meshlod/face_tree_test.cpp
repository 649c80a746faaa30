// The collapse engine's face hierarchy (meshlod/face_tree.h) finds exactly the faces whose boxes
// meet a query's, after boxes grow, shrink and faces go, as the intersection test needs: a face
// it missed would be a crossing nobody tests.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <set>
#include <vector>

#include "meshlod/face_tree.h"

namespace thicket::meshlod::detail {
namespace {

bool overlap(const Box& a, const Box& b) {
  for (int c = 0; c < 3; ++c)
    if (a.hi[c] < b.lo[c] || b.hi[c] < a.lo[c]) return false;
  return true;
}

// Coordinates on a grid of 1/64: exact in float, so the hierarchy's float boxes (rounded
// outwards) are the boxes themselves and its answer can be compared for equality.
Box random_box(std::mt19937& rng, double size) {
  std::uniform_int_distribution<int> at(-640, 640), extent(0, int(size * 64));
  Box b;
  for (int c = 0; c < 3; ++c) {
    b.lo[c] = at(rng) / 64.0;
    b.hi[c] = b.lo[c] + extent(rng) / 64.0;
  }
  return b;
}

TEST(FaceTree, FindsExactlyTheFacesWhoseBoxesMeetTheQueryAsTheyChange) {
  std::mt19937 rng(7);
  const uint32_t n = 2000;
  std::vector<Box> boxes(n + 5);  // ids above n: never built over
  std::vector<uint32_t> faces;
  for (uint32_t f = 0; f < n; ++f) {
    boxes[f] = random_box(rng, 0.5);
    faces.push_back(f);
  }
  FaceTree tree;
  tree.build(faces, boxes);
  EXPECT_EQ(tree.built_over(), n);
  std::vector<bool> gone(n, false);
  for (int round = 0; round < 200; ++round) {
    // Faces change as collapses change them: most grow, some shrink or move, some go.
    for (int k = 0; k < 20; ++k) {
      const uint32_t f = uint32_t(rng() % n);
      if (gone[f]) continue;
      if (rng() % 10 == 0) {
        tree.remove(f);
        gone[f] = true;
        continue;
      }
      Box b = rng() % 3 == 0 ? random_box(rng, 0.5) : boxes[f];
      if (rng() % 2) b.include(random_box(rng, 1.0));
      boxes[f] = b;
      tree.update(f, b);
    }
    std::vector<Box> query;
    for (int k = 0, m = 1 + int(rng() % 6); k < m; ++k) query.push_back(random_box(rng, 2.0));
    std::set<uint32_t> expected, found;
    for (uint32_t f = 0; f < n; ++f) {
      if (gone[f]) continue;
      for (const Box& q : query)
        if (overlap(boxes[f], q)) expected.insert(f);
    }
    const bool stopped = tree.any_overlapping(query.data(), query.size(), [&](uint32_t f) {
      EXPECT_TRUE(found.insert(f).second) << "face " << f << " visited twice";
      return false;
    });
    EXPECT_FALSE(stopped);
    EXPECT_EQ(found, expected) << "round " << round;
  }
  // A visit returning true stops the walk and is reported.
  std::vector<Box> everything{Box{Vec3(-100.0), Vec3(100.0)}};
  size_t visited = 0;
  EXPECT_TRUE(tree.any_overlapping(everything.data(), 1, [&](uint32_t) { return ++visited == 3; }));
  EXPECT_EQ(visited, 3u);
}

TEST(FaceTree, EmptyAndSingleFace) {
  FaceTree tree;
  std::vector<Box> boxes{Box{Vec3(0.0), Vec3(1.0)}};
  const Box q{Vec3(0.5), Vec3(2.0)};
  EXPECT_FALSE(tree.any_overlapping(&q, 1, [](uint32_t) { return true; }));
  tree.build({}, boxes);
  EXPECT_TRUE(tree.empty());
  EXPECT_FALSE(tree.any_overlapping(&q, 1, [](uint32_t) { return true; }));
  tree.build({0}, boxes);
  EXPECT_TRUE(tree.any_overlapping(&q, 1, [](uint32_t f) { return f == 0; }));
  // Touching counts, as in the separating-axis test.
  const Box touching{Vec3(1.0), Vec3(3.0)};
  EXPECT_TRUE(tree.any_overlapping(&touching, 1, [](uint32_t) { return true; }));
  tree.remove(0);
  EXPECT_FALSE(tree.any_overlapping(&q, 1, [](uint32_t) { return true; }));
}

}  // namespace
}  // namespace thicket::meshlod::detail
