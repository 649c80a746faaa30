// The occluder set (occluders.h): its level, its disjointness from the kept prefix, the area it
// keeps, what it reads, and its per-element form for patches.
#include "stochastic/occluders.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "stochastic/coverage_table.h"
#include "stochastic/element_file.h"
#include "stochastic/priority_order.h"
#include "stochastic/statistics.h"
#include "stochastic/transition.h"
#include "test_aggregates.h"

namespace thicket::stochastic {
namespace {

using testing::make_square_leaves;

// Area of z = const triangles (the square leaves).
double total_area(const SimplifiedAggregate& s) {
  return testing::total_area_in_z_planes(s.positions, s.indices);
}

TEST(OccluderLevel, IndependentShareAndOccludersInProportionWhileTheyFit) {
  // While the far end has room (t = 0.1: lambda (1 - sqrt(lambda)) + t' beside lambda + t), a
  // share 1 - sqrt(lambda) of the secondary rays sees occluders kept at lambda times that share.
  for (double lambda : {1e-6, 0.01, 0.05, 0.1, 0.25, 0.4, 0.5}) {
    const OccluderLevel level = occluder_level(lambda, 0.1);
    EXPECT_NEAR(level.weight, 1.0 - std::sqrt(lambda), 1e-15) << lambda;
    EXPECT_NEAR(level.lambda, lambda * level.weight, 1e-15) << lambda;
  }
  // Lambda 0.8: the kept band ends at 0.9, leaving room for an occluder band to 0.1, lambda
  // 0.05: the share shrinks to 0.05 / 0.8 (from 1 - sqrt(0.8) = 0.106).
  EXPECT_NEAR(occluder_level(0.8, 0.1).weight, 0.05 / 0.8, 1e-12);
  EXPECT_NEAR(occluder_level(0.8, 0.1).lambda, 0.05, 1e-12);
  // Where the kept band reaches the end of the order there is no room, and at lambda = 1
  // nothing is simplified: no occluders.
  for (double lambda : {0.9, 0.95, 1.0}) EXPECT_EQ(occluder_level(lambda, 0.1).weight, 0.0);
  // A larger room lambda (a patch's neighbour) leaves less room.
  EXPECT_LT(occluder_level(0.3, 0.1, 0.85).lambda, occluder_level(0.3, 0.1).lambda);
}

TEST(OccluderLevel, AMeasuredShareReplacesTheModels) {
  // Without a table the share is the model's sqrt(lambda); with one it is the table's, and the
  // occluders take the rest of the rays (and as many elements, in proportion) where they fit.
  EXPECT_DOUBLE_EQ(calibrated_share({}, 0.09), 0.3);
  std::vector<float> table(kCoverageLevels, 0.5f);
  table[5] = 0.0f;  // lambda 2^-3 = 0.125: every secondary ray on the occluders
  EXPECT_FLOAT_EQ(float(calibrated_share(table, 0.125)), 0.0f);
  EXPECT_FLOAT_EQ(float(calibrated_share(table, coverage_level_lambda(9))), 0.5f);
  EXPECT_DOUBLE_EQ(calibrated_share(table, 1.0), 1.0);
  const OccluderLevel all = occluder_level(0.1, 0.1, 0.0, 0.0);
  EXPECT_DOUBLE_EQ(all.weight, 1.0);
  EXPECT_DOUBLE_EQ(all.lambda, 0.1);
  const OccluderLevel half = occluder_level(0.1, 0.1, 0.0, 0.5);
  EXPECT_DOUBLE_EQ(half.weight, 0.5);
  EXPECT_DOUBLE_EQ(half.lambda, 0.05);
  EXPECT_EQ(occluder_level(0.1, 0.1, 0.0, 1.0).weight, 0.0);  // the kept set for every ray
  EXPECT_DOUBLE_EQ(occluder_level(0.1, 0.1).weight, 1.0 - std::sqrt(0.1));  // the model
  // The elements read follow the share.
  EXPECT_GT(occluder_elements_read(10000, 0.1, 0.1, 0.0),
            occluder_elements_read(10000, 0.1, 0.1, 0.5));
}

TEST(OccluderLevel, ContinuousInLambdaSoADollyNeverPops) {
  // The share of secondary rays and the occluders' lambda change by at most a small multiple
  // of the step in lambda (no jump where the blend starts or ends).
  for (double transition : {0.0, 0.05, 0.1, 0.3}) {
    OccluderLevel previous = occluder_level(1e-4, transition);
    for (double lambda = 2e-4; lambda <= 1.0; lambda += 1e-4) {
      const OccluderLevel level = occluder_level(lambda, transition);
      // 1 - sqrt(lambda) is steep near 0 but continuous; room / lambda has slope below 20
      // where it is the smaller (room falls at slope 1 or 2, lambda >= 0.1 there).
      const double step = std::sqrt(lambda) - std::sqrt(lambda - 1e-4) + 20.0 * 1e-4 + 1e-12;
      EXPECT_LE(std::abs(level.weight - previous.weight), step) << lambda << " t " << transition;
      if (level.weight > 0 && previous.weight > 0) {
        EXPECT_NEAR(level.lambda, previous.lambda, 1e-3) << lambda << " t " << transition;
      }
      previous = level;
    }
  }
}

TEST(OccluderLevel, NeverOverlapsTheKeptBand) {
  for (size_t n : {size_t{1}, size_t{7}, size_t{100}, size_t{12345}}) {
    for (double lambda = 1e-3; lambda <= 1.0; lambda += 1e-3) {
      for (double transition : {0.0, 0.1, 0.5}) {
        const size_t kept = TransitionBand(lambda, transition).elements_read(n);
        EXPECT_LE(kept + occluder_elements_read(n, lambda, transition), n)
            << n << " " << lambda << " " << transition;
        EXPECT_LE(kept + occluder_elements_read_up_to(n, lambda, transition), n);
        // The bound holds the occluder band of every element kept at most at lambda.
        if (!(occluder_level(lambda, transition).weight > 0)) continue;
        for (double own : {lambda / 3, lambda / 2, lambda}) {
          const OccluderLevel level = occluder_level(own, transition);
          ASSERT_GT(level.weight, 0.0) << own;
          const size_t needed =
              std::min(TransitionBand(level.lambda, transition).elements_read(n), n - kept);
          EXPECT_LE(needed, occluder_elements_read_up_to(n, lambda, transition))
              << n << " " << lambda << " own " << own;
        }
      }
    }
  }
}

TEST(Occluders, DisjointFromTheKeptSetAndAreaPreserved) {
  // Each leaf at its own place: the output's leaf centres tell which elements it holds.
  const size_t n = 20000;
  const Aggregate leaves = reorder(make_square_leaves(n, 3), random_priority_order(n, 9));
  const AggregateStatistics st = compute_statistics(leaves);
  SimplifySettings settings;
  settings.depth_correction = false;  // Eq 3: area exactly preserved by the band
  for (double lambda : {0.01, 0.1, 0.3, 0.4, 0.7}) {
    settings.lambda = lambda;
    SimplifiedAggregate occluders;
    simplify_occluders_into(view_of(leaves), st, settings, occluders);
    const size_t kept = TransitionBand(lambda, 0.1).elements_read(n);
    const size_t read = occluder_elements_read(n, lambda, 0.1);
    EXPECT_EQ(occluders.elements_read, read);
    EXPECT_LE(kept + read, n);
    // Midpoint sums of the mirrored band: the same area as the kept set's (Eq 3), to the same
    // 1/(lambda N) discretisation and float rounding as Simplify.TotalAreaPreservedForEveryLambda.
    const double occluder_lambda = occluder_level(lambda, 0.1).lambda;
    EXPECT_NEAR(total_area(occluders) / double(n), 1.0, 2.0 / (occluder_lambda * n) + 1e-3)
        << lambda;
    // Every leaf of the output comes from the far end [n - read, n), none from the kept prefix:
    // its centre (the scaling's fixed point, up to float rounding) is a far-end leaf's.
    std::multimap<float, std::pair<float, size_t>> by_x;  // centre x -> (centre y, element)
    auto centre = [](const float* p) { return std::pair{0.5f * (p[0] + p[6]), 0.5f * (p[1] + p[7])}; };
    for (size_t e = 0; e < n; ++e) {
      const auto [x, y] = centre(&leaves.positions[3 * size_t{leaves.vertex_offsets[e]}]);
      by_x.emplace(x, std::pair{y, e});
    }
    for (size_t v = 0; v < occluders.positions.size(); v += 12) {
      const auto [x, y] = centre(&occluders.positions[v]);
      size_t found = n;
      for (auto it = by_x.lower_bound(x - 1e-3f); it != by_x.end() && it->first <= x + 1e-3f; ++it) {
        if (std::abs(it->second.first - y) <= 1e-3f) found = it->second.second;
      }
      ASSERT_LT(found, n) << lambda;
      ASSERT_GE(found, n - read) << lambda;
      ASSERT_GE(found, kept) << lambda;
    }
    EXPECT_EQ(occluders.positions.size() / 12, occluders.elements_rendered);
    // No ray shades an occluder: no Eq 13, no colours.
    EXPECT_TRUE(occluders.face_colors.empty());
    EXPECT_EQ(occluders.indices.size(), 6 * occluders.elements_rendered);
  }
}

TEST(Occluders, TheLastElementIsTheOccludersFirst) {
  // Mirrored band: element N - 1 sits at x = 0.5 / N of the occluders' order and gets sMax.
  const size_t n = 1000;
  const Aggregate leaves = make_square_leaves(n, 5);
  const AggregateStatistics st = compute_statistics(leaves);
  SimplifySettings settings;
  settings.depth_correction = false;
  settings.lambda = 0.25;
  SimplifiedAggregate occluders;
  simplify_occluders_into(view_of(leaves), st, settings, occluders);
  // The last element's leaf is written last; its area is sMax = 1/lambda_o times its unit area,
  // lambda_o = 0.25 (1 - sqrt(0.25)) = 0.125.
  SimplifiedAggregate last;
  last.positions.assign(occluders.positions.end() - 12, occluders.positions.end());
  last.indices = {0, 1, 2, 0, 2, 3};
  EXPECT_NEAR(total_area(last), 1.0 / 0.125, 1e-3);
}

TEST(Occluders, PerElementLevelsMatchTheUniformOnes) {
  const size_t n = 5000;
  const Aggregate leaves = reorder(make_square_leaves(n, 6), random_priority_order(n, 2));
  const AggregateStatistics st = compute_statistics(leaves);
  SimplifySettings settings;
  settings.lambda = 0.2;
  SimplifiedAggregate uniform, per_element;
  simplify_occluders_into(view_of(leaves), st, settings, uniform);
  const size_t read = occluder_elements_read(n, 0.2, settings.transition);
  std::vector<DetailLevel> levels(read, DetailLevel{0.2, settings.alpha});
  simplify_occluders_into(view_of(leaves), st, settings, levels, 0.2, per_element);
  EXPECT_EQ(per_element.positions, uniform.positions);
  EXPECT_EQ(per_element.indices, uniform.indices);
  EXPECT_EQ(per_element.elements_rendered, uniform.elements_rendered);
  // An element whose own lambda leaves no room for occluders is left out.
  levels.assign(read, DetailLevel{0.9, 1.0});
  simplify_occluders_into(view_of(leaves), st, settings, levels, 0.2, per_element);
  EXPECT_EQ(per_element.elements_rendered, 0u);
}

TEST(Occluders, AnElementFileReadsOnlyItsPrefixAndItsFarEnd) {
  const size_t n = 64 * 1024;
  const Aggregate leaves = reorder(make_square_leaves(n, 7), random_priority_order(n, 1));
  const std::string path = ::testing::TempDir() + "/occluders_far_end.thkel";
  ElementFileSettings file_settings;
  file_settings.chunk_elements = 1024;
  write_element_file(path, leaves, compute_statistics(leaves), file_settings);
  ElementFile file(path);
  const double lambda = 0.05, t = 0.1;
  file.prefix_for(lambda, t);
  const AggregateView far_end = file.occluders_for(lambda, t);
  const size_t kept = TransitionBand(lambda, t).elements_read(n);
  const size_t read = occluder_elements_read(n, lambda, t);
  EXPECT_EQ(far_end.first, n - read);
  EXPECT_EQ(far_end.available, n);
  // Whole chunks of 1024 around each range, nothing of the middle.
  const size_t chunks = (kept + 1023) / 1024 + (read + 1023) / 1024 + ((n - read) % 1024 ? 1 : 0);
  EXPECT_LE(file.counters().elements_verified, chunks * 1024);
  EXPECT_LT(file.counters().elements_verified, n / 4);
  // The far end simplified from the file equals the one from memory.
  SimplifySettings settings;
  settings.lambda = lambda;
  SimplifiedAggregate from_file, from_memory;
  simplify_occluders_into(far_end, file.statistics(), settings, from_file);
  simplify_occluders_into(view_of(leaves), compute_statistics(leaves), settings, from_memory);
  EXPECT_EQ(from_file.positions, from_memory.positions);
  EXPECT_EQ(from_file.indices, from_memory.indices);
  // A view of the prefix alone does not hold the far end.
  EXPECT_THROW(simplify_occluders_into(file.prefix(kept), file.statistics(), settings, from_file),
               std::invalid_argument);
}

}  // namespace
}  // namespace thicket::stochastic
