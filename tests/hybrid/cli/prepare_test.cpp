// thicket prepare: the per-asset work done once into the cache folder, which renders sharing it
// then only read; two prepares of one scene at once leave a cache that renders can use.
#include <gtest/gtest.h>

#include <OpenImageIO/imagebuf.h>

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

using thicket::test::contents;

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

// A textured mesh (map_Kd): its texture goes through the cache with the mesh, so a render that
// reads the cache is the render that imported the mesh, byte for byte, whole or in tiles (the
// tiles are read back into the frame by thicket assemble). The outputs go to another folder than
// the mesh's: files written beside a mesh are stamped into its key.
TEST_F(Prepare, ATexturedMeshKeepsItsTextureThroughTheCache) {
  const fs::path asset = dir_ / "asset";
  fs::create_directories(asset);
  fs::create_directories(dir_ / "out");
  {
    OIIO::ImageBuf checker(OIIO::ImageSpec(16, 16, 3, OIIO::TypeDesc::UINT8));
    for (int y = 0; y < 16; ++y)
      for (int x = 0; x < 16; ++x) {
        const float v = ((x / 4 + y / 4) % 2) ? 1.f : 0.1f;
        const float px[3] = {v, 0.5f * v, 0.2f};
        checker.setpixel(x, y, px);
      }
    ASSERT_TRUE(checker.write((asset / "checker.png").string())) << checker.geterror();
  }
  std::ofstream(asset / "quad.mtl") << "newmtl m\nKd 1 1 1\nmap_Kd checker.png\n";
  std::ofstream(asset / "quad.obj")
      << "mtllib quad.mtl\nv -1 0 -1\nv 1 0 -1\nv 1 0 1\nv -1 0 1\n"
         "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nusemtl m\nf 1/1 2/2 3/3\nf 1/1 3/3 4/4\n";
  std::ofstream(path("textured.json")) << R"({
    "camera": {"eye": [0, 2, 2], "look_at": [0, 0, 0], "fov": 50},
    "render": {"width": 48, "height": 40, "spp": 4, "seed": 1},
    "objects": [{"name": "quad", "mesh": ")" << (asset / "quad.obj").string() << R"("}]})";
  const std::string scene = path("textured.json");
  const std::string out = path("out") + "/";
  Outcome r = thicket::test::run_thicket("render " + scene + " -o " + out + "cold.exr --cache-dir " +
                                         path("cold"));
  ASSERT_EQ(r.code, 0) << r.output;
  r = thicket::test::run_thicket("prepare " + scene + " --cache-dir " + path("cache"));
  ASSERT_EQ(r.code, 0) << r.output;
  r = thicket::test::run_thicket("render " + scene + " -o " + out + "warm.exr --verbose --cache-dir " +
                                 path("cache"));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("quad: its import read from "), std::string::npos) << r.output;
  EXPECT_EQ(contents(out + "warm.exr"), contents(out + "cold.exr"));
  for (const char* tile : {"0/2", "1/2"}) {
    r = thicket::test::run_thicket("render " + scene + " --tile " + tile + " -o " + out + "t" +
                                   tile[0] + ".exr --cache-dir " + path("cache"));
    ASSERT_EQ(r.code, 0) << r.output;
  }
  r = thicket::test::run_thicket("assemble -o " + out + "tiled.exr " + out + "t0.exr " + out +
                                 "t1.exr");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(contents(out + "tiled.exr"), contents(out + "cold.exr"));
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
