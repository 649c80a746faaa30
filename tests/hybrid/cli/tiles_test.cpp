// thicket render --tile / --region and thicket assemble: a frame rendered in tiles by separate
// processes and joined is the single-process frame, bit for bit.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "../run_thicket.h"
#include "render/image_io.h"

namespace {

namespace fs = std::filesystem;
using thicket::render::Image;
using thicket::test::Outcome;

// A folder per test, removed afterwards, so that tests run in parallel never share a file.
class Tiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) /
           ("thicket_tiles_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    // 50 rows: 4 rows of 16-pixel tiles, the last one 2 pixels high; 3 tiles divide neither.
    // Both kinds of simplification (a stochastic aggregate, a decimated rock) so that a tile
    // that planned its own detail from its own part of the frame would differ.
    std::ofstream(path("scene.json")) << R"({
      "camera": {"eye": [3, 2, 8], "look_at": [0, 0.5, 0], "fov": 30},
      "render": {"width": 64, "height": 50, "spp": 4, "seed": 3},
      "objects": [
        {"name": "plant", "generator": {"type": "sagebrush", "leaves": 3000, "seed": 2}},
        {"name": "rock", "position": [-1.2, 0, -0.3],
         "generator": {"type": "rock", "radius": 0.4, "segments": 100, "rings": 60, "seed": 1}},
        {"name": "ground", "generator": {"type": "terrain", "resolution": 40, "size": 10}}
      ]})";
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  // Every render shares the test's own cache folder: the scene is imported once.
  Outcome render_with(const std::string& flags) const {
    return thicket::test::run_thicket("render " + path("scene.json") + " " + flags +
                                      " --cache-dir " + path("cache"));
  }
  Outcome render(const std::string& out, const std::string& flags) const {
    return render_with("-o " + path(out) + " " + flags);
  }
  Outcome run(const std::string& arguments) const { return thicket::test::run_thicket(arguments); }
  fs::path dir_;
};

using thicket::test::contents;

template <typename T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

// Every channel of every pixel, bit for bit (NaN and -0 included, which == would not tell).
void expect_identical(const Image& a, const Image& b) {
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height, b.height);
  EXPECT_TRUE(same_bits(a.rgb, b.rgb));
  EXPECT_TRUE(same_bits(a.alpha, b.alpha));
  EXPECT_TRUE(same_bits(a.depth, b.depth));
  EXPECT_TRUE(same_bits(a.object_id, b.object_id));
  EXPECT_TRUE(same_bits(a.lambda, b.lambda));
}

TEST_F(Tiles, ThreeTilesAssembleToTheSingleProcessFrameBitForBit) {
  ASSERT_EQ(render("whole.exr", "--threads 2").code, 0);
  std::string tiles;
  for (int i = 0; i < 3; ++i) {
    const std::string tile = "tile" + std::to_string(i) + ".exr";
    const Outcome r = render(tile, "--threads 1 --tile " + std::to_string(i) + "/3");
    ASSERT_EQ(r.code, 0) << r.output;
    tiles += " " + path(tile);
  }
  // The tiling of frame_tiles.h: 4 rows of 16 pixels in 3 bands of 1, 1 and 2 rows, the last
  // ending at the frame's bottom (2 + 16 pixels).
  const Image last = thicket::render::read_image(path("tile2.exr"));
  EXPECT_EQ(last.y, 32);
  EXPECT_EQ(last.height, 18);
  EXPECT_EQ(last.full_height, 50);
  const Outcome a = run("assemble -o " + path("frame.exr") + tiles);
  ASSERT_EQ(a.code, 0) << a.output;
  const Image whole = thicket::render::read_image(path("whole.exr"));
  expect_identical(thicket::render::read_image(path("frame.exr")), whole);
  // Written by the same writer from the same pixels: the very same file.
  EXPECT_EQ(contents(path("frame.exr")), contents(path("whole.exr")));
  // The frame is not trivial: both objects and the sky are in it.
  size_t hits = 0;
  for (float alpha : whole.alpha) hits += alpha > 0;
  EXPECT_GT(hits, whole.alpha.size() / 4);
  EXPECT_LT(hits, whole.alpha.size());

  // A PNG frame is the PNG a single process writes.
  ASSERT_EQ(run("assemble -o " + path("frame.png") + tiles).code, 0);
  ASSERT_EQ(render("whole.png", "").code, 0);
  EXPECT_EQ(contents(path("frame.png")), contents(path("whole.png")));
}

TEST_F(Tiles, RegionsSplitAcrossColumnsToo) {
  ASSERT_EQ(render("whole.exr", "").code, 0);
  // Two columns, split inside a 16-pixel tile, in the other order on the command line.
  ASSERT_EQ(render("left.exr", "--region 0,0,37,50").code, 0);
  ASSERT_EQ(render("right.exr", "--region 37,0,64,50 --threads 1").code, 0);
  const Outcome a =
      run("assemble -o " + path("frame.exr") + " " + path("right.exr") + " " + path("left.exr"));
  ASSERT_EQ(a.code, 0) << a.output;
  expect_identical(thicket::render::read_image(path("frame.exr")),
                   thicket::render::read_image(path("whole.exr")));
}

TEST_F(Tiles, AssembleRefusesMissingOverlappingAndForeignTiles) {
  for (int i = 0; i < 2; ++i) {
    const std::string n = std::to_string(i);
    ASSERT_EQ(render("t" + n + ".exr", "--tile " + n + "/2").code, 0);
  }
  ASSERT_EQ(
      run("render " + path("scene.json") + " -o " + path("small.exr") + " --size 64x40 --tile 1/2")
          .code,
      0);
  ASSERT_EQ(render("t1.png", "").code, 0);
  const std::string t0 = path("t0.exr"), t1 = path("t1.exr"), out = path("frame.exr");
  struct Case {
    std::string tiles, message;
  };
  for (const Case& c : {Case{t0, "a tile is missing: no tile holds pixel 0, 32"},
                        Case{t0 + " " + t1 + " " + t1, "overlap"},
                        Case{t0 + " " + path("small.exr"), "64 x 40 frame"},
                        Case{t0 + " " + path("t1.png"), "not an EXR tile"},
                        Case{t0 + " " + path("none.exr"), "none.exr"}}) {
    const Outcome r = run("assemble -o " + out + " " + c.tiles);
    EXPECT_EQ(r.code, 2) << c.tiles << ": " << r.output;
    EXPECT_NE(r.output.find(c.message), std::string::npos) << c.tiles << ": " << r.output;
    EXPECT_FALSE(fs::exists(out)) << c.tiles;
  }
  // The output is checked before any tile is read, and never replaces one.
  EXPECT_EQ(run("assemble -o " + t0 + " " + t0 + " " + t1).code, 2);
  EXPECT_EQ(run("assemble -o " + path("no/frame.exr") + " " + t0 + " " + t1).code, 2);
}

TEST_F(Tiles, TileFlagsAreCheckedBeforeWork) {
  struct Case {
    std::string flags, message;
  };
  for (const Case& c :
       {Case{"--tile 3/3", "--tile 3/3"}, Case{"--tile 1", "expected I/N"},
        Case{"--tile 0/5", "at most 4 tiles"}, Case{"--region 0,0,65,10", "--region 0,0,65,10"},
        Case{"--region 5,5,5,10", "non-empty"}, Case{"--tile 0/2 --region 0,0,8,8", "not both"}}) {
    const Outcome r = render("t.exr", c.flags);
    EXPECT_EQ(r.code, 2) << c.flags << ": " << r.output;
    EXPECT_NE(r.output.find(c.message), std::string::npos) << c.flags << ": " << r.output;
  }
  const Outcome png = render("t.png", "--tile 0/2");
  EXPECT_EQ(png.code, 2);
  EXPECT_NE(png.output.find("a tile (--tile, --region) is written as .exr"), std::string::npos)
      << png.output;
  EXPECT_FALSE(fs::exists(path("t.exr")));
  EXPECT_FALSE(fs::exists(path("t.png")));
}

}  // namespace
