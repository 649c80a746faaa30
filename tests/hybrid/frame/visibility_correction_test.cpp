// The escape weights through the frame pipeline (SimplificationSettings::visibility_correction,
// hybrid/frame/escape_calibration.h): the simplified plant's brightening under shadow and sky
// rays is what they remove, camera rays see exactly what they saw, and the key is refused with
// the occluders, which correct the same brightening another way.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "../small_scene.h"
#include "hybrid/frame/pipeline.h"
#include "hybrid/frame/simplify_object.h"
#include "hybrid/frame/stats_json.h"
#include "hybrid/input_error.h"
#include "stochastic/coverage_table.h"

namespace thicket::hybrid {
namespace {

// A plant dense enough for its kept leaves to brighten (40,000 leaves in twigs of 64) on the
// small demo terrain, close up, every aggregate kept to lambda 0.1, in priority order `order`.
// The silhouette factor (simplification.coverage) is on, as by default.
SceneDescription plant_scene(bool correction, uint64_t order = 1) {
  SceneDescription s = thicket::test::small_demo_scene(4.0);
  s.objects = {s.objects[0], s.objects[2]};
  s.objects[0].get<SagebrushSettings>()->leaves = 40000;
  s.objects[0].order_seed = order;
  s.camera.width = 64;
  s.camera.height = 64;
  s.render.samples_per_axis = 4;
  s.simplification.lambda_override = 0.1;
  s.simplification.coverage = true;
  s.simplification.visibility_correction = correction;
  return s;
}

// The relative difference of `f`'s luminance from `full`'s (the unsimplified frame) summed over
// the pixels that show the plant (object id 0) in either, as the fidelity suite measures it
// (bench/suites/fidelity.cpp). Not over `full`'s plant pixels alone: the kept leaves are a random
// subset whose cover of each pixel regresses to the mean, so within the pixels the whole plant
// covers most they cover less (and show more of the brighter ground behind) while they stand out
// around it; that alone made a simplified plant whose silhouette and light were right come out
// +4 to +9 % bright there (bench/fidelity-causes.md, "The silhouette factor by default").
double plant_bias(const FrameResult& f, const FrameResult& full) {
  double sum = 0, reference = 0;
  for (size_t p = 0; p < f.image.object_id.size(); ++p) {
    if (f.image.object_id[p] != 0 && full.image.object_id[p] != 0) continue;
    auto luminance = [p](const FrameResult& r) {
      const float* c = &r.image.rgb[3 * p];
      return 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
    };
    sum += luminance(f), reference += luminance(full);
  }
  return reference > 0 ? sum / reference - 1.0 : 0.0;
}

TEST(VisibilityCorrection, TheKeptLeavesAreLitAsTheWholePlantIs) {
  // Over four priority orders: one order's kept leaves are a random subset whose silhouette from
  // one camera scatters by 1-3 % (and the mean luminance with it); what the weights and the
  // silhouette factor promise is the mean over orders.
  constexpr int kOrders = 4;
  double bias_without = 0, bias_with = 0;
  for (uint64_t order = 1; order <= kOrders; ++order) {
    SceneDescription on = plant_scene(true, order), off = plant_scene(false, order);
    std::vector<PreparedObject> objects = prepare_scene(on);
    ASSERT_EQ(objects[0].statistics.escape_weights.size(),
              size_t(stochastic::kCoverageLevels * render::kEscapeBins));
    EXPECT_FALSE(objects[0].statistics.group_coverage_factors.empty());  // measured for it
    EXPECT_TRUE(objects[1].statistics.escape_weights.empty());  // the terrain has no aggregate
    const FrameResult full = render_frame(objects, off, false);
    const FrameResult without = render_frame(objects, off, true);
    const FrameResult with = render_frame(objects, on, true);
    ASSERT_TRUE(with.plans.at(0).aggregate->visibility_corrected);
    EXPECT_FALSE(without.plans.at(0).aggregate->visibility_corrected);
    EXPECT_TRUE(to_json(with).dump().find("\"visibility_corrected\":true") != std::string::npos);
    // Camera rays hit what they hit without the weights.
    EXPECT_EQ(with.image.object_id, without.image.object_id);
    EXPECT_EQ(with.image.alpha, without.image.alpha);
    EXPECT_EQ(with.image.depth, without.image.depth);
    bias_without += plant_bias(without, full) / kOrders;
    bias_with += plant_bias(with, full) / kOrders;
  }
  // Measured: +7.8 % without the weights and +1.1 % with them (orders +2.1 / -0.2 / -0.1 /
  // +2.7 %; 16 spp, the same sampling seed for all three frames). The weights must remove at
  // least two thirds of the brightening.
  EXPECT_GT(bias_without, 0.02) << "the brightening the weights are for";
  EXPECT_LT(std::abs(bias_with), bias_without / 3) << bias_without << " -> " << bias_with;
}

// The same for hair grown in patches: a furball's coat, every patch kept to lambda 0.1, probed as
// the renderer's ribbons.
TEST(VisibilityCorrection, TheKeptHairIsLitAsTheWholeCoatIs) {
  auto coat = [](bool correction) {
    SceneDescription s = plant_scene(correction);
    FurballSettings f;
    f.hairs = 12000;
    f.hair_width = 0.004f;
    f.rings = 3;
    f.segments = 4;
    s.objects[0].source = f;
    s.objects[0].name = "furball";
    s.simplification.visibility_correction_curves = correction;
    return s;
  };
  SceneDescription on = coat(true), off = coat(false);
  {
    // Curves alone are corrected only when asked for (visibility_correction_curves): by
    // default the coat is neither probed at import nor corrected in the frame.
    SceneDescription by_default = coat(true);
    by_default.simplification.visibility_correction_curves = false;
    std::vector<PreparedObject> plain = prepare_scene(by_default);
    EXPECT_TRUE(plain[0].statistics.escape_weights.empty());
    EXPECT_FALSE(render_frame(plain, by_default, true).plans.at(0).aggregate->visibility_corrected);
  }
  std::vector<PreparedObject> objects = prepare_scene(on);
  ASSERT_GT(objects[0].patch_count(), 1u);
  ASSERT_FALSE(objects[0].statistics.escape_weights.empty());
  const FrameResult full = render_frame(objects, off, false);
  const FrameResult without = render_frame(objects, off, true);
  const FrameResult with = render_frame(objects, on, true);
  ASSERT_TRUE(with.plans.at(0).aggregate->visibility_corrected);
  const double bias_without = plant_bias(without, full);
  const double bias_with = plant_bias(with, full);
  // Measured: +18.0 % without the weights, +7.2 % with them (+20.2 / +9.1 % over the
  // unsimplified frame's pixels alone): hair is only about half corrected
  // (bench/fidelity-causes.md), so what this holds is that the weights remove a large share of
  // the brightening, and never turn it into a darkening.
  EXPECT_GT(bias_without, 0.05) << "the brightening the weights are for";
  EXPECT_LT(bias_with, 0.7 * bias_without) << bias_without << " -> " << bias_with;
  EXPECT_GT(bias_with, -0.01) << bias_without << " -> " << bias_with;
}

TEST(VisibilityCorrection, AFrameWithoutSecondaryRaysIsTheUncorrectedOne) {
  // Without shadow and sky rays the weights have nothing to weight: the frame is the uncorrected
  // one.
  SceneDescription on = plant_scene(true), off = plant_scene(false);
  on.render.shadows = off.render.shadows = false;
  on.render.sky_samples = off.render.sky_samples = 0;
  std::vector<PreparedObject> objects = prepare_scene(on);
  const FrameResult a = render_frame(objects, on, true), b = render_frame(objects, off, true);
  EXPECT_FALSE(a.plans.at(0).aggregate->visibility_corrected);
  EXPECT_EQ(a.image.rgb, b.image.rgb);
}

// On by default, with the silhouette factor; a section that asks for the occluders without
// naming the key means the occluders alone, at the scene's level or an object's, and one that
// turns the weights off without naming coverage means the silhouette factor off too.
TEST(VisibilityCorrection, OnByDefaultAndOffWhereASectionAsksForTheOccludersAlone) {
  const std::string path = ::testing::TempDir() + "/visibility_default.json";
  auto load = [&](const std::string& scene_section, const std::string& object_section) {
    std::ofstream(path) << R"({"objects": [{"name": "plant", "generator": {"type": "sagebrush",
      "leaves": 100})" + object_section + "}]" + scene_section + "}";
    return load_scene(path);
  };
  const SceneDescription plain = load("", "");
  EXPECT_TRUE(plain.simplification.visibility_correction);
  EXPECT_FALSE(plain.simplification.visibility_correction_curves);
  EXPECT_FALSE(plain.simplification.occluders);
  EXPECT_TRUE(plain.simplification.coverage);
  EXPECT_FALSE(plain.simplification.coverage_curves);
  EXPECT_TRUE(uses_coverage(plain.simplification, true));    // leaves and cards
  EXPECT_FALSE(uses_coverage(plain.simplification, false));  // curves alone
  const SceneDescription occluded = load(R"(, "simplification": {"occluders": true})", "");
  EXPECT_TRUE(occluded.simplification.occluders);
  EXPECT_FALSE(occluded.simplification.visibility_correction);
  EXPECT_FALSE(occluded.simplification.coverage);
  const SceneDescription own = load("", R"(, "simplification": {"occluders": true})");
  EXPECT_TRUE(own.simplification.visibility_correction);  // the scene's
  EXPECT_TRUE(own.simplification.coverage);
  ASSERT_TRUE(own.objects[0].simplification.has_value());
  EXPECT_TRUE(own.objects[0].simplification->occluders);
  EXPECT_FALSE(own.objects[0].simplification->visibility_correction);
  EXPECT_FALSE(own.objects[0].simplification->coverage);
  const SceneDescription off =
      load(R"(, "simplification": {"occluders": false, "visibility_correction": false})", "");
  EXPECT_FALSE(off.simplification.visibility_correction);
  EXPECT_FALSE(off.simplification.coverage);
  const SceneDescription named = load(
      R"(, "simplification": {"occluders": true, "coverage": true})", "");
  EXPECT_FALSE(named.simplification.visibility_correction);
  EXPECT_TRUE(named.simplification.coverage);
  const SceneDescription occluders_off = load(R"(, "simplification": {"occluders": false})", "");
  EXPECT_TRUE(occluders_off.simplification.visibility_correction);
  EXPECT_TRUE(occluders_off.simplification.coverage);
}

TEST(VisibilityCorrection, RefusedWithTheOccluders) {
  const std::string path = ::testing::TempDir() + "/visibility_and_occluders.json";
  std::ofstream(path) << R"({"objects": [{"name": "plant", "generator": {"type": "sagebrush",
    "leaves": 100}}], "simplification": {"occluders": true, "visibility_correction": true}})";
  try {
    load_scene(path);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find("visibility_correction"), std::string::npos) << what;
    EXPECT_NE(what.find("occluders"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace thicket::hybrid
