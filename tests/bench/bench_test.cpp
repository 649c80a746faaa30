// Comparison render tests on the `quick` bench suite (bench/bench.h): a 6,000-leaf plant in
// 128 x 96 images, receding, at lambda = 0.1 with the corrections one by one (Figure 2), over a
// sweep of h and corrections, and along a dolly with and without the transition band. Every
// render is deterministic (fixed seeds, any thread count), so each measured value below is exact
// on this code; the thresholds leave room for legitimate changes to shading and sampling and
// still fail when a correction or the band breaks. No assertion depends on time.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "bench/bench.h"
#include "bench/demo.h"
#include "bench/runner.h"
#include "hybrid/input_error.h"
#include "hybrid/frame/planner.h"
#include "hybrid/frame/prepared_object.h"
#include "stochastic/contrast.h"

namespace thicket::bench {
using namespace hybrid;
namespace {

class QuickBench : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    out_ = new std::string((std::filesystem::temp_directory_path() /
                            ("thicket-bench-test-" + std::to_string(::getpid())))
                               .string());
    BenchOptions options;
    options.out_dir = *out_;
    report_ = new BenchReport(run_bench("quick", options));
  }
  static void TearDownTestSuite() {
    std::error_code ignored;
    std::filesystem::remove_all(*out_, ignored);
    delete report_;
    delete out_;
  }
  static const BenchRow& row(const std::string& scene, const std::string& setting, int frame) {
    for (const BenchRow& r : report_->rows) {
      if (r.scene == scene && r.setting == setting && r.frame == frame) return r;
    }
    throw std::logic_error("no row " + scene + " / " + setting + " / " + std::to_string(frame));
  }
  static std::vector<const BenchRow*> rows(const std::string& scene, const std::string& setting) {
    std::vector<const BenchRow*> out;
    for (const BenchRow& r : report_->rows) {
      if (r.scene == scene && r.setting == setting) out.push_back(&r);
    }
    return out;
  }
  // Sum over the channels of |value - reference|.
  static double channel_distance(const std::array<double, 3>& a, const std::array<double, 3>& b) {
    return std::abs(a[0] - b[0]) + std::abs(a[1] - b[1]) + std::abs(a[2] - b[2]);
  }
  static double luminance(const std::array<double, 3>& c) {
    return 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
  }

  static std::string* out_;
  static BenchReport* report_;
};
std::string* QuickBench::out_ = nullptr;
BenchReport* QuickBench::report_ = nullptr;

TEST_F(QuickBench, WritesTheCsvSummaryAndSmallPlots) {
  std::ifstream csv(*out_ + "/quick.csv");
  ASSERT_TRUE(csv) << *out_;
  size_t lines = 0;
  for (std::string line; std::getline(csv, line);) ++lines;
  EXPECT_EQ(lines, report_->rows.size() + 1);  // the header, then one line per frame
  for (const char* plot : {"figure11", "figure2", "tradeoff", "tradeoff-memory",
                           "tradeoff-motion-blur", "tradeoff-motion-blur-memory",
                           "tradeoff-defocus", "tradeoff-defocus-memory", "dolly"}) {
    const std::string path = *out_ + "/quick-" + plot + ".png";
    ASSERT_TRUE(std::filesystem::exists(path)) << path;
    // Plots are committed to the repository: BENCHMARKS.md asks for under ~300 KB each.
    EXPECT_LT(std::filesystem::file_size(path), 300u * 1024u) << path;
  }
  EXPECT_NE(report_->summary.find("Figure 11"), std::string::npos);
}

// The summary says where a frame's time goes: shares of load + simplify + build + trace.
TEST(FrameShares, AreEachStageOverTheWholeFrame) {
  BenchRow r;
  r.load_seconds = 0.25, r.simplify_seconds = 0.5, r.build_seconds = 1.25, r.trace_seconds = 3.0;
  r.prepare_seconds = r.new_level_seconds = 7.0;  // not part of a frame's time
  EXPECT_EQ(frame_shares(r), "load 5.0 %, simplify 10.0 %, build 25.0 %, trace 60.0 % of 5.000 s");
}

TEST_F(QuickBench, TheSummarySaysWhereTheFarFrameSpendsItsTime) {
  EXPECT_NE(report_->summary.find("Share of frame time: near unsimplified load "),
            std::string::npos);
  EXPECT_NE(report_->summary.find("; far simplified load "), std::string::npos);
}

TEST_F(QuickBench, RecedingPlantStaysWithinTheRenderersNoise) {
  for (const BenchRow* simple : rows("receding", "simplified")) {
    const BenchRow& noise = row("receding", "other seed", simple->frame);
    const BenchRow& full = row("receding", "full", simple->frame);
    std::printf("b %.3g: lambda %.3g, %zu of %zu leaves, RMSE %.4f (noise %.4f), memory %.1f %%\n",
                simple->b, simple->lambda, simple->elements_rendered, simple->elements,
                simple->rmse, noise.rmse, 100.0 * simple->scene_bytes / full.scene_bytes);
    ASSERT_GT(simple->object_pixels, 0u);
    // A simplified plant is another random subset of its leaves, so it differs from the
    // reference about as much as another sampling seed of the reference does: measured 1.04x
    // at most. 1.5x leaves room and still fails without the area correction (subset only: 2.3x,
    // see SubsetOnlyIsFarWorse).
    // Only where the plant covers at least 16 pixels (b >= 0.1 here; at b = 0.03 it covers 4,
    // too few for an RMSE to mean anything).
    if (simple->object_pixels >= 16) {
      EXPECT_LT(simple->rmse, 1.5 * noise.rmse) << "b " << simple->b;
    }
    // The paper's Figure 11 claim, in memory (deterministic: geometry bytes follow the element
    // count): at b = 0.03 lambda + t = 0.06 of the leaves are read; measured 6.7 % of the
    // unsimplified scene with Embree's overhead. 15 % fails if excluded leaves were kept.
    if (simple->b < 0.05) {
      EXPECT_LT(static_cast<double>(simple->scene_bytes), 0.15 * full.scene_bytes);
    }
    // Exactly the band's prefix is rendered: (lambda + t) N with t = min(0.1, lambda, 1 - lambda).
    const double t = std::min({0.1, simple->lambda, 1.0 - simple->lambda});
    EXPECT_LE(simple->elements_rendered, std::ceil((simple->lambda + t) * simple->elements) + 1);
  }
  // The removed-plant frame (the floor) holds no geometry at all.
  for (const BenchRow* removed : rows("receding", "removed")) EXPECT_EQ(removed->faces_rendered, 0u);
}

TEST_F(QuickBench, Figure2AreaCorrectionKeepsTheMeanContrastTheSpread) {
  const BenchRow& full = row("figure2", "full", 0);
  const BenchRow& subset = row("figure2", "subset", 0);
  const BenchRow& area = row("figure2", "area", 0);
  const BenchRow& contrast = row("figure2", "area+contrast", 0);
  const BenchRow& defaults = row("figure2", "defaults", 0);
  // lambda = 0.1 forced (SimplificationSettings::lambda_override), no band: exactly 10 %.
  EXPECT_EQ(subset.elements_rendered, full.elements / 10);
  EXPECT_EQ(defaults.elements_rendered, full.elements / 10);
  const double y = luminance(full.mean);
  std::printf("mean Y: full %.4f subset %.4f area %.4f area+contrast %.4f defaults %.4f\n", y,
              luminance(subset.mean), luminance(area.mean), luminance(contrast.mean),
              luminance(defaults.mean));
  // (b) 90 % excluded without correction lets the sky through: the plant brightens by a third
  // (measured +34 %). Area correction restores the coverage: measured within 2.3 %. 5 % allows
  // for the enlarged leaves' slightly different self-shadowing; 5x separates the two cases.
  EXPECT_GT(std::abs(luminance(subset.mean) - y), 0.15 * y);
  EXPECT_LT(std::abs(luminance(area.mean) - y), 0.05 * y);
  EXPECT_LT(std::abs(luminance(contrast.mean) - y), 0.05 * y);
  EXPECT_GT(std::abs(luminance(subset.mean) - y), 5.0 * std::abs(luminance(area.mean) - y));
  // Fewer, larger leaves spread the pixels' colours (Eq 10); contrast correction (Eq 13, 23)
  // pulls them back: the per-channel standard deviations of (d) must be at least as close to
  // the unsimplified ones as (c)'s (measured 0.0396 against 0.0417, summed over channels).
  EXPECT_LE(channel_distance(contrast.stddev, full.stddev),
            channel_distance(area.stddev, full.stddev));
}

TEST_F(QuickBench, SubsetOnlyIsFarWorseAndMoreLeavesAreCloser) {
  for (const BenchRow* full : rows("tradeoff", "full")) {
    const int f = full->frame;
    for (const char* h : {"0.5", "0.2"}) {
      const BenchRow& subset = row("tradeoff", std::string("subset h=") + h, f);
      const BenchRow& area = row("tradeoff", std::string("area h=") + h, f);
      const BenchRow& both = row("tradeoff", std::string("area+contrast h=") + h, f);
      // Without area correction, excluded leaves leave holes: measured 1.5x to 2.3x the
      // corrected error. 1.3x still fails if the correction stops working.
      EXPECT_GT(subset.rmse, 1.3 * area.rmse) << "b " << full->b << " h " << h;
      // Contrast correction must not make the plant materially worse (measured within 0.3 %;
      // at 16 samples per pixel k_max limits it, Eq 23).
      EXPECT_LT(both.rmse, 1.05 * area.rmse) << "b " << full->b << " h " << h;
    }
    // A smaller h keeps more leaves (Eq 2: lambda = b^(log 1/2 / log h)), so it is closer to the
    // reference: measured 0.037 against 0.046 averaged over b.
    EXPECT_LT(row("tradeoff", "area+contrast h=0.2", f).elements_rendered,
              full->elements + 1);
    EXPECT_GT(row("tradeoff", "area+contrast h=0.2", f).elements_rendered,
              row("tradeoff", "area+contrast h=0.5", f).elements_rendered);
  }
  double e5 = 0, e2 = 0;
  for (const BenchRow* r : rows("tradeoff", "area+contrast h=0.5")) e5 += r->rmse;
  for (const BenchRow* r : rows("tradeoff", "area+contrast h=0.2")) e2 += r->rmse;
  EXPECT_LT(e2, e5);
}

TEST_F(QuickBench, BlurredPlantKeepsFewerLeavesWithinTheNoise) {
  for (const char* scene : {"tradeoff motion blur", "tradeoff defocus"}) {
    double default_error = 0, strong_error = 0;
    const auto fulls = rows(scene, "full");
    ASSERT_FALSE(fulls.empty()) << scene;
    for (const BenchRow* full : fulls) {
      const int f = full->frame;
      const BenchRow& noise = row(scene, "other seed", f);
      const BenchRow& by_default = row(scene, "area+contrast h=0.5", f);  // h_blur 0.2
      const BenchRow& strong = row(scene, "h_blur=0.5", f);
      const BenchRow& size_only = row(scene, "size only", f);
      std::printf("%s b %.3g: leaves %zu (h_blur 0.5) %zu (0.2) %zu (size only), RMSE %.4f %.4f "
                  "%.4f, noise %.4f\n",
                  scene, full->b, strong.elements_rendered, by_default.elements_rendered,
                  size_only.elements_rendered, strong.rmse, by_default.rmse, size_only.rmse,
                  noise.rmse);
      // The camera's blur reaches the planner (Eq 1): fewer leaves than the size alone asks for
      // (measured 57 % and 43 % of them), and fewer still with a larger h_blur (36 %).
      EXPECT_LT(by_default.elements_rendered, 0.8 * size_only.elements_rendered) << scene << " " << f;
      EXPECT_LT(strong.elements_rendered, by_default.elements_rendered) << scene << " " << f;
      // The default stays within the blurred renderer's own noise: measured 0.78x-0.91x; 1.5x
      // as for the sharp plant.
      if (by_default.object_pixels >= 16) {
        EXPECT_LT(by_default.rmse, 1.5 * noise.rmse) << scene << " " << f;
      }
      default_error += by_default.rmse, strong_error += strong.rmse;
    }
    // Fewer leaves, larger error: measured 0.047 against 0.068 averaged over b.
    EXPECT_LT(default_error, strong_error) << scene;
  }
}

TEST_F(QuickBench, TheTransitionBandRemovesPopping) {
  // Camera held, lambda replaying the dolly's: nothing but the detail level changes the image.
  const auto band = rows("dolly held", "band 0.1");
  const auto none = rows("dolly held", "band 0");
  ASSERT_EQ(band.size(), none.size());
  double band_difference = 0, none_difference = 0, band_pops = 0, none_pops = 0;
  std::vector<double> sorted;
  for (size_t i = 1; i < band.size(); ++i) {
    band_difference += band[i]->frame_difference, none_difference += none[i]->frame_difference;
    band_pops += double(band[i]->popping_pixels), none_pops += double(none[i]->popping_pixels);
    sorted.push_back(band[i]->frame_difference);
  }
  std::sort(sorted.begin(), sorted.end());
  const double median = sorted[sorted.size() / 2];
  std::printf("held: difference %.5f (band) %.5f (none), popping pixels %.0f against %.0f\n",
              band_difference, none_difference, band_pops, none_pops);
  // Leaves that vanish at once change their pixels by their whole contribution; fading ones
  // by a fraction per frame. Measured: 1.30x the frame difference and 2.2x the popping pixels
  // without the band. 1.15x and 1.5x fail if the band stops fading.
  EXPECT_GT(none_difference, 1.15 * band_difference);
  EXPECT_GT(none_pops, 1.5 * band_pops);
  // With the band no frame jumps: every frame within 1.5x the band's median difference
  // (measured at most 1.12x); without it some frames exceed that (measured 2 spikes).
  for (size_t i = 1; i < band.size(); ++i) EXPECT_LT(band[i]->frame_difference, 1.5 * median) << i;
  // Moving camera: the band adds no flicker beyond the camera's own motion; its frames change
  // no more than the unsimplified ones (measured 0.96x on average; 1.1x allows for noise).
  const auto full = rows("dolly", "full");
  const auto moving = rows("dolly", "band 0.1");
  double full_sum = 0, moving_sum = 0;
  for (size_t i = 1; i < full.size(); ++i) {
    full_sum += full[i]->frame_difference, moving_sum += moving[i]->frame_difference;
  }
  EXPECT_LT(moving_sum, 1.1 * full_sum);
  // The plant as an instance, its copies shared by level and blended between levels: no frame
  // changes by more than 1.5x the unsimplified sequence's step (the dolly's spike rule), and the
  // sequence as a whole no more than the plain plant's (1.1x, as above).
  const auto instanced = rows("dolly instanced", "band 0.1");
  ASSERT_EQ(instanced.size(), full.size());
  double instanced_sum = 0, worst = 0;
  for (size_t i = 1; i < full.size(); ++i) {
    instanced_sum += instanced[i]->frame_difference;
    worst = std::max(worst, instanced[i]->frame_difference / full[i]->frame_difference);
  }
  std::printf("instanced dolly: difference %.5f (plant %.5f, full %.5f), worst frame %.2fx\n",
              instanced_sum, moving_sum, full_sum, worst);
  EXPECT_LT(instanced_sum, 1.1 * full_sum);
  EXPECT_LT(worst, 1.5);
}

TEST(Bench, UnknownSuiteIsAnInputError) {
  EXPECT_THROW(run_bench("no-such-suite"), InputError);
}

TEST(LambdaOverride, FixesLambdaWhereverTheObjectMayBeSimplified) {
  SceneDescription s = demo_scene(3.0);  // near: b > 1, Eq 2 would keep every leaf
  s.objects.resize(1);
  s.objects[0].get<SagebrushSettings>()->leaves = 2000;
  std::vector<PreparedObject> objects = prepare_scene(s);
  SimplificationSettings settings = s.simplification;
  EXPECT_EQ(plan_object(objects[0], s.camera, settings, 16).aggregate->lambda, 1.0);
  settings.lambda_override = 0.1;
  const AggregatePlan a = *plan_object(objects[0], s.camera, settings, 16).aggregate;
  EXPECT_EQ(a.lambda, 0.1);
  EXPECT_TRUE(a.simplified);
  EXPECT_EQ(a.alpha, stochastic::contrast_alpha(0.1, a.k1, a.b, 16));  // Eq 23 for that lambda
  settings.enabled = false;  // disabled wins: the override is for objects that may be simplified
  EXPECT_EQ(plan_object(objects[0], s.camera, settings, 16).aggregate->lambda, 1.0);
  settings.enabled = true;
  settings.lambda_override = 1.5;  // outside (0, 1]
  EXPECT_THROW(plan_object(objects[0], s.camera, settings, 16), std::invalid_argument);
}

}  // namespace
}  // namespace thicket::bench
