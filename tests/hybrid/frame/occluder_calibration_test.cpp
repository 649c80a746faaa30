// The occluder set's share measured per asset (hybrid/frame/occluder_calibration.h).
#include "hybrid/frame/occluder_calibration.h"

#include <gtest/gtest.h>

#include <cmath>

#include "hybrid/frame/prepared_object.h"
#include "stochastic/coverage_table.h"
#include "stochastic/occluders.h"

namespace thicket::hybrid {
namespace {

PreparedObject plant(uint32_t leaves, uint32_t per_twig) {
  ObjectDescription d;
  d.name = "plant";
  SagebrushSettings s;
  s.leaves = leaves;
  s.leaves_per_twig = per_twig;
  d.source = s;
  return prepare_object(d, 0, ClassificationSettings{});
}

TEST(OccluderCalibration, Debug) {
  for (uint32_t per_twig : {64u, 256u, 16u, 1u}) {
    PreparedObject o = plant(40000, per_twig);
    const std::vector<float> shares = measure_kept_shares(o.aggregate, o.statistics);
    printf("DEBUG per twig %u:", per_twig);
    for (double lambda : {0.3, 0.1, 0.03, 0.01}) {
      printf(" %g: %g (model %g)", lambda, stochastic::calibrated_share(shares, lambda), std::sqrt(lambda));
    }
    printf("\n");
  }
}

}  // namespace
}  // namespace thicket::hybrid
