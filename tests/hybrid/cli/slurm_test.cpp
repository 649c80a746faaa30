// thicket slurm --print: the scripts of a shot, run here task by task exactly as Slurm runs an
// array (SLURM_ARRAY_TASK_ID set, the script run by bash), give the frames thicket render gives.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "../run_thicket.h"

namespace {

namespace fs = std::filesystem;
using thicket::test::Outcome;
using thicket::test::run_command;
using thicket::test::run_thicket;

using thicket::test::contents;

// The printed scripts by name, from their "# ==== NAME ====" lines.
std::map<std::string, std::string> scripts_of(const std::string& printed) {
  std::map<std::string, std::string> scripts;
  std::istringstream in(printed);
  std::string line, name;
  while (std::getline(in, line)) {
    if (line.rfind("# ==== ", 0) == 0) {
      name = line.substr(7, line.size() - 12);
    } else if (!name.empty()) {
      scripts[name] += line + "\n";
    }
  }
  return scripts;
}

class Slurm : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) /
           ("thicket_slurm_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    // The camera moves, so every frame is another image; 40 rows split into 3 uneven tiles.
    std::ofstream(path("scene.json")) << R"({
      "camera": {"look_at": [0, 0.5, 0], "fov": 30,
                 "path": [{"frame": 0, "eye": [3, 2, 8]}, {"frame": 4, "eye": [6, 2, 14]}]},
      "render": {"width": 48, "height": 40, "spp": 1, "seed": 3},
      "objects": [
        {"name": "plant", "generator": {"type": "sagebrush", "leaves": 3000, "seed": 2}},
        {"name": "rock", "position": [-1.2, 0, -0.3],
         "generator": {"type": "rock", "radius": 0.4, "segments": 100, "rings": 60, "seed": 1}}
      ]})";
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  // Runs a printed script as Slurm runs task `task` of its array.
  Outcome task(const std::string& script, int task) const {
    return run_command("SLURM_ARRAY_TASK_ID=" + std::to_string(task) + " bash " + path(script));
  }
  fs::path dir_;
};

TEST_F(Slurm, PrintedScriptsRenderTheFramesRenderDoes) {
  const Outcome printed =
      run_thicket("slurm " + path("scene.json") + " -o " + path("f##.exr") +
                  " --frames 1:2 --tiles 3 --cache-dir " + path("cache") + " --print");
  ASSERT_EQ(printed.code, 0) << printed.output;
  const auto scripts = scripts_of(printed.output);
  ASSERT_EQ(scripts.size(), 4u) << printed.output;
  for (const auto& [name, text] : scripts) std::ofstream(path(name)) << text;
  EXPECT_NE(scripts.at("render.sbatch").find("#SBATCH --array=0-5\n"), std::string::npos);
  EXPECT_NE(scripts.at("assemble.sbatch").find("#SBATCH --array=0-1\n"), std::string::npos);
  EXPECT_NE(scripts.at("submit").find("--dependency=afterok:$prepare render.sbatch"),
            std::string::npos);

  Outcome r = run_command("bash " + path("prepare.sbatch"));
  ASSERT_EQ(r.code, 0) << r.output;
  for (int k = 0; k < 6; ++k) {
    r = task("render.sbatch", k);
    ASSERT_EQ(r.code, 0) << k << ": " << r.output;
  }
  EXPECT_TRUE(fs::exists(path("f02.tile2.exr")));   // frame 2, tile 2: task 5
  EXPECT_TRUE(fs::exists(path("f02.tile2.json")));  // its stats, beside it
  for (int k = 0; k < 2; ++k) {
    r = task("assemble.sbatch", k);
    ASSERT_EQ(r.code, 0) << k << ": " << r.output;
  }
  r = run_thicket("render " + path("scene.json") + " -o " + path("ref##.exr") + " --frames 1:2");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(contents(path("f01.exr")), contents(path("ref01.exr")));
  EXPECT_EQ(contents(path("f02.exr")), contents(path("ref02.exr")));
  EXPECT_NE(contents(path("f01.exr")), contents(path("f02.exr")));  // the camera moved

  // A re-run skips what is done; a failed task names its frame and tile and its re-run.
  r = task("render.sbatch", 4);
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.output.find("nothing to do"), std::string::npos) << r.output;
  fs::remove(path("f02.exr"));
  fs::remove(path("f02.tile1.exr"));
  std::ofstream(path("scene.json")) << "{";
  r = task("render.sbatch", 4);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("frame 2 tile 1/3 failed (exit 2); re-run it alone: sbatch --array=4 "
                          "render.sbatch"),
            std::string::npos)
      << r.output;
}

TEST_F(Slurm, NeedsPrintOrSubmitAndACacheFolder) {
  const std::string base =
      "slurm " + path("scene.json") + " -o " + path("f##.exr") + " --frames 1:2 ";
  Outcome r = run_thicket(base + "--cache-dir " + path("cache"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("give --print"), std::string::npos) << r.output;
  r = run_thicket(base + "--no-cache --print");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("--cache-dir"), std::string::npos) << r.output;
  r = run_thicket("slurm " + path("scene.json") + " -o " + path("no/f##.exr") +
                  " --frames 1:2 --print --cache-dir " + path("cache"));
  EXPECT_EQ(r.code, 2) << r.output;
}

TEST_F(Slurm, AKilledTaskLeavesAReportWithItsFrameAndTile) {
  const Outcome printed =
      run_thicket("slurm " + path("scene.json") + " -o " + path("f##.exr") +
                  " --frames 1:2 --tiles 3 --cache-dir " + path("cache") + " --print");
  ASSERT_EQ(printed.code, 0) << printed.output;
  for (const auto& [name, text] : scripts_of(printed.output)) std::ofstream(path(name)) << text;
  // Task 4 (frame 2, tile 1) killed with its process group as soon as its render has started,
  // as Slurm kills a task past its time limit or cancelled: no chance to say anything itself.
  const std::string report = path("f02.tile1.failed");
  const Outcome killed =
      run_command("SLURM_ARRAY_TASK_ID=4 setsid bash " + path("render.sbatch") + " & pid=$!; " +
                  "for i in $(seq 400); do [ -e " + report + " ] && break; sleep 0.05; done; " +
                  "kill -9 -$pid; wait $pid; exit 0");
  ASSERT_EQ(killed.code, 0) << killed.output;
  EXPECT_FALSE(fs::exists(path("f02.tile1.exr")));
  EXPECT_NE(contents(report).find("frame 2 tile 1/3 did not finish (killed?); re-run it alone: "
                                  "sbatch --array=4 render.sbatch"),
            std::string::npos)
      << contents(report);
  // Its re-run alone succeeds and takes the report away.
  const Outcome again = task("render.sbatch", 4);
  ASSERT_EQ(again.code, 0) << again.output;
  EXPECT_TRUE(fs::exists(path("f02.tile1.exr")));
  EXPECT_FALSE(fs::exists(report));
}

TEST_F(Slurm, SubmitSaysWhenSbatchIsMissingOrRefuses) {
  const std::string base = "slurm " + path("scene.json") + " -o " + path("f##.exr") +
                           " --frames 1:2 --tiles 2 --cache-dir " + path("cache") + " --submit";
  // A PATH without sbatch.
  fs::create_directories(path("bin"));
  Outcome r = run_thicket(base, "PATH=" + path("bin"));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("sbatch is not on PATH"), std::string::npos) << r.output;
  // An sbatch that refuses every job, as a cluster does with an unknown partition.
  std::ofstream(path("bin/sbatch"))
      << "#!/bin/sh\necho 'sbatch: error: invalid partition specified: nowhere' >&2\nexit 1\n";
  fs::permissions(path("bin/sbatch"), fs::perms::owner_all);
  r = run_thicket(base + " --partition nowhere", "PATH=" + path("bin") + ":/usr/bin:/bin");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("sbatch refused " + path("f##.prepare.sbatch")), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("invalid partition specified: nowhere"), std::string::npos) << r.output;
  // --wait only follows what --submit submits.
  r = run_thicket("slurm " + path("scene.json") + " -o " + path("f##.exr") +
                  " --frames 1:2 --cache-dir " + path("cache") + " --print --wait");
  EXPECT_EQ(r.code, 2) << r.output;
}

}  // namespace
