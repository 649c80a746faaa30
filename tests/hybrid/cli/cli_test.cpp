// The thicket executable, run as a user would: exit codes, messages, outputs.
#include <gtest/gtest.h>

#include "../run_thicket.h"

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sys/wait.h>

#include "hybrid/io/mesh_import.h"
#include "render/image_io.h"

namespace {

using thicket::test::Outcome;

Outcome run(const std::string& arguments) { return thicket::test::run_thicket(arguments); }

// Per test, so that tests CTest runs in parallel never share a file.
std::string temp(const std::string& name) {
  return testing::TempDir() + "/cli_" +
         ::testing::UnitTest::GetInstance()->current_test_info()->name() + "_" + name;
}

void write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

const char* kSmallScene = R"({
  "camera": {"eye": [3, 2, 8], "look_at": [0, 0.5, 0], "fov": 30},
  "render": {"width": 64, "height": 48, "spp": 4, "seed": 3},
  "objects": [
    {"name": "plant", "generator": {"type": "sagebrush", "leaves": 3000, "seed": 2}},
    {"name": "ground", "generator": {"type": "terrain", "resolution": 40, "size": 10}}
  ]
})";

TEST(Cli, RenderWritesTheImageAndStats) {
  write(temp("scene.json"), kSmallScene);
  const Outcome r = run("render " + temp("scene.json") + " -o " + temp("out.png") + " --stats " +
                    temp("stats.json"));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_GT(std::filesystem::file_size(temp("out.png")), 100u);
  const auto stats = nlohmann::json::parse(std::ifstream(temp("stats.json")));
  ASSERT_EQ(stats["objects"].size(), 2u);
  EXPECT_EQ(stats["objects"][0]["name"], "plant");
  EXPECT_TRUE(stats["objects"][0].contains("aggregate"));
  EXPECT_TRUE(stats["objects"][1].contains("mesh"));
  EXPECT_GT(stats["triangles"].get<int>(), 0);
}

TEST(Cli, BadInputExitsWithTwoAndNamesTheProblem) {
  write(temp("typo.json"), R"({"render": {"widht": 10}})");
  Outcome r = run("render " + temp("typo.json") + " -o " + temp("typo.png"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find(temp("typo.json") + ": unknown key 'render.widht' (did you mean "
                          "'width'?)"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(temp("typo.png")));

  r = run("render " + temp("missing.json") + " -o " + temp("x.png"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("missing.json: cannot open"), std::string::npos) << r.output;

  write(temp("scene.json"), kSmallScene);
  r = run("render " + temp("scene.json") + " -o /nonexistent-folder/x.png");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("does not exist"), std::string::npos) << r.output;

  r = run("render " + temp("scene.json") + " -o " + temp("x.png") + " --spp 5");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("perfect square"), std::string::npos) << r.output;

  EXPECT_EQ(run("render").code, 2);         // missing arguments
  EXPECT_EQ(run("no-such-command").code, 2);
  EXPECT_EQ(run("--help").code, 0);
}

TEST(Cli, FailedRenderKeepsTheEarlierImage) {
  write(temp("scene.json"), kSmallScene);
  ASSERT_EQ(run("render " + temp("scene.json") + " -o " + temp("keep.png")).code, 0);
  const auto before = std::filesystem::file_size(temp("keep.png"));
  write(temp("bad.json"), R"({"objects": [{"mesh": "nowhere.obj"}]})");
  EXPECT_EQ(run("render " + temp("bad.json") + " -o " + temp("keep.png")).code, 2);
  EXPECT_EQ(std::filesystem::file_size(temp("keep.png")), before);
}

TEST(Cli, ClassifyJsonHasTheDocumentedShape) {
  // A 10-leaf-per-twig soup with two materials, written as OBJ.
  std::ofstream mtl(temp("plant.mtl"));
  mtl << "newmtl leaf\nKd 0.2 0.5 0.1\nnewmtl flower\nKd 0.9 0.8 0.1\n";
  mtl.close();
  std::ofstream obj(temp("plant.obj"));
  obj << "mtllib " << std::filesystem::path(temp("plant.mtl")).filename().string() << "\n";
  // One big quad grid (element detail) and 150 separate small triangles (aggregate).
  for (int j = 0; j < 11; ++j)
    for (int i = 0; i < 11; ++i) obj << "v " << i << " 0 " << j << "\n";
  obj << "usemtl leaf\n";
  for (int j = 0; j < 10; ++j)
    for (int i = 0; i < 10; ++i)
      obj << "f " << j * 11 + i + 1 << " " << j * 11 + i + 2 << " " << (j + 1) * 11 + i + 2 << " "
          << (j + 1) * 11 + i + 1 << "\n";
  for (int e = 0; e < 150; ++e) {
    const double x = e % 10, z = e / 10.0;
    obj << "v " << x << " 2 " << z << "\nv " << x + 0.1 << " 2 " << z << "\nv " << x << " 2.1 "
        << z << "\n";
  }
  for (int e = 0; e < 150; ++e) {
    obj << (e % 3 == 0 ? "usemtl flower\n" : "usemtl leaf\n");
    obj << "f " << 122 + 3 * e << " " << 123 + 3 * e << " " << 124 + 3 * e << "\n";
  }
  obj.close();
  const Outcome r = run("classify " + temp("plant.obj") + " --json");
  ASSERT_EQ(r.code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j["components"], 151);
  ASSERT_EQ(j["element_detail"].size(), 1u);
  EXPECT_EQ(j["element_detail"][0]["faces"], 200);  // 100 quads, triangulated
  EXPECT_EQ(j["element_detail"][0]["vertices"], 121);
  EXPECT_EQ(j["aggregate"]["elements"], 150);
  ASSERT_EQ(j["aggregate"]["groups"].size(), 2u);
  EXPECT_EQ(j["aggregate"]["groups"][0]["count"], 50);  // flowers come first
  EXPECT_NEAR(j["aggregate"]["groups"][0]["mean_color"][0].get<double>(), 0.9, 1e-6);
  EXPECT_EQ(j["aggregate"]["groups"][1]["count"], 100);
}

}  // namespace

namespace {

TEST(Cli, SimplifyMeshAndAggregateEachTheirOwnWay) {
  // A 20x20 grid (800 faces, element detail) and 400 loose triangles (aggregate), as OBJ.
  std::ofstream obj(temp("mixed.obj"));
  for (int j = 0; j <= 20; ++j)
    for (int i = 0; i <= 20; ++i) obj << "v " << i << " 0 " << j << "\n";
  for (int e = 0; e < 400; ++e) {
    const double x = e % 20, z = e / 20;
    obj << "v " << x << " 3 " << z << "\nv " << x + 0.1 << " 3 " << z << "\nv " << x << " 3.1 "
        << z << "\n";
  }
  for (int j = 0; j < 20; ++j)
    for (int i = 0; i < 20; ++i)
      obj << "f " << j * 21 + i + 1 << " " << j * 21 + i + 2 << " " << (j + 1) * 21 + i + 2
          << " " << (j + 1) * 21 + i + 1 << "\n";
  for (int e = 0; e < 400; ++e) {
    obj << "f " << 442 + 3 * e << " " << 443 + 3 * e << " " << 444 + 3 * e << "\n";
  }
  obj.close();
  const Outcome r = run("simplify " + temp("mixed.obj") + " -o " + temp("mixed.ply") +
                        " --faces 200 --lambda 0.25");
  ASSERT_EQ(r.code, 0) << r.output;
  const Outcome c = run("classify " + temp("mixed.ply") + " --json");
  ASSERT_EQ(c.code, 0) << c.output;
  const auto j = nlohmann::json::parse(c.output);
  ASSERT_EQ(j["element_detail"].size(), 1u);
  EXPECT_LE(j["element_detail"][0]["faces"].get<int>(), 200);
  EXPECT_GE(j["element_detail"][0]["faces"].get<int>(), 180);  // decimation stops at the target
  // lambda = 0.25 and no band (a static asset): the elements with x < 0.25, 100 of 400.
  EXPECT_EQ(j["aggregate"]["elements"], 100);
}

TEST(Cli, SimplifySceneWritesOnePlyPerObject) {
  write(temp("scene.json"), kSmallScene);
  std::filesystem::remove_all(temp("frame"));
  const Outcome r = run("simplify " + temp("scene.json") + " -o " + temp("frame"));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(std::filesystem::exists(temp("frame") + "/plant.ply"));
  EXPECT_TRUE(std::filesystem::exists(temp("frame") + "/ground.ply"));
  EXPECT_EQ(run("simplify " + temp("scene.json") + " -o " + temp("frame") + " --faces 10").code, 2);
  EXPECT_EQ(run("simplify " + temp("nothing.obj") + " -o " + temp("x.ply")).code, 2);
}

}  // namespace

namespace {

TEST(Cli, FramesAlongTheCameraPath) {
  // The camera recedes from 3 to 40 units over frames 0..4: the plant's lambda must fall.
  write(temp("path.json"), R"({
    "camera": {"look_at": [0, 0.5, 0], "fov": 30,
               "path": [{"frame": 0, "eye": [0, 1, 3]}, {"frame": 4, "eye": [0, 1, 40]}]},
    "render": {"width": 48, "height": 36, "spp": 1},
    "objects": [{"name": "plant", "generator": {"type": "sagebrush", "leaves": 3000}}]
  })");
  const Outcome r = run("render " + temp("path.json") + " -o " + temp("f##.png") +
                        " --frames 0:4 --stats " + temp("path-stats.json"));
  ASSERT_EQ(r.code, 0) << r.output;
  for (int f = 0; f <= 4; ++f) {
    EXPECT_TRUE(std::filesystem::exists(temp("f0" + std::to_string(f) + ".png"))) << f;
  }
  const auto stats = nlohmann::json::parse(std::ifstream(temp("path-stats.json")));
  ASSERT_EQ(stats["frames"].size(), 5u);
  double previous = 2.0;
  for (const auto& frame : stats["frames"]) {
    const double lambda = frame["objects"][0]["aggregate"]["lambda"].get<double>();
    EXPECT_LE(lambda, previous);  // never more detail as the camera moves away
    previous = lambda;
  }
  EXPECT_LT(previous, 0.5);
  EXPECT_EQ(run("render " + temp("path.json") + " -o " + temp("g.png") + " --frames 3:1").code, 2);
}

TEST(Cli, SameImageOnOneAndTwoThreads) {
  write(temp("scene.json"), kSmallScene);
  ASSERT_EQ(run("render " + temp("scene.json") + " -o " + temp("t1.exr") + " --threads 1").code, 0);
  ASSERT_EQ(run("render " + temp("scene.json") + " -o " + temp("t2.exr") + " --threads 2").code, 0);
  // Every channel bit for bit (the files differ only in OpenEXR's DateTime header).
  const thicket::render::Image a = thicket::render::read_image(temp("t1.exr"));
  const thicket::render::Image b = thicket::render::read_image(temp("t2.exr"));
  ASSERT_EQ(a.rgb.size(), 64u * 48 * 3);
  EXPECT_TRUE(a.rgb == b.rgb);
  EXPECT_TRUE(a.alpha == b.alpha);
}

}  // namespace

namespace {

TEST(Cli, CompareReportsErrorsAndRejectsMismatchedImages) {
  write(temp("scene.json"), kSmallScene);
  ASSERT_EQ(run("render " + temp("scene.json") + " -o " + temp("c1.exr")).code, 0);
  ASSERT_EQ(run("render " + temp("scene.json") + " -o " + temp("c2.exr") + " --seed 9").code, 0);
  Outcome same = run("compare " + temp("c1.exr") + " " + temp("c1.exr") + " --json");
  ASSERT_EQ(same.code, 0) << same.output;
  const auto j = nlohmann::json::parse(same.output);
  EXPECT_EQ(j["rmse"], 0.0);  // an image against itself
  EXPECT_EQ(j["ssim"], 1.0);
  Outcome other = run("compare " + temp("c1.exr") + " " + temp("c2.exr") + " --json --heatmap " +
                      temp("heat.png"));
  ASSERT_EQ(other.code, 0) << other.output;
  EXPECT_GT(nlohmann::json::parse(other.output)["rmse"].get<double>(), 0.0);  // another seed
  EXPECT_TRUE(std::filesystem::exists(temp("heat.png")));
  ASSERT_EQ(run("render " + temp("scene.json") + " -o " + temp("c3.png") + " --spp 1").code, 0);
  // Another size, for the mismatch below; a coarse rock, as its detail plays no part here.
  write(temp("small.json"), R"({"render": {"width": 8, "height": 8}, "objects":
                               [{"generator": {"type": "rock", "segments": 16, "rings": 8}}]})");
  ASSERT_EQ(run("render " + temp("small.json") + " -o " + temp("c4.png")).code, 0);
  Outcome mismatch = run("compare " + temp("c3.png") + " " + temp("c4.png"));
  EXPECT_EQ(mismatch.code, 2);
  EXPECT_NE(mismatch.output.find("differ in size"), std::string::npos) << mismatch.output;
  EXPECT_EQ(run("compare " + temp("c1.exr") + " " + temp("none.exr")).code, 2);
}

}  // namespace

namespace {

// A scene of one shrub placed twice by instances: stats report each instance, and a simplified
// frame writes each instance where it stands.
TEST(Cli, InstancesRenderAndSimplifyOneByOne) {
  write(temp("forest.json"), R"({
    "camera": {"eye": [0, 2, 9], "look_at": [0, 0.5, 0], "fov": 30},
    "render": {"width": 64, "height": 48, "spp": 4},
    "objects": [{"name": "shrub", "generator": {"type": "sagebrush", "leaves": 3000}}],
    "instances": [{"object": "shrub", "name": "near", "position": [-1, 0, 2]},
                  {"object": "shrub", "name": "far", "position": [6, 0, -60], "rotation": [0, 90, 0]}]
  })");
  const Outcome r = run("render " + temp("forest.json") + " -o " + temp("forest.png") +
                        " --stats " + temp("forest-stats.json"));
  ASSERT_EQ(r.code, 0) << r.output;
  const auto stats = nlohmann::json::parse(std::ifstream(temp("forest-stats.json")));
  const auto& objects = stats["objects"];
  ASSERT_EQ(objects.size(), 3u);
  EXPECT_TRUE(objects[0]["skipped"].get<bool>());  // the prototype
  EXPECT_EQ(objects[1]["name"], "near");
  EXPECT_EQ(objects[2]["name"], "far");
  EXPECT_GT(objects[1]["aggregate"]["lambda"].get<double>(),
            objects[2]["aggregate"]["lambda"].get<double>());
  EXPECT_EQ(stats["instances"].get<int>(), 2);

  std::filesystem::remove_all(temp("forest"));
  const Outcome s = run("simplify " + temp("forest.json") + " -o " + temp("forest"));
  ASSERT_EQ(s.code, 0) << s.output;
  EXPECT_FALSE(std::filesystem::exists(temp("forest") + "/shrub.ply"));
  const thicket::hybrid::TriangleSoup far = thicket::hybrid::load_mesh(temp("forest") + "/far.ply");
  const thicket::hybrid::TriangleSoup near = thicket::hybrid::load_mesh(temp("forest") + "/near.ply");
  EXPECT_LT(far.face_count(), near.face_count());
  // World space: the far shrub's leaves all lie around z = -60, the near one's around z = 2.
  for (size_t v = 0; v < far.vertex_count(); ++v) EXPECT_NEAR(far.positions[3 * v + 2], -60.f, 1.f);
  for (size_t v = 0; v < near.vertex_count(); ++v) EXPECT_NEAR(near.positions[3 * v + 2], 2.f, 1.f);
}

}  // namespace
