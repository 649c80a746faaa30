// The occluder set's share measured per asset (hybrid/frame/occluder_calibration.h) against what
// renders of the same plants showed (bench/fidelity-causes.md).
#include "hybrid/frame/occluder_calibration.h"

#include <gtest/gtest.h>

#include <cmath>

#include "hybrid/frame/prepared_object.h"
#include "stochastic/coverage_table.h"
#include "stochastic/occluders.h"

namespace thicket::hybrid {
namespace {

std::vector<float> shares_of(uint32_t leaves, uint32_t per_twig) {
  ObjectDescription d;
  d.name = "plant";
  SagebrushSettings s;
  s.leaves = leaves;
  s.leaves_per_twig = per_twig;
  d.source = s;
  const PreparedObject o = prepare_object(d, 0, ClassificationSettings{});
  return measure_kept_shares(o.aggregate, o.statistics);
}

TEST(OccluderCalibration, FollowsTheClumpingTheRendersShowed) {
  // Renders of the demo plant's twigs of 64 fitted the model's sqrt(lambda): the probe must
  // find it too (0.35 measured at lambda 0.1, 0.32 the model; 0.15 allows for the probe's
  // isotropic views against the renders' three lights). Leaves in dense twigs of 256 came out
  // nearly unbiased with their kept set alone and far too dark with the model's share: the probe
  // must give them clearly more of the kept set (measured 0.58 and 0.44 at lambda 0.1 and 0.03,
  // against 0.35 and 0 for twigs of 64).
  const std::vector<float> demo = shares_of(40000, 64), dense = shares_of(40000, 256);
  ASSERT_EQ(demo.size(), size_t(stochastic::kCoverageLevels));
  ASSERT_EQ(dense.size(), size_t(stochastic::kCoverageLevels));
  for (const std::vector<float>* t : {&demo, &dense}) {
    for (float share : *t) {
      EXPECT_GE(share, 0.f);
      EXPECT_LE(share, 1.f);
    }
  }
  EXPECT_NEAR(stochastic::calibrated_share(demo, 0.1), std::sqrt(0.1), 0.15);
  for (double lambda : {0.1, 0.03}) {
    EXPECT_GT(stochastic::calibrated_share(dense, lambda),
              stochastic::calibrated_share(demo, lambda) + 0.1)
        << lambda;
  }
  // The same asset, the same shares: the probe's rays are a hash of their index.
  EXPECT_EQ(shares_of(40000, 64), demo);
}

}  // namespace
}  // namespace thicket::hybrid
