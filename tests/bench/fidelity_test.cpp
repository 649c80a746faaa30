// The `fidelity` suite (bench/suites/fidelity.h): its metrics on hand-made images with known
// answers, and a tiny run of the whole suite (1,500 leaves, blades and hairs; two b values, two
// lights, two order seeds) checked for what would be false if the measurement were wrong.
#include "bench/suites/fidelity.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "bench/bench.h"
#include "bench/runner.h"
#include "hybrid/frame/pipeline.h"
#include "hybrid/frame/prepared_object.h"
#include "render/image.h"

namespace thicket::bench {
namespace {

// A w x 1 image of one colour, every pixel the given object id and alpha.
render::Image flat(int w, float value, uint32_t id, float alpha = 1.f) {
  render::Image image;
  image.width = w, image.height = 1;
  image.rgb.assign(3 * size_t(w), value);
  image.alpha.assign(size_t(w), alpha);
  image.depth.assign(size_t(w), 1.f);
  image.object_id.assign(size_t(w), id);
  image.lambda.assign(size_t(w), 1.f);
  return image;
}

TEST(FidelityMetrics, AnImageAgainstItselfDiffersByExactlyNothing) {
  // Pixels: [object object ground ground], the ground's second pixel in shadow.
  render::Image ref = flat(4, 0.2f, 0);
  ref.object_id[2] = ref.object_id[3] = 1;
  ref.rgb[3 * 3] = ref.rgb[3 * 3 + 1] = ref.rgb[3 * 3 + 2] = 0.1f;
  const render::Image ground = flat(4, 0.2f, 0);  // unshadowed: 0.2 everywhere
  const FidelityImages in{&ref, &ref, &ref, &ref, &ground, 0, 1};
  const FidelityMetrics m = fidelity_metrics(in);
  EXPECT_EQ(m.object_pixels, 2u);
  EXPECT_EQ(m.luminance, 0.0);
  EXPECT_EQ(m.rgb[0], 0.0);
  EXPECT_EQ(m.coverage, 0.0);
  EXPECT_EQ(m.rmse, 0.0);
  EXPECT_EQ(m.shadow_pixels, 1u);  // pixel 3: 0.1 < 0.95 x 0.2; pixel 2 is not darker
  EXPECT_EQ(m.shadow, 0.0);
  EXPECT_EQ(m.covered_reference, 2.0);  // alpha 1 on the two object pixels
}

TEST(FidelityMetrics, KnownDifferences) {
  // Object pixels 0 and 1: reference 0.2 and 0.4 (grey), candidate 0.3 and 0.3: the mean is
  // the same, the contrast gone. Ground pixel 3 in shadow: 0.1 in the reference, 0.15 in the
  // candidate (+50 %). Coverage alone: 2 x 0.5 against 2 x 0.6 (+20 %).
  render::Image ref = flat(4, 0.2f, 0), cand = flat(4, 0.3f, 0);
  for (render::Image* im : {&ref, &cand}) im->object_id[2] = im->object_id[3] = 1;
  for (int k = 0; k < 3; ++k) {
    ref.rgb[3 + k] = 0.4f;
    ref.rgb[6 + k] = cand.rgb[6 + k] = 0.2f;
    ref.rgb[9 + k] = 0.1f, cand.rgb[9 + k] = 0.15f;
  }
  const render::Image ground = flat(4, 0.2f, 0);
  const render::Image ref_alone = flat(4, 0.f, 0, 0.5f), cand_alone = flat(4, 0.f, 0, 0.6f);
  const FidelityMetrics m = fidelity_metrics({&ref, &cand, &ref_alone, &cand_alone, &ground, 0, 1});
  EXPECT_EQ(m.object_pixels, 2u);
  EXPECT_NEAR(m.luminance, 0.0, 1e-5);  // float pixels: 0.3 + 0.3 against 0.2 + 0.4
  EXPECT_NEAR(m.rgb[1], 0.0, 1e-5);
  EXPECT_NEAR(m.stddev_ratio, 0.0, 1e-3);  // the candidate is flat; the reference's std is 0.1
  EXPECT_NEAR(m.rmse, 0.1, 1e-6);          // every channel off by 0.1 on both pixels
  EXPECT_NEAR(m.coverage, 20.0, 1e-4);     // the object's pixels: 4 x 0.6 against 4 x 0.5
  EXPECT_EQ(m.shadow_pixels, 1u);
  EXPECT_NEAR(m.shadow, 50.0, 1e-4);
}

class TinyFidelity : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    BenchOptions options;
    runner_ = new Runner("fidelity", options);
    config_ = new FidelityConfig(fidelity_tiny_config());
    cells_ = new std::vector<FidelityCell>(run_fidelity(*runner_, *config_));
  }
  static void TearDownTestSuite() {
    delete cells_;
    delete config_;
    delete runner_;
  }
  static Runner* runner_;
  static FidelityConfig* config_;
  static std::vector<FidelityCell>* cells_;
};
Runner* TinyFidelity::runner_ = nullptr;
FidelityConfig* TinyFidelity::config_ = nullptr;
std::vector<FidelityCell>* TinyFidelity::cells_ = nullptr;

TEST_F(TinyFidelity, EveryCellOfEveryAssetLightAndVariant) {
  // 4 assets (the sagebrush, grass, furball, the sagebrush of cards) x 2 lights x (2 b values
  // + 3 cause variants at one b).
  EXPECT_EQ(cells_->size(), 4u * 2u * (2u + 3u));
  for (const FidelityCell& c : *cells_) {
    EXPECT_EQ(c.seeds.size(), size_t(config_->order_seeds));
    EXPECT_EQ(c.kept.size(), c.seeds.size());
    EXPECT_LT(c.lambda, 1.0) << c.asset << " b " << c.b;  // every cell is simplified
  }
}

TEST_F(TinyFidelity, TheRenderersNoiseIsPositiveAndTheReferenceAgainstItselfIsZero) {
  for (const FidelityCell& c : *cells_) {
    // Another sampling seed of the unsimplified object: never the same image.
    EXPECT_GT(c.noise.rmse, 0.0) << c.asset << " " << c.light << " b " << c.b;
    // The noise is compared over the same object alone for coverage: exactly no difference.
    EXPECT_EQ(c.noise.coverage, 0.0);
  }
  // The unsimplified frame against itself (Runner's "full" rows compare it with itself).
  for (const BenchRow& r : runner_->rows()) {
    if (r.setting != "full") continue;
    EXPECT_EQ(r.rmse, 0.0) << r.scene;
    for (int k = 0; k < 3; ++k) EXPECT_EQ(r.mean[k], r.reference_mean[k]);
  }
}

TEST_F(TinyFidelity, ElementsPerPixelAreKeptElementsOverCoveredPixels) {
  for (const FidelityCell& c : *cells_) {
    const std::vector<double> epp = elements_per_pixel(c);
    for (size_t k = 0; k < c.seeds.size(); ++k) {
      ASSERT_GT(c.seeds[k].covered_candidate, 0.0) << c.asset << " b " << c.b;
      EXPECT_DOUBLE_EQ(epp[k], double(c.kept[k]) / c.seeds[k].covered_candidate);
      EXPECT_GT(c.kept[k], 0u);
      EXPECT_LE(c.kept[k], c.elements);
    }
  }
}

TEST_F(TinyFidelity, ElementsPerPixelRecomputedFromAnImageOfTheObjectAlone) {
  // The first cell (the sagebrush at the first b), rebuilt here: its first order seed simplified
  // and rendered alone at the same framing; kept elements from the frame's plan, covered pixels
  // the sum of alpha over the pixels whose object_id is the plant's.
  const FidelityCell& c = cells_->front();
  ASSERT_EQ(c.asset, "sagebrush");
  const FidelityAsset& asset = config_->assets[0];
  hybrid::SceneDescription scene = fidelity_scene(asset, *config_, 1);
  std::vector<hybrid::PreparedObject> objects = hybrid::prepare_scene(scene);
  const FidelityFraming framing = fidelity_frame(objects, scene, c.b, *config_);
  EXPECT_EQ(framing.scene.camera.width, c.width);
  hybrid::SceneDescription alone = framing.scene;
  alone.objects.resize(1);
  std::vector<hybrid::PreparedObject> plant;
  plant.push_back(std::move(objects[0]));
  const hybrid::FrameResult f = hybrid::render_frame(plant, alone, true);
  double covered = 0;
  for (size_t p = 0; p < f.image.object_id.size(); ++p) {
    if (f.image.object_id[p] == plant[0].id) covered += f.image.alpha[p];
  }
  const size_t kept = f.plans.at(0).aggregate->elements_rendered;
  EXPECT_EQ(kept, c.kept[0]);
  EXPECT_GT(covered, 10.0);
  // Coverage does not depend on shading: the suite renders it without secondary rays, this
  // render with them; the same samples hit the same leaves.
  EXPECT_DOUBLE_EQ(covered, c.seeds[0].covered_candidate);
  EXPECT_DOUBLE_EQ(elements_per_pixel(c)[0], double(kept) / covered);
}

TEST_F(TinyFidelity, TheCsvHasTheNamedColumnsAndOneLinePerCell) {
  const std::string csv = fidelity_csv(*cells_);
  std::istringstream lines(csv);
  std::string header;
  std::getline(lines, header);
  for (const char* column : {"asset",
                             "light",
                             "variant",
                             "b",
                             "lambda",
                             "kept_elements",
                             "elements_per_pixel",
                             "scene_bytes",
                             "luminance_diff_pct",
                             "rgb_diff_r_pct",
                             "rgb_diff_g_pct",
                             "rgb_diff_b_pct",
                             "coverage_diff_pct",
                             "stddev_ratio",
                             "rmse",
                             "noise_rmse",
                             "rmse_over_noise",
                             "shadow_luminance_diff_pct",
                             "luminance_diff_pct_min",
                             "luminance_diff_pct_max",
                             "flagged"}) {
    const std::string name = std::string(",") + column + ",";
    EXPECT_NE(("," + header + ",").find(name), std::string::npos) << column;
  }
  const size_t columns = size_t(std::count(header.begin(), header.end(), ',')) + 1;
  size_t count = 0;
  for (std::string line; std::getline(lines, line);) {
    ++count;
    // Names hold no commas: every line has the header's columns.
    EXPECT_EQ(size_t(std::count(line.begin(), line.end(), ',')) + 1, columns) << line;
  }
  EXPECT_EQ(count, cells_->size());
  // The same for every frame's row in the other suites' CSV.
  const std::string frames = bench_csv(runner_->rows());
  std::istringstream frame_lines(frames);
  std::string frame_header;
  std::getline(frame_lines, frame_header);
  const size_t frame_columns =
      size_t(std::count(frame_header.begin(), frame_header.end(), ',')) + 1;
  for (std::string line; std::getline(frame_lines, line);) {
    EXPECT_EQ(size_t(std::count(line.begin(), line.end(), ',')) + 1, frame_columns) << line;
  }
  const std::string md = fidelity_summary(*cells_, *config_, "thicket bench fidelity --out DIR");
  for (const char* asset :
       {"#### sagebrush", "#### grass", "#### furball", "#### sagebrush-cards", "Causes"}) {
    EXPECT_NE(md.find(asset), std::string::npos) << asset;
  }
}

TEST(Bench, FidelityIsASuite) {
  const std::vector<std::string> suites = bench_suites();
  EXPECT_NE(std::find(suites.begin(), suites.end(), "fidelity"), suites.end());
}

}  // namespace
}  // namespace thicket::bench

namespace thicket::bench {
namespace {

// Mean luminance over the pixels whose object id is `id`.
double object_luminance(const render::Image& image, uint32_t id) {
  double sum = 0;
  size_t pixels = 0;
  for (size_t p = 0; p < image.object_id.size(); ++p) {
    if (image.object_id[p] != id) continue;
    sum +=
        0.2126 * image.rgb[3 * p] + 0.7152 * image.rgb[3 * p + 1] + 0.0722 * image.rgb[3 * p + 2];
    ++pixels;
  }
  return pixels > 0 ? sum / double(pixels) : 0.0;
}

// The brightening the occluder set removes (stochastic/occluders.h, bench/fidelity-causes.md):
// the suite's 320,000-leaf sagebrush (leaves in twigs of 64) at b = 0.2, lambda from the planner
// (0.2), under the high sun with sky light, against the unsimplified plant; 3 priority orders.
// The suite at 64 spp (BENCHMARKS.md) measured +9.1 % with the kept leaves as their own
// occluders and +3.4 % with the occluder set; here at 36 spp (the reference at 144) the
// renderer's own noise in the plant's mean is about 1 %. The old way must come out more than
// 5 % bright (the effect is there), the occluders must remove at least half of it and stay
// within 5 %.
TEST(FidelityOccluders, ClumpedLeavesKeepTheirMeanLuminanceUnderShadowsAndSky) {
  FidelityConfig config = fidelity_config(320000);
  config.assets.resize(1);  // the sagebrush
  config.samples_per_axis = 6;
  // Without the escape weights (on by default), which correct the same brightening their own way
  // and cannot be used with the occluders: this compares the occluders with the kept leaves as
  // their own occluders. The silhouette factor goes off with them, as in a scene that asks for
  // the occluders (scene.h, SimplificationSettings::coverage).
  config.visibility_correction = false;
  config.coverage = false;
  const FidelityAsset& asset = config.assets[0];
  double bias[2] = {0, 0};  // occluders off, on
  const int orders = 3;
  for (int order = 1; order <= orders; ++order) {
    hybrid::SceneDescription scene = fidelity_scene(asset, config, uint64_t(order));
    std::vector<hybrid::PreparedObject> objects = hybrid::prepare_scene(scene);
    hybrid::SceneDescription framed = fidelity_frame(objects, scene, 0.2, config).scene;
    framed.lighting.sun_direction = config.lights[0].sun_direction;
    const uint32_t id = objects[0].id;
    hybrid::SceneDescription reference = framed;
    reference.render.samples_per_axis = 12;
    const double full = object_luminance(hybrid::render_frame(objects, reference, false).image, id);
    ASSERT_GT(full, 0.0);
    for (int on = 0; on < 2; ++on) {
      hybrid::SceneDescription s = framed;
      s.simplification.occluders = on == 1;
      const hybrid::FrameResult f = hybrid::render_frame(objects, s, true);
      ASSERT_NEAR(f.plans.at(0).aggregate->lambda, 0.2, 0.01);
      EXPECT_EQ(f.plans.at(0).aggregate->occluder_elements > 0, on == 1);
      bias[on] += (object_luminance(f.image, id) / full - 1.0) / orders;
    }
  }
  RecordProperty("bias_without_occluders_pct", std::to_string(100 * bias[0]));
  RecordProperty("bias_with_occluders_pct", std::to_string(100 * bias[1]));
  EXPECT_GT(bias[0], 0.05) << "kept leaves as occluders: " << 100 * bias[0] << " %";
  EXPECT_LT(std::abs(bias[1]), std::min(0.05, 0.5 * bias[0]))
      << "with the occluder set: " << 100 * bias[1] << " % (without: " << 100 * bias[0] << " %)";
}

}  // namespace
}  // namespace thicket::bench

namespace thicket::bench {
namespace {

// A furball's skin decimated with computed vertex normals came out a coarser level under which
// the simplified coat was far brighter (+23 % at b = 0.1 under the high sun, against +9 % with
// the skin decimated without normals and +10 % with it undecimated), so a skin that curves grow
// from is prepared flat (prepared_object.cpp). The simplified furball must be as bright with
// `smooth` on as off, to the renderer's noise in its mean at 16 spp (about 1 %).
TEST(FidelitySkin, ASmoothFurballIsSimplifiedLikeAFlatOne) {
  FidelityConfig config = fidelity_config(320000);
  double bias[2] = {0, 0};
  for (int smooth = 0; smooth < 2; ++smooth) {
    FidelityAsset asset = config.assets[2];
    asset.object.smooth = smooth == 1;
    hybrid::SceneDescription scene = fidelity_scene(asset, config, 1);
    std::vector<hybrid::PreparedObject> objects = hybrid::prepare_scene(scene);
    hybrid::SceneDescription framed = fidelity_frame(objects, scene, 0.1, config).scene;
    framed.lighting.sun_direction = config.lights[0].sun_direction;
    const uint32_t id = objects[0].id;
    const double full = object_luminance(hybrid::render_frame(objects, framed, false).image, id);
    const hybrid::FrameResult f = hybrid::render_frame(objects, framed, true);
    ASSERT_TRUE(f.plans[0].mesh && f.plans[0].mesh->decimated);
    bias[smooth] = object_luminance(f.image, id) / full - 1;
  }
  EXPECT_NEAR(bias[1], bias[0], 0.01) << "flat " << bias[0] << ", smooth " << bias[1];
}

}  // namespace
}  // namespace thicket::bench

namespace thicket::bench {
namespace {

// --assets: the suite's and the extra shrubs by name, in the order named; an unknown name is an
// error that lists the known ones.
TEST(FidelityAssets, ChosenByNameInTheOrderNamed) {
  FidelityConfig c = fidelity_config(1000);
  select_fidelity_assets(c, {"shrub-scattered", "grass", "shrub-dense"}, 1000);
  ASSERT_EQ(c.assets.size(), 3u);
  EXPECT_EQ(c.assets[0].name, "shrub-scattered");
  EXPECT_EQ(c.assets[1].name, "grass");
  EXPECT_EQ(c.assets[2].name, "shrub-dense");
  // The extra shrubs are other clumpings of the generator, at the leaves asked for.
  const auto* dense = c.assets[2].object.get<hybrid::SagebrushSettings>();
  const auto* scattered = c.assets[0].object.get<hybrid::SagebrushSettings>();
  ASSERT_TRUE(dense && scattered);
  EXPECT_EQ(dense->leaves_per_twig, 256u);
  EXPECT_EQ(scattered->leaves_per_twig, 1u);
  EXPECT_EQ(dense->leaves, 1000u);
  FidelityConfig all = fidelity_config(1000);
  select_fidelity_assets(all, {}, 1000);
  EXPECT_EQ(all.assets.size(), fidelity_config(1000).assets.size());  // none named: all
  try {
    select_fidelity_assets(all, {"oak"}, 1000);
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'oak'"), std::string::npos) << what;
    EXPECT_NE(what.find("shrub-dense"), std::string::npos) << what;
    EXPECT_NE(what.find("furball"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace thicket::bench

namespace thicket::bench {
namespace {

// Equal samples per image (FidelityConfig::equal_samples): the largest image keeps --spp, an
// image of a quarter of its area gets twice the samples per axis (the same samples in all), one
// of a hundredth stops at the cap; off, every image has the configured samples.
TEST(FidelitySamples, SmallerImagesGetAsManySamplesInAllUpToTheCap) {
  FidelityConfig c;
  c.samples_per_axis = 8;
  c.max_height = 240;  // the largest image: 320 x 240
  c.max_samples_per_axis = 48;
  EXPECT_EQ(fidelity_samples_per_axis(c, 320, 240), 8);
  c.equal_samples = true;
  EXPECT_EQ(fidelity_samples_per_axis(c, 320, 240), 8);
  EXPECT_EQ(fidelity_samples_per_axis(c, 160, 120), 16);
  EXPECT_EQ(fidelity_samples_per_axis(c, 80, 60), 32);
  EXPECT_EQ(fidelity_samples_per_axis(c, 32, 24), 48);  // 80 asked, the cap
  EXPECT_EQ(fidelity_samples_per_axis(c, 400, 300), 8);  // never fewer than asked
  c.max_samples_per_axis = 4;  // a cap below the asked samples does not lower them
  EXPECT_EQ(fidelity_samples_per_axis(c, 32, 24), 8);
}

}  // namespace
}  // namespace thicket::bench
