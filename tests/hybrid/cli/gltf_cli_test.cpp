// `thicket simplify` writing glTF 2.0: a mesh to .gltf and .glb, a glTF back in, and a scene's
// manifest (DIR/scene.gltf: every copy once, every instance a node, the camera), each file
// checked by Khronos' glTF-Validator.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "../gltf_validator.h"
#include "../run_thicket.h"
#include "hybrid/frame/scene.h"
#include "hybrid/io/gltf_import.h"

namespace thicket::hybrid {
namespace {

class GltfCli : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string name = testing::TempDir() + "/gltf_cli_XXXXXX";
    ASSERT_NE(::mkdtemp(name.data()), nullptr);
    dir_ = name;
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string path(const std::string& name) const { return dir_ + "/" + name; }
  std::string dir_;
};

void save(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

// A unit cube, its six faces in two materials (red top and bottom, blue sides).
void write_cube(const std::string& folder) {
  save(folder + "/cube.mtl", "newmtl red\nKd 1 0 0\nnewmtl blue\nKd 0 0 1\n");
  save(folder + "/cube.obj", R"(mtllib cube.mtl
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
v 0 0 1
v 1 0 1
v 1 1 1
v 0 1 1
usemtl red
f 1 4 3 2
f 5 6 7 8
usemtl blue
f 1 2 6 5
f 2 3 7 6
f 3 4 8 7
f 4 1 5 8
)");
}

TEST_F(GltfCli, SimplifyWritesValidGltfAndReadsItBack) {
  write_cube(dir_);
  for (const char* ext : {".gltf", ".glb"}) {
    const std::string out = path(std::string("cube") + ext);
    const test::Outcome r = test::run_thicket("simplify " + path("cube.obj") + " -o " + out);
    ASSERT_EQ(r.code, 0) << r.output;
    test::expect_valid_gltf(out);
    const GltfAsset first = read_gltf(out);
    ASSERT_EQ(first.meshes.size(), 1u);
    EXPECT_EQ(first.meshes[0].face_count(), 12u);
    // glTF in, glTF out: the same triangles and vertices (a second pass changes nothing).
    const std::string again = path(std::string("again") + ext);
    const test::Outcome s = test::run_thicket("simplify " + out + " -o " + again);
    ASSERT_EQ(s.code, 0) << s.output;
    test::expect_valid_gltf(again);
    const GltfAsset second = read_gltf(again);
    EXPECT_EQ(second.meshes[0].face_count(), first.meshes[0].face_count());
    EXPECT_EQ(second.meshes[0].vertex_count(), first.meshes[0].vertex_count());
    EXPECT_EQ(second.meshes[0].positions, first.meshes[0].positions);
  }
}

TEST_F(GltfCli, BrokenGltfExitsWithTwo) {
  save(path("bad.gltf"), R"({"asset": {"version": "2.0"}, "scenes": [{"nodes": [0]}],
    "nodes": [{"mesh": 0}], "meshes": [{"primitives": [{"attributes": {"POSITION": 3}}]}]})");
  const test::Outcome r =
      test::run_thicket("simplify " + path("bad.gltf") + " -o " + path("o.glb"));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(
      r.output.find(path("bad.gltf") + ": mesh 0 primitive 0 POSITION: accessor 3 out of range"),
      std::string::npos)
      << r.output;
  EXPECT_FALSE(std::filesystem::exists(path("o.glb")));
}

// A shrub placed three times by instances and a rock of its own: scene.gltf holds the shrub's
// copies once each, one node per instance at the scene's transform, the rock, and the camera.
TEST_F(GltfCli, SceneManifestHasEveryInstanceAndTheCamera) {
  save(path("forest.json"), R"({
    "camera": {"eye": [0, 2, 9], "look_at": [0, 0.5, 0], "fov": 30},
    "render": {"width": 64, "height": 48, "spp": 4},
    "objects": [{"name": "shrub", "generator": {"type": "sagebrush", "leaves": 3000}},
                {"name": "rock", "position": [2, 0, 0],
                 "generator": {"type": "rock", "segments": 16, "rings": 8}}],
    "instances": [{"object": "shrub", "name": "near", "position": [-1, 0, 2]},
                  {"object": "shrub", "name": "beside", "position": [1, 0, 2], "rotation": [0, 40, 0]},
                  {"object": "shrub", "name": "far", "position": [6, 0, -60], "rotation": [0, 90, 0],
                   "scale": [1, 2, 1]}]
  })");
  const test::Outcome r =
      test::run_thicket("simplify " + path("forest.json") + " -o " + path("out"));
  ASSERT_EQ(r.code, 0) << r.output;
  const std::string gltf = path("out/scene.gltf");
  test::expect_valid_gltf(gltf);
  const auto json = nlohmann::json::parse(std::ifstream(gltf));
  ASSERT_EQ(json["cameras"].size(), 1u);
  EXPECT_NEAR(json["cameras"][0]["perspective"]["yfov"].get<double>(), 30 * M_PI / 180, 1e-6);
  EXPECT_EQ(json["nodes"].size(), 5u);  // rock, three instances, camera
  // Each mesh carries its plan; the shrub's copies say their lambda.
  bool shrub_plan = false;
  for (const auto& mesh : json["meshes"]) {
    const auto& t = mesh["extras"]["thicket"];
    if (mesh["name"] == "shrub") {
      shrub_plan = true;
      const double lambda = t["aggregate"]["lambda"].get<double>();
      EXPECT_GT(lambda, 0);
      EXPECT_LE(lambda, 1);
    }
  }
  EXPECT_TRUE(shrub_plan);
  // Near and beside are the same size on screen: one copy; far is farther: at most three.
  EXPECT_GE(json["meshes"].size(), 2u);
  EXPECT_LE(json["meshes"].size(), 4u);
  const SceneDescription scene = load_scene(path("forest.json"));
  const GltfAsset asset = read_gltf(gltf);
  ASSERT_EQ(asset.instances.size(), 4u);
  for (const GltfInstance& inst : asset.instances) {
    if (inst.name == "rock") continue;
    const InstanceDescription* d = nullptr;
    for (const auto& i : scene.instances) {
      if (i.name == inst.name) d = &i;
    }
    ASSERT_NE(d, nullptr) << inst.name;
    for (int e = 0; e < 12; ++e) {
      // 1e-6 relative: the node's matrix is the floats' shortest decimals, read back exactly.
      EXPECT_NEAR(inst.transform[e], d->transform[e],
                  1e-6 * std::max(1.0, std::abs(double(d->transform[e]))))
          << inst.name << " entry " << e;
    }
  }
}

// Curves, which glTF has no primitive for, are said on stderr and written as .hair beside it.
TEST_F(GltfCli, CurvesAreSaidAndWrittenBeside) {
  save(path("fur.json"), R"({
    "camera": {"eye": [0, 0, 6], "look_at": [0, 0, 0], "fov": 30},
    "render": {"width": 64, "height": 48, "spp": 4},
    "objects": [{"name": "ball", "generator": {"type": "furball", "hairs": 2000}}]
  })");
  const test::Outcome r = test::run_thicket("simplify " + path("fur.json") + " -o " + path("out"));
  ASSERT_EQ(r.code, 0) << r.output;
  test::expect_valid_gltf(path("out/scene.gltf"));
  EXPECT_NE(r.output.find("curve segments are not in " + path("out/scene.gltf")), std::string::npos)
      << r.output;
  EXPECT_TRUE(std::filesystem::exists(path("out/ball.hair")));
}

}  // namespace
}  // namespace thicket::hybrid
