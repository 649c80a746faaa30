// thicket-render (hybrid/lean/render_main.cpp), which the launcher runs for `thicket render
// --tile` and `--region`: it loads none of OpenImageIO's libraries, writes a part whose every
// pixel and window thicket-engine's part has, and hands the engine what it does not do itself
// (a whole frame, a textured scene, help and usage errors) with the engine's own result.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "../run_thicket.h"
#include "render/image_io.h"

namespace {

namespace fs = std::filesystem;
using thicket::render::Image;
using thicket::test::Outcome;
using thicket::test::run_command;

std::string beside_launcher(const std::string& program) {
  return (fs::path(THICKET_EXECUTABLE).parent_path() / program).string();
}

using thicket::test::contents;

template <typename T>
bool same_bytes(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

class RenderEngine : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) /
           ("thicket_render_engine_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    // An aggregate (stochastic simplification, its elements mapped from the prepared cache), a
    // decimated rock and a terrain, every channel of the EXR.
    write_scene("scene.json", "false");
    write_scene("cards.json", "true");  // the plant as cards: a texture, generated at import
  }
  void TearDown() override { fs::remove_all(dir_); }
  void write_scene(const std::string& name, const std::string& cards) {
    std::ofstream(path(name)) << R"({
      "camera": {"eye": [3, 2, 8], "look_at": [0, 0.5, 0], "fov": 30},
      "render": {"width": 64, "height": 50, "spp": 4, "seed": 3},
      "objects": [
        {"name": "plant", "generator": {"type": "sagebrush", "leaves": 3000, "seed": 2,
                                        "cards": )" << cards << R"(}},
        {"name": "rock", "position": [-1.2, 0, -0.3],
         "generator": {"type": "rock", "radius": 0.4, "segments": 100, "rings": 60, "seed": 1}},
        {"name": "ground", "generator": {"type": "terrain", "resolution": 40, "size": 10}}
      ]})";
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  // `thicket ARGUMENTS` through the launcher, and thicket-engine with the same arguments; the
  // outputs' names (which the messages name) made the same.
  std::pair<Outcome, Outcome> both(const std::string& arguments, const std::string& out_a,
                                   const std::string& out_b) {
    Outcome a = thicket::test::run_thicket(arguments + " -o " + out_a);
    Outcome b = run_command(beside_launcher("thicket-engine") + " " + arguments + " -o " + out_b);
    for (auto [outcome, out] : {std::pair{&a, out_a}, std::pair{&b, out_b}}) {
      for (size_t at; (at = outcome->output.find(out)) != std::string::npos;)
        outcome->output.replace(at, out.size(), "OUT");
    }
    return {a, b};
  }
  fs::path dir_;
};

TEST_F(RenderEngine, LinksNoneOfOpenImageIOsLibraries) {
  const Outcome libraries = run_command("ldd " + beside_launcher("thicket-render"));
  ASSERT_EQ(libraries.code, 0) << libraries.output;
  EXPECT_EQ(libraries.output.find("libOpenImageIO"), std::string::npos) << libraries.output;
  EXPECT_NE(libraries.output.find("libembree"), std::string::npos) << libraries.output;
  // The engine does link it: the check above is not vacuous.
  const Outcome engine = run_command("ldd " + beside_launcher("thicket-engine"));
  EXPECT_NE(engine.output.find("libOpenImageIO"), std::string::npos) << engine.output;
}

// A tile and a region through the launcher (thicket-render) and through the engine, from one
// prepared cache: the same windows and the same value in every channel of every pixel, as
// OpenImageIO reads them; the files differ (the engine compresses), so the lean program wrote
// its own.
TEST_F(RenderEngine, WritesThePartTheEngineWrites) {
  const std::string cache = " --cache-dir " + path("cache");
  ASSERT_EQ(thicket::test::run_thicket("prepare " + path("scene.json") + cache).code, 0);
  for (const char* part : {"--tile 1/3", "--region 5,7,41,33"}) {
    SCOPED_TRACE(part);
    const auto [a, b] = both("render " + path("scene.json") + " " + std::string(part) + cache + " --quiet",
                             path("lean.exr"), path("engine.exr"));
    ASSERT_EQ(a.code, 0) << a.output;
    ASSERT_EQ(b.code, 0) << b.output;
    EXPECT_EQ(a.output, b.output);
    EXPECT_NE(contents(path("lean.exr")), contents(path("engine.exr")));
    const Image x = thicket::render::read_image(path("lean.exr"));
    const Image y = thicket::render::read_image(path("engine.exr"));
    EXPECT_EQ(x.width, y.width);
    EXPECT_EQ(x.height, y.height);
    EXPECT_EQ(x.x, y.x);
    EXPECT_EQ(x.y, y.y);
    EXPECT_EQ(x.full_width, 64);
    EXPECT_EQ(x.full_height, 50);
    EXPECT_EQ(x.full_width, y.full_width);
    EXPECT_EQ(x.full_height, y.full_height);
    EXPECT_LT(x.width * x.height, 64 * 50);  // a part
    EXPECT_TRUE(same_bytes(x.rgb, y.rgb));
    EXPECT_FALSE(y.alpha.empty());
    EXPECT_TRUE(same_bytes(x.alpha, y.alpha));
    EXPECT_TRUE(same_bytes(x.depth, y.depth));
    EXPECT_TRUE(same_bytes(x.object_id, y.object_id));
    EXPECT_TRUE(same_bytes(x.lambda, y.lambda));
  }
  // It reads what the engine's prepare stored (one build: the same cache keys), importing nothing.
  const Outcome r = thicket::test::run_thicket("render " + path("scene.json") + " --tile 0/3" +
                                               cache + " --verbose -o " + path("verbose.exr"));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(r.output.find("importing "), std::string::npos) << r.output;
  for (const char* object : {"plant", "rock", "ground"}) {
    EXPECT_NE(r.output.find(std::string(object) + ": its import read from "), std::string::npos)
        << object << "\n"
        << r.output;
  }
}

// What thicket-render does not do is the engine's, file for file: a whole frame given to it, a
// textured scene's tile (the cards' texture), a usage error and help.
TEST_F(RenderEngine, HandsWholeFramesTexturesAndUsageErrorsToTheEngine) {
  const std::string cache = " --cache-dir " + path("cache");
  const std::string lean = beside_launcher("thicket-render");
  const std::string engine = beside_launcher("thicket-engine");
  Outcome a = run_command(lean + " render " + path("scene.json") + cache + " -o " + path("a.exr"));
  Outcome b = run_command(engine + " render " + path("scene.json") + cache + " -o " + path("b.exr"));
  ASSERT_EQ(a.code, 0) << a.output;
  ASSERT_EQ(b.code, 0) << b.output;
  EXPECT_EQ(contents(path("a.exr")), contents(path("b.exr")));

  // The cards imported (their texture written at import), then read from the prepared cache
  // (their texture named by their element file).
  for (const bool prepared : {false, true}) {
    SCOPED_TRACE(prepared ? "prepared" : "imported");
    if (prepared) {
      ASSERT_EQ(thicket::test::run_thicket("prepare " + path("cards.json") + cache).code, 0);
    }
    const auto [c, d] = both("render " + path("cards.json") + " --tile 0/2" + cache,
                             path("c.exr"), path("d.exr"));
    ASSERT_EQ(c.code, 0) << c.output;
    ASSERT_EQ(d.code, 0) << d.output;
    EXPECT_EQ(contents(path("c.exr")), contents(path("d.exr")));
    fs::remove(path("c.exr"));
  }

  for (const std::string& arguments :
       {"render " + path("scene.json") + " --tile 3/3", "render " + path("scene.json") +
        " --tile 0/2 --spp 5", "render " + path("missing.json") + " --tile 0/2",
        std::string("render --help --tile 0/2")}) {
    SCOPED_TRACE(arguments);
    const auto [e, f] = both(arguments, path("e.exr"), path("f.exr"));
    EXPECT_EQ(e.code, f.code) << e.output;
    EXPECT_EQ(e.output, f.output);
    EXPECT_FALSE(fs::exists(path("e.exr")));
  }
}

}  // namespace
