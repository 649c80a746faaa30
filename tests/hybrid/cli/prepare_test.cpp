// thicket prepare: the per-asset work done once into the cache folder, which renders sharing it
// then only read; two prepares of one scene at once leave a cache that renders can use.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "../run_thicket.h"

namespace {

namespace fs = std::filesystem;
using thicket::test::Outcome;

// Every file in the folder with its size and modification time, to see that nothing was added,
// rewritten or replaced (a rename of a fresh file changes the time even with the same bytes).
using Snapshot = std::map<std::string, std::pair<uintmax_t, fs::file_time_type>>;

Snapshot snapshot(const std::string& folder) {
  Snapshot files;
  for (const auto& e : fs::directory_iterator(folder)) {
    files[e.path().filename().string()] = {fs::file_size(e.path()), fs::last_write_time(e.path())};
  }
  return files;
}

size_t with_extension(const Snapshot& files, const std::string& extension) {
  size_t n = 0;
  for (const auto& [name, file] : files) n += fs::path(name).extension() == extension;
  return n;
}

std::string contents(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class Prepare : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) /
           ("thicket_prepare_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    // A mesh this frame decimates (a generated rock: generated meshes are cached as mesh files
    // are), one it does not (the terrain, large on screen, which another camera could decimate)
    // and an aggregate, whose priority order needs no cache file.
    std::ofstream(path("scene.json")) << R"({
      "camera": {"eye": [3, 2, 8], "look_at": [0, 0.5, 0], "fov": 30},
      "render": {"width": 64, "height": 48, "spp": 1, "seed": 3},
      "objects": [
        {"name": "plant", "generator": {"type": "sagebrush", "leaves": 3000, "seed": 2}},
        {"name": "rock", "position": [-1.2, 0, -0.3],
         "generator": {"type": "rock", "radius": 0.4, "segments": 100, "rings": 60, "seed": 1}},
        {"name": "ground", "generator": {"type": "terrain", "resolution": 40, "size": 10}}
      ]})";
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::string engine() const { return THICKET_EXECUTABLE; }
  fs::path dir_;
};

TEST_F(Prepare, RenderAfterPrepareOnlyReadsTheCache) {
  // Without a prepare, the render records the terrain's progressive mesh into its cache: what
  // the prepare below must have done already.
  Outcome r = thicket::test::run_thicket("render " + path("scene.json") + " -o " +
                                         path("cold.exr") + " --cache-dir " + path("cold"));
  ASSERT_EQ(r.code, 0) << r.output;
  const Snapshot cold = snapshot(path("cold"));
  ASSERT_FALSE(cold.empty());

  r = thicket::test::run_thicket("prepare " + path("scene.json") + " --cache-dir " + path("cache"));
  ASSERT_EQ(r.code, 0) << r.output;
  const Snapshot prepared = snapshot(path("cache"));
  // What the render recorded, under the same content-addressed name, and the terrain's too;
  // and every object's import (a render only reads those: the cold one left none), the plant's
  // elements in their element file.
  EXPECT_EQ(cold.size(), 1u);
  EXPECT_EQ(with_extension(prepared, ".thkpm"), 2u);
  EXPECT_EQ(with_extension(prepared, ".thkobj"), 3u);
  EXPECT_EQ(with_extension(prepared, ".thkelem"), 1u);
  EXPECT_EQ(prepared.size(), 6u);
  for (const auto& [name, file] : cold) EXPECT_EQ(prepared.count(name), 1u) << name;

  // The render imports nothing: every object is read from the cache.
  r = thicket::test::run_thicket("render " + path("scene.json") + " -o " + path("warm.exr") +
                                 " --verbose --cache-dir " + path("cache"));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(r.output.find("importing "), std::string::npos) << r.output;
  for (const char* object : {"plant", "rock", "ground"}) {
    EXPECT_NE(r.output.find(std::string(object) + ": its import read from "), std::string::npos)
        << object << "\n"
        << r.output;
  }
  EXPECT_EQ(snapshot(path("cache")), prepared);  // nothing added, rewritten or replaced
  EXPECT_EQ(contents(path("warm.exr")), contents(path("cold.exr")));

  // An object changed is another asset: imported again, the others still read.
  r = thicket::test::run_thicket("render " + path("scene.json") + " -o " + path("changed.exr") +
                                 " --verbose --set objects[0].order_seed=5 --cache-dir " +
                                 path("cache"));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("importing plant"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("rock: its import read from "), std::string::npos) << r.output;
}

TEST_F(Prepare, ForItsFramesRecordsOnlyWhatTheyDecimate) {
  // The frames of a shot decimate the rock, not the ground large on screen: one progressive
  // mesh, and the render of that frame finds everything it needs (the cache is left as it was).
  Outcome r = thicket::test::run_thicket("prepare " + path("scene.json") + " --frames 0:0 " +
                                         "--cache-dir " + path("cache"));
  ASSERT_EQ(r.code, 0) << r.output;
  const Snapshot prepared = snapshot(path("cache"));
  EXPECT_EQ(with_extension(prepared, ".thkpm"), 1u);
  EXPECT_EQ(with_extension(prepared, ".thkobj"), 3u);
  r = thicket::test::run_thicket("render " + path("scene.json") + " -o " + path("f##.exr") +
                                 " --frames 0:0 --cache-dir " + path("cache"));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(snapshot(path("cache")), prepared);
  r = thicket::test::run_thicket("prepare " + path("scene.json") + " --frames 2:1 " +
                                 "--cache-dir " + path("cache"));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("--frames"), std::string::npos) << r.output;
}

TEST_F(Prepare, TwoPreparesAtOnceLeaveACacheRendersUse) {
  const std::string prepare =
      engine() + " prepare " + path("scene.json") + " --quiet --cache-dir " + path("cache");
  // Both at once in the background; the exit code is 0 only if both succeeded.
  const Outcome both = thicket::test::run_command("(" + prepare + ") & a=$!; (" + prepare +
                                                  ") & b=$!; wait $a; ra=$?; wait $b; rb=$?; "
                                                  "exit $((ra | rb))");
  ASSERT_EQ(both.code, 0) << both.output;
  const Snapshot cache = snapshot(path("cache"));
  ASSERT_FALSE(cache.empty());
  for (const auto& [name, file] : cache) {
    // No temporary left behind: progressive meshes, imports and their elements only.
    const std::string extension = fs::path(name).extension().string();
    EXPECT_TRUE(extension == ".thkpm" || extension == ".thkobj" || extension == ".thkelem")
        << name;
  }
  Outcome r = thicket::test::run_thicket("render " + path("scene.json") + " -o " +
                                         path("cached.exr") + " --cache-dir " + path("cache"));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(snapshot(path("cache")), cache);
  // The cached meshes are the ones a render records itself: the same image as without a cache.
  r = thicket::test::run_thicket("render " + path("scene.json") + " -o " + path("fresh.exr") +
                                 " --no-cache");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(contents(path("cached.exr")), contents(path("fresh.exr")));
}

TEST_F(Prepare, NeedsACacheFolder) {
  const Outcome r = thicket::test::run_thicket("prepare " + path("scene.json") + " --no-cache");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("give --cache-dir DIR"), std::string::npos) << r.output;
  const Outcome missing =
      thicket::test::run_thicket("prepare " + path("none.json") + " --cache-dir " + path("cache"));
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.output.find("none.json"), std::string::npos) << missing.output;
}

}  // namespace
