#include "stochastic/scale_block.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "stochastic/element_scaling.h"
#include "stochastic/random.h"
#include "stochastic/simplify.h"
#include "stochastic/statistics.h"
#include "stochastic/transition.h"

namespace thicket::stochastic {
namespace {

// Elements of every shape the block path must treat as scale_element does: quads scaled by
// area (its vector path), quads scaled by width, triangles and pentagons (fans), and quads
// whose coordinates are -0 (a -0 centroid, which scale_element turns into +0), huge, or
// subnormal, in two groups.
Aggregate varied_elements(size_t n, uint64_t seed) {
  Aggregate a;
  a.group_count = 2;
  std::vector<ElementScaling> kinds;
  Random random(seed);
  for (size_t e = 0; e < n; ++e) {
    const size_t shape = random.below(7);
    const uint32_t vertices = shape == 2 ? 3 : shape == 3 ? 5 : 4;
    const float size = shape == 5 ? 1e30f : shape == 6 ? 1e-40f : 1.0f;
    std::vector<float> p;
    for (uint32_t v = 0; v < vertices; ++v) {
      for (int c = 0; c < 3; ++c) {
        p.push_back(shape == 4 && c == 0 ? -0.0f
                                         : size * static_cast<float>(random.uniform(-1, 1)));
      }
    }
    std::vector<uint32_t> fan;
    for (uint32_t t = 1; t + 1 < vertices; ++t) fan.insert(fan.end(), {0u, t, t + 1});
    append_triangle_element(a, p.data(), vertices, fan.data(), fan.size() / 3,
                            Color{static_cast<float>(random.uniform(0, 1)), 0.5f,
                                  static_cast<float>(random.uniform(0, 1))},
                            static_cast<uint32_t>(e % 2));
    kinds.push_back(shape == 1 ? ElementScaling::width : ElementScaling::area);
  }
  a.scaling = kinds;
  return a;
}

constexpr ScalePath kPaths[] = {ScalePath::portable, ScalePath::avx, ScalePath::avx512};

bool same_bits(const float* a, const float* b, size_t n) {
  return std::memcmp(a, b, n * sizeof(float)) == 0;
}

TEST(ScaleBlock, WritesEveryElementAsScaleElementDoes) {
  const Aggregate a = varied_elements(3000, 1);
  const AggregateView view = view_of(a);
  Random random(2);
  std::vector<double> s(a.element_count());
  for (double& x : s) x = random.below(4) == 0 ? 1.0 : random.uniform(1e-3, 10.0);
  std::vector<float> want(a.positions.size());
  for (size_t e = 0; e < a.element_count(); ++e) {
    const uint32_t v0 = a.vertex_offsets[e];
    scale_element(&a.positions[3 * size_t{v0}], a.vertex_offsets[e + 1] - v0, s[e], a.scaling[e],
                  &want[3 * size_t{v0}]);
  }
  // Whole, and in blocks that start anywhere, on every path this processor runs.
  for (const ScalePath path : kPaths) {
    if (!scale_path_supported(path)) continue;
    for (const size_t block : {a.element_count(), size_t{64}, size_t{7}}) {
      std::vector<float> got(a.positions.size(), std::nanf(""));
      for (size_t first = 0; first < a.element_count(); first += block) {
        const size_t count = std::min(block, a.element_count() - first);
        scale_triangle_elements(view, first, count, &s[first],
                                &got[3 * size_t{a.vertex_offsets[first]}], path);
      }
      for (size_t e = 0; e < a.element_count(); ++e) {
        const size_t v0 = a.vertex_offsets[e], v1 = a.vertex_offsets[e + 1];
        ASSERT_TRUE(same_bits(&got[3 * v0], &want[3 * v0], 3 * (v1 - v0)))
            << "element " << e << " (" << v1 - v0 << " vertices), blocks of " << block
            << ", path " << static_cast<int>(path);
      }
    }
  }
}

// Blocks whose elements are all quads scaled by area, which go pair by pair: odd and even
// counts, a block at one scale (one square root) and at scales that differ, with and without
// per-element kinds; coordinates of every magnitude, and -0 (a -0 centroid).
TEST(ScaleBlock, BlocksOfAreaQuadsAsScaleElementDoes) {
  Aggregate a;
  a.group_count = 1;
  Random random(5);
  for (size_t e = 0; e < 501; ++e) {
    const size_t shape = random.below(4);
    const float size = shape == 1 ? 1e30f : shape == 2 ? 1e-40f : 1.0f;
    float p[12];
    for (int j = 0; j < 12; ++j) {
      p[j] = shape == 3 && j % 3 == 1 ? -0.0f : size * static_cast<float>(random.uniform(-1, 1));
    }
    const uint32_t fan[6] = {0, 1, 2, 0, 2, 3};
    append_triangle_element(a, p, 4, fan, 2, Color{0.5f, 0.5f, 0.5f}, 0);
  }
  const size_t n = a.element_count();
  std::vector<double> varied(n), flat(n, 2.25);
  for (double& x : varied) x = random.uniform(1e-3, 10.0);
  for (const bool kinds : {false, true}) {
    if (kinds) a.scaling.assign(n, ElementScaling::area);
    const AggregateView view = view_of(a);
    for (const std::vector<double>* s : {&varied, &flat}) {
      std::vector<float> want(a.positions.size());
      for (size_t e = 0; e < n; ++e) {
        scale_element(&a.positions[12 * e], 4, (*s)[e], ElementScaling::area, &want[12 * e]);
      }
      for (const ScalePath path : kPaths) {
        if (!scale_path_supported(path)) continue;
        for (const size_t block : {n, size_t{64}, size_t{7}, size_t{2}, size_t{1}}) {
          std::vector<float> got(a.positions.size(), std::nanf(""));
          for (size_t first = 0; first < n; first += block) {
            scale_triangle_elements(view, first, std::min(block, n - first), &(*s)[first],
                                    &got[12 * first], path);
          }
          for (size_t e = 0; e < n; ++e) {
            ASSERT_TRUE(same_bits(&got[12 * e], &want[12 * e], 12))
                << "element " << e << ", blocks of " << block << (kinds ? ", kinds" : "")
                << (s == &flat ? ", one scale" : "") << ", path " << static_cast<int>(path);
          }
        }
      }
    }
  }
}

// The whole step, element by element from the public pieces: Eq 6 and the silhouette factor
// off, so an element's area factor is the band's s(x) itself; scale_element, Eq 13 and the
// index shift of each kept element in order.
TEST(ScaleBlock, SimplifyWritesEachElementAsItsPiecesDo) {
  const Aggregate a = varied_elements(5000, 3);
  const AggregateStatistics st = compute_statistics(a);
  for (const double lambda : {0.9, 0.3, 0.97, 0.02}) {
    SimplifySettings settings;
    settings.lambda = lambda;
    settings.depth_correction = false;
    settings.coverage_correction = false;
    settings.alpha = 0.37;
    const SimplifiedAggregate out = simplify(a, st, settings);
    const TransitionBand band(lambda, settings.transition);
    const size_t n = a.element_count();
    ASSERT_EQ(out.elements_read, band.elements_read(n));
    size_t vertex = 0, triangle = 0;
    for (size_t e = 0; e < out.elements_read; ++e) {
      const double s = band.scale_at(TransitionBand::position(e, n));
      ASSERT_GT(s, 0.0);
      const uint32_t v0 = a.vertex_offsets[e], v1 = a.vertex_offsets[e + 1];
      std::vector<float> want(3 * size_t{v1 - v0});
      scale_element(&a.positions[3 * size_t{v0}], v1 - v0, s, a.scaling[e], want.data());
      ASSERT_TRUE(same_bits(&out.positions[3 * vertex], want.data(), want.size()))
          << "lambda " << lambda << " element " << e;
      const Color c = correct_contrast(a.colors[e], st.groups[a.groups[e]].mean, settings.alpha);
      for (uint32_t t = a.triangle_offsets[e]; t < a.triangle_offsets[e + 1]; ++t, ++triangle) {
        for (int k = 0; k < 3; ++k) {
          ASSERT_EQ(out.indices[3 * triangle + k], a.indices[3 * size_t{t} + k] - v0 + vertex);
        }
        ASSERT_TRUE(same_bits(&out.face_colors[3 * triangle], c.data(), 3))
            << "lambda " << lambda << " element " << e;
      }
      vertex += v1 - v0;
    }
    EXPECT_EQ(out.positions.size(), 3 * vertex);
    EXPECT_EQ(out.indices.size(), 3 * triangle);
  }
}

}  // namespace
}  // namespace thicket::stochastic
