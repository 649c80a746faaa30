// The escape weights through the frame pipeline (SimplificationSettings::visibility_correction,
// hybrid/frame/escape_calibration.h): the simplified plant's brightening under shadow and sky
// rays is what they remove, camera rays see exactly what they saw, and the key is refused with
// the occluders, which correct the same brightening another way.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "../small_scene.h"
#include "hybrid/frame/pipeline.h"
#include "hybrid/frame/stats_json.h"
#include "hybrid/input_error.h"
#include "stochastic/coverage_table.h"

namespace thicket::hybrid {
namespace {

// A plant dense enough for its kept leaves to brighten (40,000 leaves in twigs of 64) on the
// small demo terrain, close up, every aggregate kept to lambda 0.1.
SceneDescription plant_scene(bool correction) {
  SceneDescription s = thicket::test::small_demo_scene(4.0);
  s.objects = {s.objects[0], s.objects[2]};
  s.objects[0].get<SagebrushSettings>()->leaves = 40000;
  s.camera.width = 64;
  s.camera.height = 64;
  s.render.samples_per_axis = 4;
  s.simplification.lambda_override = 0.1;
  s.simplification.visibility_correction = correction;
  return s;
}

// Mean luminance over the pixels that show the plant (object id 0) in `f`, with the mask of
// `mask_from` (the unsimplified frame), so that every frame is averaged over the same pixels.
double plant_luminance(const FrameResult& f, const FrameResult& mask_from) {
  double sum = 0;
  size_t n = 0;
  for (size_t p = 0; p < f.image.object_id.size(); ++p) {
    if (mask_from.image.object_id[p] != 0) continue;
    const float* c = &f.image.rgb[3 * p];
    sum += 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
    ++n;
  }
  return n > 0 ? sum / double(n) : 0.0;
}

TEST(VisibilityCorrection, TheKeptLeavesAreLitAsTheWholePlantIs) {
  SceneDescription on = plant_scene(true), off = plant_scene(false);
  std::vector<PreparedObject> objects = prepare_scene(on);
  ASSERT_EQ(objects[0].statistics.escape_weights.size(),
            size_t(stochastic::kCoverageLevels * render::kEscapeBins));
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
  const double reference = plant_luminance(full, full);
  const double bias_without = plant_luminance(without, full) / reference - 1.0;
  const double bias_with = plant_luminance(with, full) / reference - 1.0;
  // Measured: +5.9 % without the weights and +0.25 % with them (16 spp, the same sampling seed
  // for all three). The weights must remove at least two thirds of the brightening.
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
  const double reference = plant_luminance(full, full);
  const double bias_without = plant_luminance(without, full) / reference - 1.0;
  const double bias_with = plant_luminance(with, full) / reference - 1.0;
  // Measured: +20.2 % without the weights, +9.1 % with them: hair is only about half corrected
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

// On by default; a section that asks for the occluders without naming the key means the
// occluders alone, at the scene's level or an object's.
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
  const SceneDescription occluded = load(R"(, "simplification": {"occluders": true})", "");
  EXPECT_TRUE(occluded.simplification.occluders);
  EXPECT_FALSE(occluded.simplification.visibility_correction);
  const SceneDescription own = load("", R"(, "simplification": {"occluders": true})");
  EXPECT_TRUE(own.simplification.visibility_correction);  // the scene's
  ASSERT_TRUE(own.objects[0].simplification.has_value());
  EXPECT_TRUE(own.objects[0].simplification->occluders);
  EXPECT_FALSE(own.objects[0].simplification->visibility_correction);
  const SceneDescription off =
      load(R"(, "simplification": {"occluders": false, "visibility_correction": false})", "");
  EXPECT_FALSE(off.simplification.visibility_correction);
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
