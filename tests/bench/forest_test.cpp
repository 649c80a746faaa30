// The forest suite shrunk for CI: 1,500 instances of 3 prototypes of 3,000 leaves over the
// horizon view. Its rows count every instance's leaves, the simplified frame is compared with
// the unsimplified one, its copies are shared, and the scene it writes renders through the scene
// file to the very frame the suite rendered.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "bench/bench.h"
#include "hybrid/frame/pipeline.h"
#include "hybrid/frame/prepared_object.h"
#include "hybrid/frame/scene.h"
#include "hybrid/input_error.h"
#include "render/image_io.h"

namespace thicket::bench {
using namespace hybrid;
namespace {

constexpr size_t kInstances = 1500, kPrototypes = 3, kLeaves = 3000;

class SmallForestBench : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::filesystem::path(std::filesystem::temp_directory_path() /
                                     ("thicket-forest-test-" + std::to_string(::getpid())));
    BenchOptions options;
    options.out_dir = (*dir_ / "out").string();
    options.cache_dir = (*dir_ / "plants").string();
    options.forest_instances = kInstances;
    options.forest_prototypes = kPrototypes;
    options.forest_leaves = kLeaves;
    report_ = new BenchReport(run_bench("forest", options));
  }
  static void TearDownTestSuite() {
    std::error_code ignored;
    std::filesystem::remove_all(*dir_, ignored);
    delete report_;
    delete dir_;
  }
  static std::string out(const std::string& name) { return (*dir_ / "out" / name).string(); }
  static std::filesystem::path* dir_;
  static BenchReport* report_;
};
std::filesystem::path* SmallForestBench::dir_ = nullptr;
BenchReport* SmallForestBench::report_ = nullptr;

TEST_F(SmallForestBench, TheRowsCountEveryInstancesLeavesAndTheSimplifiedTracesFarFewer) {
  // The unsimplified frame through the instances (it fits), then the simplified one.
  ASSERT_EQ(report_->rows.size(), 2u);
  const BenchRow& full = report_->rows[0];
  const BenchRow& r = report_->rows[1];
  EXPECT_EQ(full.setting, "full");
  EXPECT_EQ(r.setting, "simplified");
  EXPECT_EQ(full.elements, kInstances * kLeaves);  // every instance, its prototype's leaves
  EXPECT_EQ(full.elements_rendered, full.elements);
  EXPECT_EQ(r.elements, kInstances * kLeaves);
  // Compared with the unsimplified frame over the instances' pixels.
  EXPECT_TRUE(std::isfinite(r.rmse));
  EXPECT_GT(r.object_pixels, 0u);
  EXPECT_GT(r.elements_rendered, 0u);
  // Far instances keep a few % of their leaves: what they show is a small part of the scene.
  EXPECT_LT(r.elements_rendered, r.elements / 5);
  EXPECT_GT(r.faces_rendered, 0u);
  EXPECT_GE(r.plan_seconds, 0.0);
  EXPECT_LE(r.plan_seconds, r.simplify_seconds);
  EXPECT_NE(report_->summary.find(std::to_string(kInstances * kLeaves) + " leaves in the scene"),
            std::string::npos);
  EXPECT_NE(report_->summary.find("distinct copies"), std::string::npos);
  for (const char* file : {"forest.csv", "forest-summary.md", "forest.png", "forest-scene.json",
                           "forest.exr"}) {
    EXPECT_TRUE(std::filesystem::exists(out(file))) << file;
  }
}

TEST_F(SmallForestBench, TheWrittenSceneRendersToTheSuitesFrame) {
  const SceneDescription scene = load_scene(out("forest-scene.json"));
  ASSERT_EQ(scene.instances.size(), kInstances);
  ASSERT_EQ(scene.objects.size(), kPrototypes + 1);  // the terrain, then the prototypes
  PrepareOptions render;
  render.texcoords = false;
  std::vector<PreparedObject> objects = prepare_scene(scene, render);
  const FrameResult f = render_frame(objects, scene, true);
  // Far fewer copies than instances, at most one per prototype and shared level.
  EXPECT_EQ(f.instances, kInstances);
  EXPECT_LT(f.instance_copies, kInstances / 5);
  const render::Image suite = render::read_image(out("forest.exr"));
  ASSERT_EQ(suite.rgb.size(), f.image.rgb.size());
  EXPECT_TRUE(suite.rgb == f.image.rgb);
}

TEST(ForestBench, FewerInstancesThanPrototypesIsRefused) {
  BenchOptions options;
  options.forest_instances = 2;
  options.forest_prototypes = 3;
  EXPECT_THROW(run_bench("forest", options), InputError);
}

}  // namespace
}  // namespace thicket::bench
