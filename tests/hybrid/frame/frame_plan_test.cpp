// One planning path: `thicket render` and `thicket simplify SCENE` plan the same frame
// (hybrid/frame/frame_plan.h), so what simplify writes is what render draws, object by object.
#include <gtest/gtest.h>

#include "../run_thicket.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

namespace {

// A folder of this test's own, removed at the end.
struct TempFolder {
  std::filesystem::path path;
  TempFolder() {
    std::string pattern = testing::TempDir() + "/frame_plan_XXXXXX";
    path = mkdtemp(pattern.data());
  }
  ~TempFolder() { std::filesystem::remove_all(path); }
};

// The face count in a PLY header ("element face N"); -1 when there is no such file.
long ply_faces(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return -1;
  std::string line;
  while (std::getline(in, line) && line != "end_header") {
    if (line.rfind("element face ", 0) == 0) return std::stol(line.substr(13));
  }
  return -1;
}

// Every object carries settings of its own that differ from the scene's (the plant a smaller
// h, the rock a smaller face budget), the camera is a thin lens focused away from the plants
// (so lambda_blur < 1), and the plant is also placed by three instances at three distances.
// A second plant stands off screen on the far side, where its shadow cannot reach the view:
// render skips it, and so must simplify.
const char* kScene = R"({
  "camera": {"eye": [0, 1.2, 6], "look_at": [0, 0.5, 0], "fov": 35,
             "lens_radius": 0.08, "focus_distance": 2.5},
  "render": {"width": 96, "height": 72, "spp": 4, "seed": 5},
  "lights": {"sun": {"direction": [0.3, 0.9, 0.3]}},
  "simplification": {"h": 0.5, "faces_per_pixel": 0.5},
  "objects": [
    {"name": "shrub", "generator": {"type": "sagebrush", "leaves": 6000, "seed": 3},
     "position": [0.9, 0, -1], "simplification": {"h": 0.2}},
    {"name": "rock", "generator": {"type": "rock", "radius": 0.4, "segments": 96, "rings": 48},
     "position": [-0.9, 0, 0], "simplification": {"faces_per_pixel": 0.05}},
    {"name": "behind", "generator": {"type": "sagebrush", "leaves": 3000, "seed": 4},
     "position": [0, 0, 60]},
    {"name": "plant", "generator": {"type": "sagebrush", "leaves": 5000, "seed": 7},
     "simplification": {"h": 0.3, "instance_levels": 4}}
  ],
  "instances": [
    {"object": "plant", "name": "near", "position": [0.2, 0, 1]},
    {"object": "plant", "name": "middle", "position": [-1.5, 0, -6]},
    {"object": "plant", "name": "far", "position": [2, 0, -25], "scale": 1.5}
  ]
})";

TEST(FramePlan, SimplifySceneWritesWhatRenderDrawsObjectByObject) {
  TempFolder dir;
  const std::filesystem::path scene = dir.path / "scene.json";
  std::ofstream(scene) << kScene;
  const std::filesystem::path stats = dir.path / "stats.json", out = dir.path / "out";
  const auto render = thicket::test::run_thicket("render " + scene.string() + " -o " +
                                                 (dir.path / "frame.png").string() + " --stats " +
                                                 stats.string());
  ASSERT_EQ(render.code, 0) << render.output;
  const auto simplify =
      thicket::test::run_thicket("simplify " + scene.string() + " -o " + out.string());
  ASSERT_EQ(simplify.code, 0) << simplify.output;

  const nlohmann::json frame = nlohmann::json::parse(std::ifstream(stats));
  std::map<std::string, nlohmann::json> planned;
  for (const nlohmann::json& o : frame["objects"]) planned[o["name"]] = o;
  ASSERT_EQ(planned.size(), 7u);  // four objects, three instances

  int compared = 0, simplified_aggregates = 0, blurred = 0;
  for (const auto& [name, plan] : planned) {
    const long faces = ply_faces(out / (name + ".ply"));
    if (plan["skipped"].get<bool>()) {
      // Prototypes and objects whose shadow cannot reach the view: nothing is written.
      EXPECT_EQ(faces, -1) << name << " is skipped by render but written by simplify";
      continue;
    }
    // Sagebrush leaves are two triangles each; a mesh's faces are its triangles.
    long expected = 0;
    if (plan.contains("mesh")) expected += plan["mesh"]["faces_rendered"].get<long>();
    if (plan.contains("aggregate")) {
      const nlohmann::json& a = plan["aggregate"];
      // An instance is drawn with one or two shared copies (blended between two levels so that
      // a change of level never pops); a static export writes the first, the level above.
      expected += 2 * (a.contains("shared_levels") ? a["shared_levels"][0]["elements_rendered"]
                                                   : a["elements_rendered"])
                          .get<long>();
      simplified_aggregates += a["lambda"].get<double>() < 1.0;
      blurred += a["lambda_blur"].get<double>() < 1.0;
    }
    EXPECT_EQ(faces, expected) << name << ": simplify wrote " << faces << " faces, render drew "
                               << expected;
    ++compared;
  }
  EXPECT_EQ(compared, 5);  // shrub, rock and the three instances
  // The scene is built so that the comparison means something: some aggregates are simplified,
  // and the lens's blur enters their plans.
  EXPECT_GE(simplified_aggregates, 2);
  EXPECT_GE(blurred, 1);
  EXPECT_TRUE(planned["rock"]["mesh"]["decision"].get<std::string>().find("decimated") !=
              std::string::npos)
      << planned["rock"].dump();
  EXPECT_TRUE(planned["behind"]["skipped"].get<bool>()) << planned["behind"].dump();
}

}  // namespace
