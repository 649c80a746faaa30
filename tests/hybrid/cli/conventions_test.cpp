// The command line's conventions (hybrid/cli/cli_conventions.h), run as a user would: version,
// suggestions, checks before work, one rule for outputs, overrides, compare as a gate, notes and
// the cache folder. Each test asserts the exit code and the message.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>
#include <sys/stat.h>
#include <sys/wait.h>

#include "../run_thicket.h"
#include "render/image_io.h"

namespace {

namespace fs = std::filesystem;

using thicket::test::Outcome;
using thicket::test::run_command;

Outcome run(const std::string& arguments, const std::string& environment = "") {
  return thicket::test::run_thicket(arguments, environment);
}

// A folder of the test's own, emptied first (tests run in parallel).
std::string folder() {
  const std::string dir = testing::TempDir() + "/conventions_" +
                          ::testing::UnitTest::GetInstance()->current_test_info()->name();
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// A rock small on screen (decimated, so a progressive mesh is recorded) and grass.
const char* kScene = R"({
  "camera": {"eye": [0, 1, 9], "look_at": [0, 0.3, 0], "fov": 30},
  "render": {"width": 48, "height": 32, "spp": 1, "seed": 3},
  "objects": [{"name": "rock", "generator": {"type": "rock", "radius": 0.6, "segments": 48,
                                            "rings": 24}}]
})";

TEST(CliConventions, VersionEverywhere) {
  const Outcome v = run("--version");
  EXPECT_EQ(v.code, 0);
  EXPECT_TRUE(std::regex_search(v.output, std::regex("^thicket [0-9]+\\.[0-9]+\\.[0-9]+")))
      << v.output;
  const std::string dir = folder();
  write(dir + "/s.json", kScene);
  const Outcome r = run("render " + dir + "/s.json -o " + dir + "/a.png --stats " + dir +
                        "/st.json --spp 4 --seed 7 --threads 1 --no-cache");
  ASSERT_EQ(r.code, 0) << r.output;
  const auto stats = nlohmann::json::parse(std::ifstream(dir + "/st.json"));
  EXPECT_EQ(v.output, "thicket " + stats["version"].get<std::string>() +
                          (stats["commit"].get<std::string>().empty()
                               ? ""
                               : " " + stats["commit"].get<std::string>()) +
                          "\n");
  EXPECT_EQ(stats["settings"]["width"], 48);
  EXPECT_EQ(stats["settings"]["height"], 32);
  EXPECT_EQ(stats["settings"]["spp"], 4);
  EXPECT_EQ(stats["settings"]["seed"], 7);
  EXPECT_EQ(stats["settings"]["threads"], 1);
  // One schema for a still and an animation: the run's times and a "frames" array.
  ASSERT_EQ(stats["frames"].size(), 1u);
  EXPECT_EQ(stats["frames"][0]["image"], dir + "/a.png");
  EXPECT_GT(stats["import_seconds"].get<double>(), 0.0);
  EXPECT_GE(stats["total_seconds"].get<double>(), stats["import_seconds"].get<double>());
}

TEST(CliConventions, MistypedSubcommandsAndFlagsGetSuggestions) {
  Outcome r = run("rendr x.json -o x.png");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.output, "unknown subcommand 'rendr' (did you mean 'render'?)")) << r.output;
  r = run("render x.json -o x.png --sp 4");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.output, "unknown flag '--sp' (did you mean '--spp'?)")) << r.output;
  r = run("compare a.png b.png --fail-rsme 1");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.output, "(did you mean '--fail-rmse'?)")) << r.output;
}

TEST(CliConventions, HelpShowsDefaultsAndTheLauncherHelpIsTheEngines) {
  const Outcome pack = run("pack --help");
  EXPECT_EQ(pack.code, 0);
  EXPECT_TRUE(contains(pack.output, "=1024")) << pack.output;  // --chunk's default
  EXPECT_TRUE(contains(pack.output, "--quiet"));
  const Outcome render = run("render --help");
  EXPECT_TRUE(contains(render.output, "--cache-dir"));
  EXPECT_TRUE(contains(render.output, "--size"));
  // `thicket --help` is answered by the launcher without starting the engine: its text must be
  // the engine's own.
  const std::string engine = fs::path(THICKET_EXECUTABLE).parent_path().string() + "/thicket-engine";
  const Outcome top = run("--help");
  const std::string engine_help = run_command(engine + " --help").output;
  EXPECT_EQ(top.code, 0);
  EXPECT_EQ(top.output, engine_help);
}

TEST(CliConventions, FlagValuesAreCheckedBeforeAnyWork) {
  const std::string dir = folder();
  write(dir + "/s.json", kScene);
  const std::string render = "render " + dir + "/s.json -o " + dir + "/a.png ";
  for (const auto& [flag, message] :
       std::vector<std::pair<std::string, std::string>>{{"--spp 0", "perfect square"},
                                                        {"--spp -3", "perfect square"},
                                                        {"--spp 5", "perfect square"},
                                                        {"--threads -1", ">= 0"},
                                                        {"--seed -5", ">= 0"},
                                                        {"--size 0x10", "WIDTHxHEIGHT"},
                                                        {"--size 10", "WIDTHxHEIGHT"},
                                                        {"--max-memory 0.5", "at least 1K"},
                                                        {"--eye 1,2", "three numbers"}}) {
    const Outcome r = run(render + flag);
    EXPECT_EQ(r.code, 2) << flag;
    EXPECT_TRUE(contains(r.output, message)) << flag << ": " << r.output;
  }
  EXPECT_FALSE(fs::exists(dir + "/a.png"));
  const Outcome faces = run("simplify " + dir + "/s.json -o " + dir + "/m.ply --faces -5");
  EXPECT_EQ(faces.code, 2);
  EXPECT_TRUE(contains(faces.output, ">= 1")) << faces.output;
}

// thicket bench fidelity's choices are checked before any asset is prepared.
TEST(CliConventions, BenchFidelityChoicesAreCheckedBeforeAnyWork) {
  const std::string dir = folder();
  const Outcome unknown = run("bench fidelity --assets sagebrush,oak --out " + dir + "/out");
  EXPECT_EQ(unknown.code, 2);
  EXPECT_TRUE(contains(unknown.output, "--assets: unknown fidelity asset 'oak'")) << unknown.output;
  EXPECT_TRUE(contains(unknown.output, "shrub-dense")) << unknown.output;
  const Outcome both =
      run("bench fidelity --occluders on --visibility-correction on --out " + dir + "/out");
  EXPECT_EQ(both.code, 2);
  EXPECT_TRUE(contains(both.output, "cannot be used with --occluders on")) << both.output;
  EXPECT_FALSE(fs::exists(dir + "/out/fidelity-summary.md"));
}

// thicket bench forest's sizes are checked before any prototype is packed.
TEST(CliConventions, BenchForestSizesAreCheckedBeforeAnyWork) {
  const std::string dir = folder();
  const Outcome few = run("bench forest --instances 3 --prototypes 5 --cache " + dir +
                          "/plants --out " + dir + "/out");
  EXPECT_EQ(few.code, 2);
  EXPECT_TRUE(contains(few.output, "--instances (3) must be at least --prototypes (5)"))
      << few.output;
  EXPECT_FALSE(fs::exists(dir + "/plants"));
  EXPECT_FALSE(fs::exists(dir + "/out/forest-summary.md"));
  const Outcome none = run("bench forest --prototypes 0 --out " + dir + "/out");
  EXPECT_EQ(none.code, 2);
}

TEST(CliConventions, OutputsAreCheckedBeforeTheInputIsRead) {
  const std::string dir = folder();
  // The input does not exist: an error about the output proves the output was checked first.
  Outcome r = run("simplify " + dir + "/missing.obj -o -");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.output, "-o -: must end in one of .ply .obj .off .gltf .glb .hair")) << r.output;
  r = run("render " + dir + "/missing.json -o " + dir + "/no/such/a.png");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.output, "the output folder " + dir + "/no/such does not exist"))
      << r.output;
}

TEST(CliConventions, OneRuleForMissingOutputFolders) {
  const std::string dir = folder();
  write(dir + "/s.json", kScene);
  const std::string missing = dir + "/none";
  const std::string message = "the output folder " + missing + " does not exist";
  for (const std::string& command :
       {"render " + dir + "/s.json -o " + missing + "/a.png",
        "simplify " + dir + "/s.json -o " + missing + "/out",
        "pack --generator grass --leaves 10 -o " + missing + "/g.thkel",
        "compare " + dir + "/s.json " + dir + "/s.json --heatmap " + missing + "/h.png"}) {
    const Outcome r = run(command);
    EXPECT_EQ(r.code, 2) << command;
    EXPECT_TRUE(contains(r.output, message)) << command << ": " << r.output;
  }
  EXPECT_FALSE(fs::exists(missing));
  // An output that is itself a folder is created inside an existing one; a file name is refused.
  Outcome r = run("simplify " + dir + "/s.json -o " + dir + "/scene.ply");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.output, "names a file, but this output is a folder")) << r.output;
  EXPECT_FALSE(fs::exists(dir + "/scene.ply"));
  r = run("simplify " + dir + "/s.json -o " + dir + "/frame --no-cache");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(fs::exists(dir + "/frame/rock.ply"));
}

TEST(CliConventions, ImageFormatsAreOpenImageIOsAndCaseInsensitive) {
  const std::string dir = folder();
  write(dir + "/s.json", kScene);
  for (const std::string name : {"a.PNG", "a.jpg", "a.tif", "a.hdr"}) {
    const Outcome r = run("render " + dir + "/s.json -o " + dir + "/" + name + " --no-cache -q");
    ASSERT_EQ(r.code, 0) << name << ": " << r.output;
    const thicket::render::Image image = thicket::render::read_image(dir + "/" + name);
    EXPECT_EQ(image.width, 48) << name;
    EXPECT_EQ(image.height, 32) << name;
  }
  // Display formats are sRGB-encoded like PNG: the JPEG and the PNG agree to JPEG's loss.
  const auto png = thicket::render::read_image(dir + "/a.PNG");
  const auto jpg = thicket::render::read_image(dir + "/a.jpg");
  double difference = 0;
  for (size_t i = 0; i < png.rgb.size(); ++i) difference += std::abs(png.rgb[i] - jpg.rgb[i]);
  EXPECT_LT(difference / png.rgb.size(), 0.03);  // linear JPEG values would be ~0.1 darker
  const Outcome bad = run("render " + dir + "/s.json -o " + dir + "/a.xyz");
  EXPECT_EQ(bad.code, 2);
  EXPECT_TRUE(contains(bad.output, "OpenImageIO has no writer for '.xyz'")) << bad.output;
}

TEST(CliConventions, AnOutputNeverReplacesAnInput) {
  const std::string dir = folder();
  write(dir + "/s.json", kScene);
  const std::string scene = dir + "/s.json";
  Outcome r = run("render " + scene + " -o " + dir + "/a.png --stats " + scene);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.output, "is an input of this run")) << r.output;
  write(dir + "/tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  r = run("simplify " + dir + "/tri.obj -o " + dir + "/tri.obj");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.output, "is an input of this run")) << r.output;
  EXPECT_EQ(fs::file_size(dir + "/tri.obj"), 32u);
  ASSERT_EQ(run("render " + scene + " -o " + dir + "/a.png --no-cache -q").code, 0);
  r = run("compare " + dir + "/a.png " + dir + "/a.png --heatmap " + dir + "/a.png");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.output, "is an input of this run")) << r.output;
  // A scene's mesh is an input too.
  write(dir + "/m.json", R"({"objects": [{"mesh": "tri.obj"}]})");
  r = run("render " + dir + "/m.json -o " + dir + "/tri.obj");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(fs::file_size(dir + "/tri.obj"), 32u);
}

// The fraction of the image the object covers.
double coverage(const std::string& exr) {
  const thicket::render::Image image = thicket::render::read_image(exr);
  double hit = 0;
  for (float a : image.alpha) hit += a;
  return hit / image.alpha.size();
}

// How much of the object touches the image's border (0: all of it is inside the frame).
double border_coverage(const std::string& exr) {
  const thicket::render::Image image = thicket::render::read_image(exr);
  double hit = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const bool border = x == 0 || y == 0 || x == image.width - 1 || y == image.height - 1;
      if (border) hit += image.alpha[size_t(y) * image.width + x];
    }
  }
  return hit;
}

TEST(CliConventions, OverridesAndAFramingCameraForSceneWithoutOne) {
  const std::string dir = folder();
  // A rock of radius 20 at the origin: the old default eye (0, 0, 5) sat inside it.
  write(dir + "/nocam.json", R"({"render": {"width": 40, "height": 30, "spp": 1},
    "objects": [{"generator": {"type": "rock", "radius": 20, "segments": 48, "rings": 24}}]})");
  Outcome r = run("render " + dir + "/nocam.json -o " + dir + "/a.exr --no-cache");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "the scene has no camera")) << r.output;
  // Framed: the whole rock is inside the image (nothing on its border) and fills a good part
  // of it (its bounding box fits the view with 5 % to spare; a round rock covers less).
  EXPECT_EQ(border_coverage(dir + "/a.exr"), 0.0);
  EXPECT_GT(coverage(dir + "/a.exr"), 0.15);
  // --eye inside the rock is the user's choice: every pixel sees rock.
  r = run("render " + dir + "/nocam.json -o " + dir + "/b.exr --eye 0,0,5 --no-cache");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_FALSE(contains(r.output, "the scene has no camera"));
  EXPECT_GT(coverage(dir + "/b.exr"), 0.99);
  // --size and --set go through the scene reader, with its checks.
  r = run("render " + dir + "/nocam.json -o " + dir + "/c.exr --size 20x10 --set render.spp=4 "
          "--stats " + dir + "/c.json --no-cache");
  ASSERT_EQ(r.code, 0) << r.output;
  const auto stats = nlohmann::json::parse(std::ifstream(dir + "/c.json"));
  EXPECT_EQ(stats["settings"]["width"], 20);
  EXPECT_EQ(stats["settings"]["height"], 10);
  EXPECT_EQ(stats["settings"]["spp"], 4);
  r = run("render " + dir + "/nocam.json -o " + dir + "/d.exr --set render.spp=3");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.output, "render.spp must be a perfect square")) << r.output;
  r = run("render " + dir + "/nocam.json -o " + dir + "/d.exr --set camera.fvo=10");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.output, "unknown key 'camera.fvo' (did you mean 'fov'?)")) << r.output;
}

// Writes a uniform 8-bit sRGB image whose every channel stores `code` (0-255).
void write_uniform(const std::string& path, int code) {
  thicket::render::Image image;
  image.width = 8, image.height = 8;
  const double e = code / 255.0;
  const double linear = e <= 0.04045 ? e / 12.92 : std::pow((e + 0.055) / 1.055, 2.4);
  image.rgb.assign(3 * 64, static_cast<float>(linear));
  thicket::render::write_image(path, image);
}

TEST(CliConventions, CompareGatesLikeIdiffInLinearOrEncodedValues) {
  const std::string dir = folder();
  write_uniform(dir + "/grey.png", 128);
  write_uniform(dir + "/black.png", 0);
  const std::string pair = "compare " + dir + "/grey.png " + dir + "/black.png --json";
  // Linear light: RMSE = the decoded 128/255 = 0.2158; encoded: 128/255 = 0.50196.
  Outcome r = run(pair);
  ASSERT_EQ(r.code, 0) << r.output;
  auto j = nlohmann::json::parse(r.output);
  EXPECT_NEAR(j["rmse"].get<double>(), 0.2158, 5e-4);
  EXPECT_EQ(j["values"], "linear");
  r = run(pair + " --srgb");
  ASSERT_EQ(r.code, 0) << r.output;
  j = nlohmann::json::parse(r.output);
  EXPECT_NEAR(j["rmse"].get<double>(), 128 / 255.0, 5e-4);
  // Thresholds: crossing one exits 1 and says which.
  r = run("compare " + dir + "/grey.png " + dir + "/black.png --fail-rmse 0.1");
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(contains(r.output, "RMSE 0.21")) << r.output;
  EXPECT_EQ(run("compare " + dir + "/grey.png " + dir + "/black.png --fail-rmse 0.3").code, 0);
  EXPECT_EQ(run("compare " + dir + "/grey.png " + dir + "/black.png --fail-psnr 20").code, 1);
  EXPECT_EQ(run("compare " + dir + "/grey.png " + dir + "/grey.png --fail-ssim 0.999").code, 0);
  // The heat map says what its brightest colour stands for.
  r = run("compare " + dir + "/grey.png " + dir + "/black.png --srgb --heatmap " + dir + "/h.png");
  EXPECT_EQ(r.code, 0);
  EXPECT_TRUE(contains(r.output, "per-pixel RMS error 0.50")) << r.output;
  EXPECT_TRUE(contains(run("compare --help").output, "linear"));
}

TEST(CliConventions, FlagsAndKeysWithoutEffectAreSaid) {
  const std::string dir = folder();
  write(dir + "/s.json", R"({"camera": {"eye": [0, 1, 9], "look_at": [0, 0, 0]},
    "render": {"width": 24, "height": 16, "spp": 1},
    "objects": [{"generator": {"type": "rock", "radius": 0.6, "segments": 24, "rings": 12}, "color": [1, 0, 0]}]})");
  Outcome r = run("render " + dir + "/s.json -o " + dir + "/f#.png --frames 0:1 --no-cache");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "objects[0].color has no effect")) << r.output;
  EXPECT_TRUE(contains(r.output, "no camera.path, so every frame is the same")) << r.output;
  r = run("render " + dir + "/s.json -o " + dir + "/f#.png --frames 0:1 --no-cache --quiet");
  EXPECT_EQ(r.code, 0);
  EXPECT_EQ(r.output, "");  // --quiet: nothing but errors
  r = run("render " + dir + "/s.json -o " + dir + "/m.png --max-memory 2K --no-cache");
  if (r.code == 0) {
    EXPECT_TRUE(contains(r.output, "--max-memory 2K lowered the detail")) << r.output;
  } else {
    EXPECT_EQ(r.code, 2);  // refused with the size it needs
  }
  write(dir + "/tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  r = run("simplify " + dir + "/tri.obj -o " + dir + "/out.obj --lambda 0.5 --no-cache");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "--lambda has no effect")) << r.output;
  ASSERT_EQ(run("pack --generator grass --leaves 200 -o " + dir + "/g.thkel -q").code, 0);
  r = run("simplify " + dir + "/g.thkel -o " + dir + "/g.hair --faces 10 --no-cache");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "--faces has no effect")) << r.output;
}

TEST(CliConventions, VerboseSaysEveryStepWithItsTime) {
  const std::string dir = folder();
  write(dir + "/s.json", kScene);
  const Outcome r = run("render " + dir + "/s.json -o " + dir + "/a.png --no-cache --verbose");
  ASSERT_EQ(r.code, 0) << r.output;
  // Each step's start and its time (normal verbosity prints them only for steps still running
  // after a second, and only on a terminal).
  EXPECT_TRUE(std::regex_search(r.output, std::regex("importing rock \\.\\.\\.")))
      << r.output;
  EXPECT_TRUE(std::regex_search(r.output, std::regex("importing rock: [0-9.]+ s"))) << r.output;
  EXPECT_TRUE(std::regex_search(r.output,
                                std::regex("recording the progressive mesh of rock .*: [0-9.]+ s")))
      << r.output;
  EXPECT_TRUE(std::regex_search(r.output, std::regex("rendering .*a.png .*: [0-9.]+ s")))
      << r.output;
  // Not on a terminal and not verbose: no progress lines at all.
  const Outcome quiet = run("render " + dir + "/s.json -o " + dir + "/b.png --no-cache");
  EXPECT_FALSE(contains(quiet.output, "importing")) << quiet.output;
}

TEST(CliConventions, TheCacheFolderIsOneFolderAndItsProblemsAreSaid) {
  const std::string dir = folder();
  write(dir + "/s.json", kScene);
  const std::string render = "render " + dir + "/s.json -o " + dir + "/a.png -q ";
  // The generated rock's progressive mesh is cached by content in --cache-dir, and read back.
  ASSERT_EQ(run(render + "--cache-dir " + dir + "/cache").code, 0);
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir + "/cache")) files.push_back(e.path());
  ASSERT_EQ(files.size(), 1u);
  EXPECT_EQ(files[0].extension(), ".thkpm");
  const auto written = fs::last_write_time(files[0]);
  ASSERT_EQ(run(render, "THICKET_CACHE_DIR=" + dir + "/cache").code, 0);
  EXPECT_EQ(fs::last_write_time(files[0]), written);  // loaded, not recorded and written again
  // Nothing beside the scene (the old caches went beside the assets).
  for (const auto& e : fs::directory_iterator(dir)) EXPECT_NE(e.path().extension(), ".thkpm");
  // --no-cache neither reads nor writes.
  ASSERT_EQ(run(render + "--no-cache", "THICKET_CACHE_DIR=" + dir + "/other").code, 0);
  EXPECT_FALSE(fs::exists(dir + "/other"));
  // A cache that cannot be made is said once, and the render goes on.
  Outcome r = run("render " + dir + "/s.json -o " + dir + "/b.png", "THICKET_CACHE_DIR=/proc/none");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "the cache folder /proc/none cannot be used")) << r.output;
  EXPECT_EQ(r.output.find("cannot be used"), r.output.rfind("cannot be used"));
  // One the user names must work.
  r = run(render + "--cache-dir /proc/none");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.output, "--cache-dir /proc/none: cannot be created")) << r.output;
}

}  // namespace

namespace {

TEST(CliReliability, AFullDiskNeverReplacesAGoodImage) {
  const std::string dir = folder();
  write(dir + "/s.json", kScene);
  ASSERT_EQ(run("render " + dir + "/s.json -o " + dir + "/a.png --no-cache -q").code, 0);
  const auto before = fs::file_size(dir + "/a.png");
  // A file-size limit below the image's size stands for a full disk (write() fails with EFBIG).
  const Outcome full = run_command("sh -c \"trap '' XFSZ; ulimit -f 1; " +
                                   std::string(THICKET_EXECUTABLE) + " render " + dir +
                                   "/s.json -o " + dir + "/a.png --no-cache --size 300x200\"");
  const int status = full.code;
  const std::string& output = full.output;
  EXPECT_NE(status, 0) << output;
  EXPECT_TRUE(contains(output, "a.png")) << output;
  EXPECT_EQ(fs::file_size(dir + "/a.png"), before);  // the earlier image, whole
  for (const auto& e : fs::directory_iterator(dir)) {
    EXPECT_FALSE(contains(e.path().filename().string(), ".thk-")) << e.path();
  }
}

// Rocks in these tests are small (the default one has 204,000 triangles, minutes of decimation
// under the sanitizers): they are about names, notes and framing.
TEST(CliReliability, ObjectNamesNeverBecomePaths) {
  const std::string dir = folder();
  write(dir + "/s.json", R"({"camera": {"eye": [0, 1, 9], "look_at": [0, 0, 0]},
    "render": {"width": 24, "height": 16, "spp": 1},
    "objects": [
      {"name": "../../escaped", "generator": {"type": "rock", "radius": 0.5, "segments": 24, "rings": 12}},
      {"name": "a/b", "generator": {"type": "rock", "radius": 0.5, "seed": 2, "segments": 24, "rings": 12}},
      {"name": "dup", "generator": {"type": "rock", "radius": 0.5, "seed": 3, "segments": 24, "rings": 12}},
      {"name": "dup", "generator": {"type": "rock", "radius": 0.5, "seed": 4, "segments": 24, "rings": 12}}]})");
  fs::create_directories(dir + "/x/y");
  const Outcome r = run("simplify " + dir + "/s.json -o " + dir + "/x/y/out --no-cache");
  ASSERT_EQ(r.code, 0) << r.output;
  size_t files = 0;
  for (const auto& e : fs::directory_iterator(dir + "/x/y/out")) {
    if (e.path().filename() == "scene.gltf") continue;  // the manifest of every object
    EXPECT_EQ(e.path().extension(), ".ply");
    ++files;
  }
  EXPECT_EQ(files, 4u);  // one per object: nothing overwritten, nothing in a subfolder
  EXPECT_TRUE(fs::exists(dir + "/x/y/out/scene.gltf"));
  EXPECT_TRUE(fs::exists(dir + "/x/y/out/dup.ply"));
  EXPECT_TRUE(fs::exists(dir + "/x/y/out/dup-2.ply"));
  EXPECT_FALSE(fs::exists(dir + "/x/escaped.ply"));
  EXPECT_FALSE(fs::exists(dir + "/x/y/escaped.ply"));
}

}  // namespace

namespace {

TEST(CliReliability, InputsThatAskForHugeMemoryOrBlockAreRefused) {
  const std::string dir = folder();
  write(dir + "/s.json", kScene);
  // A legal size whose pixels alone need 120 GiB: refused before any import.
  Outcome r = run("render " + dir + "/s.json -o " + dir + "/a.png --size 65536x65536");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.output, "a 65536 x 65536 image needs")) << r.output;
  // A FIFO as a scene would block a plain read for ever.
  ASSERT_EQ(::mkfifo((dir + "/fifo.json").c_str(), 0600), 0);
  r = run("render " + dir + "/fifo.json -o " + dir + "/a.png");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.output, "not a regular file")) << r.output;
  ASSERT_EQ(::mkfifo((dir + "/fifo.thkel").c_str(), 0600), 0);
  write(dir + "/e.json", R"({"objects": [{"elements": "fifo.thkel"}]})");
  r = run("render " + dir + "/e.json -o " + dir + "/a.png");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.output, "not a regular file")) << r.output;
  // Duplicate keys (the JSON library keeps the last silently) and numbers beyond a double.
  write(dir + "/dup.json", R"({"render": {"spp": 4, "spp": 16}, "objects": []})");
  r = run("render " + dir + "/dup.json -o " + dir + "/a.png");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.output, "dup.json: the key 'spp' is given twice")) << r.output;
  write(dir + "/big.json", R"({"camera": {"fov": 1e400}, "objects": []})");
  r = run("render " + dir + "/big.json -o " + dir + "/a.png");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.output, "big.json:1: the number 1e400 is beyond")) << r.output;
}

TEST(CliReliability, AHugeImageHeaderIsRefusedBeforeAllocating) {
  const std::string dir = folder();
  // A PNG (signature, IHDR claiming 60000 x 60000 RGB, an empty IDAT, IEND; each chunk with its
  // CRC-32): 57 bytes that ask for 10 GB of pixels.
  const unsigned char png[] = {
      0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a, 0x00, 0x00, 0x00, 0x0d, 0x49, 0x48, 0x44,
      0x52, 0x00, 0x00, 0xea, 0x60, 0x00, 0x00, 0xea, 0x60, 0x08, 0x02, 0x00, 0x00, 0x00, 0x0f,
      0xb0, 0xe2, 0x15, 0x00, 0x00, 0x00, 0x00, 0x49, 0x44, 0x41, 0x54, 0x35, 0xaf, 0x06, 0x1e,
      0x00, 0x00, 0x00, 0x00, 0x49, 0x45, 0x4e, 0x44, 0xae, 0x42, 0x60, 0x82};
  std::ofstream(dir + "/huge.png", std::ios::binary)
      .write(reinterpret_cast<const char*>(png), sizeof png);
  write_uniform(dir + "/small.png", 10);
  const Outcome r = run("compare " + dir + "/huge.png " + dir + "/small.png");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.output, "huge.png")) << r.output;
  EXPECT_TRUE(contains(r.output, "60000 x 60000")) << r.output;
}

}  // namespace

namespace {

// One big polygon: simplify --error measured a 100-gon for 17.6 s and a 1,000-gon for minutes
// (a fan of slivers through one corner, sampled by CGAL's grid at 60,000 points each and queried
// against boxes that all held the centre). Triangulated in layers and measured with bounded
// samples, both take seconds: the timeout below (ten times the slowest measured run on a loaded
// machine, 3.7 s) fails the old way.
TEST(CliReliability, OneBigPolygonSimplifiesToAnErrorBoundInSeconds) {
  const std::string dir = folder();
  std::ofstream obj(dir + "/disc.obj");
  const int n = 1000;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n;
    obj << "v " << std::cos(a) << " " << std::sin(a) << " 0\n";
  }
  obj << "f";
  for (int i = 1; i <= n; ++i) obj << " " << i;
  obj << "\n";
  obj.close();
  // Every corner kept: tinyobjloader counts a face's corners in a byte (1,000 read as 232).
  Outcome r = run("classify " + dir + "/disc.obj");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "with 998 faces")) << r.output;
  r = run_command("timeout 40 " + std::string(THICKET_EXECUTABLE) + " simplify " + dir +
                  "/disc.obj -o " + dir + "/out.obj --error 0.01 --no-cache");
  EXPECT_EQ(r.code, 0) << r.output;  // timeout exits 124
  EXPECT_TRUE(contains(r.output, "998 -> ")) << r.output;
}

}  // namespace
