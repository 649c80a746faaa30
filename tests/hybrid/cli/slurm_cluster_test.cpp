// thicket slurm --submit against a real Slurm: a one-node cluster on loopback started by
// scripts/slurm-cluster (installing munge and Slurm when missing), a shot of 2 frames x 2 tiles
// submitted, waited for and compared bit for bit with thicket render's frames; a tile failed on
// purpose is reported with its frame and tile, re-runs alone, and the chain run again makes only
// what is missing. Its own binary and CTest label (slurm): `ctest -L slurm` runs it alone,
// `ctest -LE slurm` everything else. Skipped, with the reason, only where Slurm cannot be
// installed or started (not root, no apt-get).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "../run_thicket.h"

namespace {

namespace fs = std::filesystem;
using thicket::test::Outcome;
using thicket::test::run_command;
using thicket::test::run_thicket;

using thicket::test::contents;

const std::string kCluster = std::string(THICKET_SOURCE_DIR) + "/scripts/slurm-cluster";

class SlurmCluster : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const Outcome installed = run_command(kCluster + " install");
    if (installed.code != 0) {
      skip_ = "Slurm cannot be installed here: " + installed.output;
      return;
    }
    const Outcome started = run_command(kCluster + " start");
    if (started.code != 0) {
      skip_ = "the one-node Slurm cluster did not start: " + started.output;
      return;
    }
    // Only daemons this test started are stopped (a cluster already running is left alone).
    started_ = started.output.find("started") != std::string::npos;
  }
  static void TearDownTestSuite() {
    if (started_) run_command(kCluster + " stop");
  }
  void SetUp() override {
    if (!skip_.empty()) GTEST_SKIP() << skip_;
    dir_ = fs::path(::testing::TempDir()) / "thicket_slurm_cluster";
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "out");
    // The camera moves, so the two frames differ; 40 rows make 2 bands of 16-pixel rows.
    std::ofstream(path("scene.json")) << R"({
      "camera": {"look_at": [0, 0.5, 0], "fov": 30,
                 "path": [{"frame": 0, "eye": [3, 2, 8]}, {"frame": 4, "eye": [6, 2, 14]}]},
      "render": {"width": 48, "height": 40, "spp": 1, "seed": 3},
      "objects": [
        {"name": "plant", "generator": {"type": "sagebrush", "leaves": 3000, "seed": 2}},
        {"name": "rock", "position": [-1.2, 0, -0.3],
         "generator": {"type": "rock", "radius": 0.4, "segments": 60, "rings": 30, "seed": 1}}
      ]})";
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  Outcome submit() const {
    return run_thicket("slurm " + path("scene.json") + " -o " + path("out/f##.exr") +
                       " --frames 0:1 --tiles 2 --cache-dir " + path("cache") + " --submit --wait");
  }
  static inline std::string skip_;
  static inline bool started_ = false;
  fs::path dir_;
};

TEST_F(SlurmCluster, SubmittedShotIsBitIdenticalAndAFailedTileReRunsAlone) {
  Outcome r = submit();
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("prepare "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("assemble "), std::string::npos) << r.output;
  // The single-process frames, imported afresh (no cache): the shot must be these bytes.
  r = run_thicket("render " + path("scene.json") + " -o " + path("ref##.exr") +
                  " --frames 0:1 --no-cache");
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* f : {"00", "01"}) {
    ASSERT_TRUE(fs::exists(path(std::string("out/f") + f + ".exr"))) << f;
    EXPECT_EQ(contents(path(std::string("out/f") + f + ".exr")),
              contents(path(std::string("ref") + f + ".exr")))
        << f;
  }
  EXPECT_NE(contents(path("out/f00.exr")), contents(path("out/f01.exr")));  // the camera moved
  EXPECT_TRUE(fs::exists(path("out/f01.tile1.json")));                      // stats beside it
  bool logs = false;
  for (const auto& e : fs::directory_iterator(path("out"))) {
    logs = logs || e.path().filename().string().rfind("thicket-render-", 0) == 0;
  }
  EXPECT_TRUE(logs);

  // Frame 1's second tile fails on purpose: its stats path is a folder.
  fs::remove(path("out/f01.exr"));
  fs::remove(path("out/f01.tile1.exr"));
  fs::remove(path("out/f01.tile1.json"));
  fs::create_directories(path("out/f01.tile1.json"));
  const std::string frame0 = contents(path("out/f00.exr"));
  r = submit();
  EXPECT_EQ(r.code, 1) << r.output;
  const std::string script = path("out/f##.render.sbatch");
  EXPECT_NE(r.output.find("frame 1 tile 1/2 failed (exit "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("re-run it alone: sbatch --array=3 " + script), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("frame 1 (" + path("out/f01.exr") + ") was not made"), std::string::npos)
      << r.output;
  EXPECT_EQ(contents(path("out/f00.exr")), frame0);  // made before: skipped, not redone
  EXPECT_TRUE(fs::exists(path("out/f01.tile0.exr")));
  EXPECT_TRUE(fs::exists(path("out/f01.tile1.failed")));

  // The failed task alone, as its report says, then the chain again: only frame 1's assembly.
  fs::remove(path("out/f01.tile1.json"));
  r = run_command("sbatch --wait --array=3 '" + script + "'");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(fs::exists(path("out/f01.tile1.exr")));
  EXPECT_FALSE(fs::exists(path("out/f01.tile1.failed")));
  r = submit();
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(contents(path("out/f01.exr")), contents(path("ref01.exr")));
}

}  // namespace
