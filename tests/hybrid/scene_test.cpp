#include "hybrid/scene.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "hybrid/demo.h"
#include "hybrid/input_error.h"
#include "hybrid/mesh_import.h"

namespace thicket::hybrid {
namespace {

using nlohmann::json;

std::string error_of(const json& j) {
  try {
    parse_scene(j, "scene.json", ".");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Scene, UnknownKeysAreReportedWithTheirPathAndASuggestion) {
  const json j = json::parse(R"({"objects": [{"generator": {"type": "terrain"}},
                                             {"mesh": "a.obj", "colr": [1, 0, 0]}]})");
  EXPECT_EQ(error_of(j), "scene.json: unknown key 'objects[1].colr' (did you mean 'color'?)");
  EXPECT_EQ(error_of(json::parse(R"({"camra": {}})")),
            "scene.json: unknown key 'camra' (did you mean 'camera'?)");
}

TEST(Scene, WrongTypesAndRangesNameTheKey) {
  EXPECT_EQ(error_of(json::parse(R"({"render": {"spp": 12}})")),
            "scene.json: render.spp must be a perfect square (1, 4, 9, 16, ...)");
  EXPECT_EQ(error_of(json::parse(R"({"camera": {"eye": [0, 1]}})")),
            "scene.json: camera.eye must be an array of three numbers");
  EXPECT_EQ(error_of(json::parse(R"({"simplification": {"h": 0.7}})")),
            "scene.json: simplification.h must be in (0, 1/2] (the paper: h > 1/2 never)");
  EXPECT_EQ(error_of(json::parse(R"({"render": {"width": "wide"}})")),
            "scene.json: render.width must be an integer");
  EXPECT_EQ(error_of(json::parse(R"({"objects": [{"name": "x"}]})")),
            "scene.json: objects[0] needs exactly one of \"mesh\" or \"generator\"");
  EXPECT_EQ(error_of(json::parse(R"({"objects": [{"generator": {"type": "tree"}}]})")),
            "scene.json: objects[0].generator.type must be \"sagebrush\", \"terrain\" or \"rock\" "
            "(got \"tree\")");
}

TEST(Scene, SyntaxErrorsNameTheFileAndLine) {
  const std::string path = testing::TempDir() + "/broken_scene.json";
  std::ofstream(path) << "{\n  \"camera\": {\n    \"fov\": 30,\n  }\n}\n";
  try {
    load_scene(path);
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(path), std::string::npos) << message;
    EXPECT_NE(message.find("line 4"), std::string::npos) << message;
  }
  EXPECT_THROW(load_scene(testing::TempDir() + "/does-not-exist.json"), InputError);
}

TEST(Scene, CommittedDemoSceneMatchesTheBuiltInOne) {
  // data/demo.json is what `thicket demo` writes for its far view; it must stay loadable and say
  // the same as the code.
  const SceneDescription loaded = load_scene(THICKET_SOURCE_DIR "/data/demo.json");
  EXPECT_EQ(to_json(loaded), to_json(demo_scene(demo_distances()[2])));
}

TEST(MeshImport, ErrorsNameTheFileAndLine) {
  const std::string dir = testing::TempDir();
  auto message = [](const std::string& path) -> std::string {
    try {
      load_mesh(path);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  std::ofstream(dir + "/truncated.off") << "OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n3 0 1 2\n";
  EXPECT_EQ(message(dir + "/truncated.off"), dir + "/truncated.off:7: file ends after 1 of 2 faces");
  std::ofstream(dir + "/huge.off") << "OFF\n1000000000 1 0\n0 0 0\n";
  EXPECT_NE(message(dir + "/huge.off").find("do not fit in a file of"), std::string::npos);
  std::ofstream(dir + "/index.off") << "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n";
  EXPECT_EQ(message(dir + "/index.off"), dir + "/index.off:6: vertex index 7 out of range");
  std::ofstream(dir + "/nan.obj") << "v 0 0 0\nv 1e999 0 0\nv 0 1 0\nf 1 2 3\n";
  EXPECT_EQ(message(dir + "/nan.obj"), dir + "/nan.obj: vertex 2 has a non-finite coordinate");
  std::ofstream(dir + "/empty.obj") << "# nothing\n";
  EXPECT_EQ(message(dir + "/empty.obj"), dir + "/empty.obj: the mesh has no faces");
  EXPECT_EQ(message(dir + "/missing.obj"), dir + "/missing.obj: no such file");
  std::ofstream(dir + "/mesh.xyz") << "";
  EXPECT_NE(message(dir + "/mesh.xyz").find("unsupported mesh format"), std::string::npos);
}

TEST(MeshImport, ObjWithMaterialsGivesGroupsAndColours) {
  const std::string dir = testing::TempDir();
  std::ofstream(dir + "/two.mtl") << "newmtl green\nKd 0.1 0.6 0.1\nnewmtl yellow\nKd 0.9 0.8 0.1\n";
  std::ofstream(dir + "/two.obj") << "mtllib two.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
                                     "usemtl green\nf 1 2 3 4\nusemtl yellow\nf 1 3 4\n";
  const TriangleSoup soup = load_mesh(dir + "/two.obj");
  EXPECT_EQ(soup.face_count(), 3u);  // the quad is triangulated
  EXPECT_EQ(soup.face_groups, (std::vector<uint32_t>{0, 0, 1}));
  EXPECT_FLOAT_EQ(soup.face_colors[1], 0.6f);
  EXPECT_FLOAT_EQ(soup.face_colors[6], 0.9f);
}

}  // namespace
}  // namespace thicket::hybrid
