// Comparison render test: the demo plant far away, simplified against unsimplified with the same
// seed. The simplified image must stay close to the reference over the plant, and dropping the
// paper's area and contrast corrections must make it measurably worse.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "bench/demo.h"
#include "hybrid/frame/pipeline.h"
#include "hybrid/frame/prepared_object.h"
#include "render/compare.h"

namespace thicket::hybrid {
namespace {

class FarPlant : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scene_ = new SceneDescription(bench::demo_scene(10.0));
    scene_->objects.resize(1);  // the plant alone against the sky
    scene_->camera.width = 160;
    scene_->camera.height = 120;
    // 8x8 samples: k_max = 64, so pixels average many leaves and contrast correction has work
    // to do (Eq 23); the plant is ~40 px across, at b ~ 0.26.
    scene_->render.samples_per_axis = 8;
    objects_ = new std::vector<PreparedObject>(prepare_scene(*scene_));
    reference_ = new FrameResult(render_frame(*objects_, *scene_, false));
  }
  static void TearDownTestSuite() {
    delete reference_;
    delete objects_;
    delete scene_;
  }

  // Compares with the reference over the pixels that show the plant in either image.
  static render::Comparison against_reference(const FrameResult& f) {
    std::vector<uint8_t> mask(f.image.object_id.size());
    for (size_t i = 0; i < mask.size(); ++i) {
      mask[i] = f.image.object_id[i] == 0 || reference_->image.object_id[i] == 0;
    }
    return render::compare(reference_->image, f.image, &mask);
  }
  static FrameResult simplified(bool area, bool contrast) {
    SceneDescription s = *scene_;
    s.simplification.area = area;
    s.simplification.depth = area;
    s.simplification.contrast = contrast;
    return render_frame(*objects_, s, true);
  }
  // The largest per-channel difference of the plant's mean colour, relative to the reference.
  static double relative_mean_error(const render::Comparison& c) {
    double e = 0;
    for (const auto& ch : c.channels) e = std::max(e, std::abs(ch.mean_b - ch.mean_a) / ch.mean_a);
    return e;
  }

  static SceneDescription* scene_;
  static std::vector<PreparedObject>* objects_;
  static FrameResult* reference_;
};
SceneDescription* FarPlant::scene_ = nullptr;
std::vector<PreparedObject>* FarPlant::objects_ = nullptr;
FrameResult* FarPlant::reference_ = nullptr;

TEST_F(FarPlant, CorrectionsKeepThePlantsLook) {
  const FrameResult corrected_frame = simplified(true, true);
  const AggregatePlan& plan = *corrected_frame.plans[0].aggregate;
  ASSERT_TRUE(plan.simplified);
  ASSERT_LT(plan.lambda, 0.4);  // a real simplification: most leaves excluded
  ASSERT_LT(plan.elements_rendered, 0.5 * plan.elements);

  const render::Comparison corrected = against_reference(corrected_frame);
  const render::Comparison subset = against_reference(simplified(false, false));
  const render::Comparison area_only = against_reference(simplified(true, false));
  // The renderer's own noise: the unsimplified plant rendered with another seed.
  SceneDescription other_seed = *scene_;
  other_seed.render.seed = 99;
  const render::Comparison noise = against_reference(render_frame(*objects_, other_seed, false));
  ASSERT_GT(corrected.pixels, 400u);  // enough plant pixels for the statistics below

  for (const auto& [name, c] : {std::pair{"corrected", corrected}, {"subset only", subset},
                                {"area only", area_only}, {"other seed", noise}}) {
    std::printf("%-12s rmse %.4f  relative mean error %.4f  (%zu pixels)\n", name, c.rmse,
                relative_mean_error(c), c.pixels);
  }
  // A simplified plant is another random subset of its leaves, so its pixels differ from the
  // reference at least as much as another sample of the reference does, plus the residual bias of
  // the corrections; measured 1.4x the noise floor here. 2x leaves room for legitimate changes to
  // shading or sampling, and still fails if either correction breaks (subset only: 4x).
  EXPECT_LT(corrected.rmse, 2.0 * noise.rmse);
  // Area correction keeps the coverage, hence the mean: measured within 4 % per channel (the
  // enlarged leaves self-shadow a little less). Without it sky shows through: 30 % and more.
  EXPECT_LT(relative_mean_error(corrected), 0.06);
  EXPECT_GT(relative_mean_error(subset), 5.0 * relative_mean_error(corrected));
  EXPECT_GT(subset.rmse, 2.0 * corrected.rmse);
  // Contrast correction pulls the fewer, larger leaves' colours toward their group means; it
  // must bring the image closer to the reference, not further (measured 0.0246 against 0.0254;
  // the renders are deterministic, so this is not noise-limited).
  EXPECT_LE(corrected.rmse, area_only.rmse);
}

}  // namespace
}  // namespace thicket::hybrid
