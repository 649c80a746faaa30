#include "stochastic/patches.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "stochastic/occluders.h"
#include "stochastic/transition.h"
#include "test_aggregates.h"

namespace thicket::stochastic {
namespace {

// 6000 unit leaves in [0, 90]^3; patch = which 30-wide slab of x the leaf's centre is in.
struct PatchedLeaves {
  Aggregate prioritized;
  std::vector<uint32_t> offsets;
};

PatchedLeaves make_patched(size_t count = 6000) {
  const Aggregate leaves = testing::make_square_leaves(count, 21, 90.0f);
  std::vector<uint32_t> patch(count);
  for (size_t e = 0; e < count; ++e) {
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

// The blend of make_patched()'s three slabs, from the boxes around each slab's leaves.
PatchBlend blend_of(const PatchedLeaves& p) {
  constexpr float kInf = std::numeric_limits<float>::infinity();
  std::vector<std::array<float, 3>> lo(3, {kInf, kInf, kInf}), hi(3, {-kInf, -kInf, -kInf});
  for (uint32_t q = 0; q < 3; ++q) {
    for (uint32_t v = p.prioritized.vertex_offsets[p.offsets[q]];
         v < p.prioritized.vertex_offsets[p.offsets[q + 1]]; ++v) {
      for (int k = 0; k < 3; ++k) {
        lo[q][k] = std::min(lo[q][k], p.prioritized.positions[3 * size_t{v} + k]);
        hi[q][k] = std::max(hi[q][k], p.prioritized.positions[3 * size_t{v} + k]);
      }
    }
  }
  return make_patch_blend(lo, hi);
}

double leaf_centre_x(const Aggregate& a, size_t e) {
  const float* v = &a.positions[3 * size_t{a.vertex_offsets[e]}];
  return 0.25 * (double(v[0]) + v[3] + v[6] + v[9]);
}

TEST(PatchBlend, NeighboursAndReachFollowThePatchSpacing) {
  const PatchBlend blend = blend_of(make_patched());
  ASSERT_EQ(blend.patch_count(), 3u);
  // Slab centres 30 apart (the boxes span the leaves, within half a leaf of the slab): reach 15.
  for (size_t q = 0; q < 3; ++q) EXPECT_NEAR(blend.reach[q], 15.0, 0.6) << q;
  // The outer slabs touch the middle one only; the middle one touches both.
  const auto neighbours = [&](size_t q) {
    return std::vector<uint32_t>(blend.neighbors.begin() + blend.neighbor_offsets[q],
                                 blend.neighbors.begin() + blend.neighbor_offsets[q + 1]);
  };
  EXPECT_EQ(neighbours(0), std::vector<uint32_t>{1});
  EXPECT_EQ(neighbours(1), (std::vector<uint32_t>{0, 2}));
  EXPECT_EQ(neighbours(2), std::vector<uint32_t>{1});
  EXPECT_THROW(make_patch_blend({{0, 0, 0}}, {}), std::invalid_argument);
}

TEST(PatchBlend, LambdaIsContinuousAndEachPatchsOwnHalfAPatchInside) {
  const PatchedLeaves p = make_patched();
  const PatchBlend blend = blend_of(p);
  const std::vector<PatchLevel> levels = {{0.8, 0.9}, {0.1, 0.3}, {0.4, 0.6}};
  // Along x through the middle of the object, each point in the slab it lies in.
  const double step = 0.01;
  double previous = -1, largest_jump = 0;
  const double reach = std::min({blend.reach[0], blend.reach[1], blend.reach[2]});
  for (double x = 0.5; x <= 89.5; x += step) {
    const size_t slab = std::min<size_t>(2, static_cast<size_t>(x / 30.0));
    const float point[3] = {static_cast<float>(x), 45.f, 45.f};
    const PatchLevel l = blended_level(blend, levels, slab, point);
    ASSERT_GE(l.lambda, 0.1 - 1e-12);
    ASSERT_LE(l.lambda, 0.8 + 1e-12);
    if (previous >= 0) largest_jump = std::max(largest_jump, std::abs(l.lambda - previous));
    previous = l.lambda;
    // Half a patch from the nearest other slab (15 minus the box's slack): the slab's own.
    const double from_border =
        std::min(slab > 0 ? x - 30.0 * slab : 1e9, slab < 2 ? 30.0 * (slab + 1) - x : 1e9);
    if (from_border > 15.7) {
      ASSERT_EQ(l.lambda, levels[slab].lambda) << x;
      ASSERT_EQ(l.alpha, levels[slab].alpha) << x;
    }
  }
  // lambda = (l_p + w l_q) / (1 + w) with w = 1 - d / reach: its slope is at most
  // |l_q - l_p| / reach. A step (no blend) would jump by 0.7 at x = 30.
  EXPECT_LE(largest_jump, 0.7 / reach * step * 1.01);
  // At a border both weights are 1: the two patches' mean, from either side.
  for (size_t slab : {0, 1}) {
    const float border[3] = {30.f, 45.f, 45.f};
    const PatchLevel l = blended_level(blend, levels, slab, border);
    EXPECT_NEAR(l.lambda, 0.45, 0.02) << slab;  // 30 is within half a leaf of either box
    EXPECT_NEAR(l.alpha, 0.6, 0.02) << slab;
  }
}

// Kept leaves of an output, by their centre's x (square leaves, scaled about their centre).
struct Strips {
  std::vector<double> area, count;
};
Strips strips_of(const SimplifiedAggregate& out, double width, size_t strips) {
  Strips s{std::vector<double>(strips, 0.0), std::vector<double>(strips, 0.0)};
  for (size_t t = 0; t + 1 < out.indices.size() / 3; t += 2) {  // two triangles per leaf
    const float* a = &out.positions[3 * size_t{out.indices[3 * t]}];
    const float* b = &out.positions[3 * size_t{out.indices[3 * t + 1]}];
    const float* c = &out.positions[3 * size_t{out.indices[3 * t + 2]}];
    const double centre = 0.5 * (a[0] + c[0]);  // the diagonal v0-v2's midpoint
    const size_t i = std::min(strips - 1, static_cast<size_t>(centre / width));
    // Two triangles of equal area: the leaf's area is twice the first one's.
    s.area[i] += std::abs((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]));
    s.count[i] += 1;
  }
  return s;
}

TEST(PatchBlend, KeptAreaIsPreservedAndItsDensityHasNoStep) {
  const PatchedLeaves p = make_patched(300000);
  const PatchBlend blend = blend_of(p);
  const AggregateStatistics st = compute_statistics(p.prioritized);
  SimplifySettings settings;
  settings.depth_correction = false;  // Eq 3 with the band: area preserved in expectation
  const std::vector<PatchLevel> levels = {{0.8, 1.0}, {0.1, 1.0}, {0.4, 1.0}};
  const SimplifiedAggregate blended =
      simplify_patches(view_of(p.prioritized), p.offsets, levels, st, settings, &blend);
  const SimplifiedAggregate stepped =
      simplify_patches(view_of(p.prioritized), p.offsets, levels, st, settings);
  EXPECT_EQ(blended.elements_read, patch_elements_read(p.offsets, levels, 0.1, &blend));
  EXPECT_GT(blended.elements_read, stepped.elements_read);  // each slab reads to its neighbours'

  constexpr double kWidth = 3.0;
  constexpr size_t kStrips = 30;
  std::vector<double> leaves(kStrips, 0.0);
  for (size_t e = 0; e < p.prioritized.element_count(); ++e) {
    leaves[std::min(kStrips - 1, static_cast<size_t>(leaf_centre_x(p.prioritized, e) / kWidth))] +=
        1;
  }
  const Strips b = strips_of(blended, kWidth, kStrips), s = strips_of(stepped, kWidth, kStrips);
  double blended_jump = 0, stepped_jump = 0;
  double blended_area = 0, stepped_area = 0;
  for (size_t i = 0; i < kStrips; ++i) {
    // Unit leaves: a strip's area is its leaf count. Each kept leaf has area 1/lambda_e in
    // expectation over the order; with k of the strip's n leaves kept, the relative spread is
    // about sqrt((1 - lambda) / (lambda n)) for the strip's lowest lambda (blended: at either
    // edge of the strip, in the strip's slab): allow 4 of it (stratification makes it smaller
    // still).
    const size_t slab = std::min<size_t>(2, static_cast<size_t>((i + 0.5) * kWidth / 30.0));
    double lowest_blended = 1.0;
    for (const double x : {i * kWidth, (i + 1) * kWidth}) {
      const float point[3] = {static_cast<float>(x), 45.f, 45.f};
      lowest_blended = std::min(lowest_blended, blended_level(blend, levels, slab, point).lambda);
    }
    const auto tolerance = [&](double lambda) {
      return 4.0 * std::sqrt((1.0 - lambda) / (lambda * leaves[i]));
    };
    EXPECT_NEAR(b.area[i] / leaves[i], 1.0, tolerance(lowest_blended)) << "blended strip " << i;
    EXPECT_NEAR(s.area[i] / leaves[i], 1.0, tolerance(levels[slab].lambda)) << "stepped strip " << i;
    blended_area += b.area[i];
    stepped_area += s.area[i];
    if (i > 0) {
      blended_jump =
          std::max(blended_jump, std::abs(b.count[i] / leaves[i] - b.count[i - 1] / leaves[i - 1]));
      stepped_jump =
          std::max(stepped_jump, std::abs(s.count[i] / leaves[i] - s.count[i - 1] / leaves[i - 1]));
    }
  }
  // The whole: 300,000 leaves, at least 10 % of them kept, so well within 1 %.
  EXPECT_NEAR(blended_area / 300000.0, 1.0, 0.01);
  EXPECT_NEAR(stepped_area / 300000.0, 1.0, 0.01);
  // The fraction kept follows lambda + t: without the blend it steps by 0.7 between the strips
  // either side of x = 30; blended, lambda's slope (at most 0.7 / 15 per unit) over one strip
  // moves it by at most 0.14, plus the strips' counting noise (sd ~0.02).
  EXPECT_GT(stepped_jump, 0.6);
  EXPECT_LT(blended_jump, 0.7 / 15.0 * kWidth + 0.06);
}

// The occluder set of blended patches (occluders.h): each patch's far end, every element at the
// occluder level of its own blended lambda, keeps each strip's area like the kept set does, and
// never holds an element the kept set holds.
TEST(PatchBlend, OccludersKeepTheAreaAndStayOutOfTheKeptPrefixes) {
  const PatchedLeaves p = make_patched(300000);
  const PatchBlend blend = blend_of(p);
  const AggregateStatistics st = compute_statistics(p.prioritized);
  SimplifySettings settings;
  settings.depth_correction = false;
  const std::vector<PatchLevel> levels = {{0.5, 1.0}, {0.1, 1.0}, {0.3, 1.0}};
  const SimplifiedAggregate occluders =
      simplify_patch_occluders(view_of(p.prioritized), p.offsets, levels, st, settings, &blend);
  constexpr double kWidth = 3.0;
  constexpr size_t kStrips = 30;
  std::vector<double> leaves(kStrips, 0.0);
  for (size_t e = 0; e < p.prioritized.element_count(); ++e) {
    leaves[std::min(kStrips - 1, static_cast<size_t>(leaf_centre_x(p.prioritized, e) / kWidth))] +=
        1;
  }
  const Strips o = strips_of(occluders, kWidth, kStrips);
  double area = 0;
  for (size_t i = 0; i < kStrips; ++i) {
    // As for the kept set, with the occluders' own lambda, lambda (1 - sqrt(lambda)) >= 0.068
    // here (0.1 x 0.68): 4 of the relative spread sqrt((1 - l) / (l n)).
    const double l = 0.1 * (1.0 - std::sqrt(0.1));
    EXPECT_NEAR(o.area[i] / leaves[i], 1.0, 4.0 * std::sqrt((1.0 - l) / (l * leaves[i])))
        << "strip " << i;
    area += o.area[i];
  }
  EXPECT_NEAR(area / 300000.0, 1.0, 0.01);
  // Each patch's occluders come from its far end, past its kept prefix (read to its largest
  // neighbour's lambda).
  size_t far_ends = 0;
  for (size_t q = 0; q < levels.size(); ++q) {
    const size_t n = p.offsets[q + 1] - p.offsets[q];
    const size_t far_end = occluder_elements_read_up_to(n, patch_read_lambda(&blend, levels, q), 0.1);
    EXPECT_LE(far_end + TransitionBand(patch_read_lambda(&blend, levels, q), 0.1).elements_read(n), n);
    far_ends += far_end;
  }
  EXPECT_EQ(occluders.elements_read, far_ends);
  EXPECT_GT(occluders.elements_rendered, 0u);
}

TEST(PatchBlend, ExtremeLevelsAndPointsStayFiniteAndWithinTheirRange) {
  // Patches a billion elements could have (lambda down to 1/N = 1e-9) beside full detail, tiny
  // and huge boxes, points far outside or NaN: every blended level is a level between the
  // patches' own, never NaN.
  for (const float scale : {1e-20f, 1.f, 1e20f}) {
    const PatchBlend blend = make_patch_blend({{0, 0, 0}, {scale, 0, 0}, {2 * scale, 0, 0}},
                                              {{scale, scale, scale}, {2 * scale, scale, scale},
                                               {3 * scale, scale, scale}});
    const std::vector<PatchLevel> levels = {{1e-9, 1e-9}, {1.0, 1.0}, {1e-9, 0.5}};
    for (size_t p = 0; p < 3; ++p) {
      for (const float x : {0.f, 0.5f * scale, scale, 1.5f * scale, 3 * scale, 1e30f, -1e30f,
                            std::nanf("")}) {
        const float point[3] = {x, 0.5f * scale, 0.5f * scale};
        const PatchLevel l = blended_level(blend, levels, p, point);
        ASSERT_TRUE(l.lambda >= 1e-9 && l.lambda <= 1.0) << scale << " " << p << " " << x;
        ASSERT_TRUE(l.alpha >= 1e-9 && l.alpha <= 1.0) << scale << " " << p << " " << x;
      }
    }
  }
}

TEST(PatchBlend, EqualLevelsChangeNothingAndOnlyThePrefixIsRead) {
  PatchedLeaves p = make_patched();
  const PatchBlend blend = blend_of(p);
  const AggregateStatistics st = compute_statistics(p.prioritized);
  const std::vector<PatchLevel> same = {{0.3, 0.5}, {0.3, 0.5}, {0.3, 0.5}};
  const SimplifiedAggregate a =
      simplify_patches(view_of(p.prioritized), p.offsets, same, st, SimplifySettings{}, &blend);
  const SimplifiedAggregate b =
      simplify_patches(view_of(p.prioritized), p.offsets, same, st, SimplifySettings{});
  EXPECT_EQ(a.positions, b.positions);
  EXPECT_EQ(a.face_colors, b.face_colors);
  EXPECT_EQ(a.elements_read, b.elements_read);
  // The per-element path with every element at one level is the object-wide path, bit for bit.
  {
    SimplifySettings one;
    one.lambda = 0.3;
    one.alpha = 0.5;
    const AggregateView view = view_of(p.prioritized);
    SimplifiedAggregate whole, per_element;
    simplify_into(view, st, one, whole);
    simplify_into(view, st, one,
                  std::vector<DetailLevel>(TransitionBand(0.3, one.transition).elements_read(
                                               view.total_elements),
                                           {0.3, 0.5}),
                  per_element);
    EXPECT_EQ(whole.positions, per_element.positions);
    EXPECT_EQ(whole.indices, per_element.indices);
    EXPECT_EQ(whole.face_colors, per_element.face_colors);
    EXPECT_EQ(whole.elements_rendered, per_element.elements_rendered);
  }

  // Different levels: nothing past each slab's patch_read_lambda prefix may be touched.
  const std::vector<PatchLevel> levels = {{0.05, 1}, {0.5, 1}, {0.01, 1}};
  for (int q = 0; q < 3; ++q) {
    const size_t n = p.offsets[q + 1] - p.offsets[q];
    const size_t read = TransitionBand(patch_read_lambda(&blend, levels, q), 0.1).elements_read(n);
    for (uint32_t e = p.offsets[q] + static_cast<uint32_t>(read); e < p.offsets[q + 1]; ++e) {
      for (uint32_t v = p.prioritized.vertex_offsets[e]; v < p.prioritized.vertex_offsets[e + 1];
           ++v) {
        p.prioritized.positions[3 * size_t{v}] = std::nanf("");
      }
    }
  }
  const SimplifiedAggregate out =
      simplify_patches(view_of(p.prioritized), p.offsets, levels, st, SimplifySettings{}, &blend);
  for (float x : out.positions) ASSERT_TRUE(std::isfinite(x));
  EXPECT_EQ(out.elements_read, patch_elements_read(p.offsets, levels, 0.1, &blend));
  const PatchBlend two = make_patch_blend({{0, 0, 0}, {1, 0, 0}}, {{1, 1, 1}, {2, 1, 1}});
  EXPECT_THROW(
      simplify_patches(view_of(p.prioritized), p.offsets, levels, st, SimplifySettings{}, &two),
      std::invalid_argument);
}

}  // namespace
}  // namespace thicket::stochastic
