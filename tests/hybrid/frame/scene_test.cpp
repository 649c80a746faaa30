#include "hybrid/frame/scene_json.h"
#include "hybrid/frame/scene.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "bench/demo.h"
#include "hybrid/input_error.h"
#include "hybrid/io/mesh_import.h"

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
            "scene.json: render.spp must be a perfect square in [1, 65536] (1, 4, 9, 16, ...)");
  EXPECT_EQ(error_of(json::parse(R"({"camera": {"eye": [0, 1]}})")),
            "scene.json: camera.eye must be an array of three numbers");
  EXPECT_EQ(error_of(json::parse(R"({"simplification": {"h": 0.7}})")),
            "scene.json: simplification.h must be in (0, 1/2] (the paper: h > 1/2 never)");
  EXPECT_EQ(error_of(json::parse(R"({"render": {"width": "wide"}})")),
            "scene.json: render.width must be an integer");
  EXPECT_EQ(error_of(json::parse(R"({"objects": [{"name": "x"}]})")),
            "scene.json: objects[0] needs exactly one of \"mesh\", \"elements\", \"curves\" or \"generator\"");
  EXPECT_EQ(error_of(json::parse(R"({"objects": [{"generator": {"type": "tree"}}]})")),
            "scene.json: objects[0].generator.type must be \"sagebrush\", \"terrain\", \"rock\", "
            "\"grass\" or \"furball\" (got \"tree\")");
}

TEST(Scene, OccludersAndAFixedLambdaAreReadCheckedAndWrittenBack) {
  EXPECT_EQ(error_of(json::parse(R"({"simplification": {"lambda": 1.5}})")),
            "scene.json: simplification.lambda must be in [0, 1] (0: from the screen size, Eq 1-2)");
  EXPECT_EQ(error_of(json::parse(R"({"simplification": {"occluders": 1}})")),
            "scene.json: simplification.occluders must be true or false");
  const SceneDescription s = parse_scene(
      json::parse(R"({"simplification": {"occluders": false, "lambda": 0.25},
                      "objects": [{"generator": {"type": "sagebrush", "leaves": 100},
                                   "simplification": {"occluders": true}}]})"),
      "scene.json", ".");
  EXPECT_FALSE(s.simplification.occluders);
  EXPECT_EQ(s.simplification.lambda_override, 0.25);
  EXPECT_FALSE(SimplificationSettings{}.occluders);  // off unless a scene asks for them
  const SceneDescription again = parse_scene(to_json(s), "again.json", ".");
  EXPECT_FALSE(again.simplification.occluders);
  EXPECT_EQ(again.simplification.lambda_override, 0.25);
  ASSERT_TRUE(again.objects.at(0).simplification);
  EXPECT_TRUE(again.objects[0].simplification->occluders);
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
  EXPECT_EQ(to_json(loaded), to_json(bench::demo_scene(bench::demo_distances()[2])));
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
  // A word after the header is a keyword to CGAL ("BINARY..." switches it to binary counts).
  std::ofstream(dir + "/word.off") << "OFF BINARYX\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  EXPECT_EQ(message(dir + "/word.off"), dir + "/word.off:1: binary OFF is not supported");
  std::ofstream(dir + "/word2.off") << "OFF x\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  EXPECT_EQ(message(dir + "/word2.off"), dir + "/word2.off:1: unexpected 'x' after the OFF header");
  // Without the edge count CGAL would take the first coordinate for it and misread every line.
  std::ofstream(dir + "/two-counts.off") << "OFF\n3 1\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  EXPECT_EQ(message(dir + "/two-counts.off"),
            dir + "/two-counts.off:2: missing the edge count (the counts line is: vertices faces edges)");
  std::ofstream(dir + "/index.off") << "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n";
  EXPECT_EQ(message(dir + "/index.off"), dir + "/index.off:6: vertex index 7 out of range");
  std::ofstream(dir + "/nan.obj") << "v 0 0 0\nv 1e999 0 0\nv 0 1 0\nf 1 2 3\n";
  EXPECT_EQ(message(dir + "/nan.obj"), dir + "/nan.obj:2: '1e999' is not a finite number");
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

namespace thicket::hybrid {
namespace {

TEST(Scene, PerObjectSimplificationOverridesTheScenes) {
  const auto j = nlohmann::json::parse(R"({
    "simplification": {"h": 0.4, "transition": 0.05},
    "objects": [{"generator": {"type": "rock"}},
                {"generator": {"type": "rock"}, "simplification": {"h": 0.2, "contrast": false}}]
  })");
  const SceneDescription s = parse_scene(j, "scene.json", ".");
  EXPECT_FALSE(s.objects[0].simplification);
  ASSERT_TRUE(s.objects[1].simplification);
  EXPECT_EQ(s.objects[1].simplification->h, 0.2);
  EXPECT_FALSE(s.objects[1].simplification->contrast);
  EXPECT_EQ(s.objects[1].simplification->transition, 0.05);  // inherited from the scene
  // Round trip through to_json keeps the override.
  EXPECT_EQ(to_json(parse_scene(to_json(s), "again.json", ".")), to_json(s));
  EXPECT_EQ(error_of(nlohmann::json::parse(
                R"({"objects": [{"generator": {"type": "rock"}, "simplification": {"hh": 1}}]})")),
            "scene.json: unknown key 'objects[0].simplification.hh' (did you mean 'h'?)");
}

TEST(Scene, CameraPathInterpolatesBetweenKeys) {
  const auto j = nlohmann::json::parse(R"({
    "camera": {"look_at": [0, 0, 0], "path": [{"frame": 0, "eye": [0, 0, 10], "fov": 30},
                                              {"frame": 10, "eye": [0, 0, 30], "fov": 50}]},
    "objects": [{"generator": {"type": "rock"}}]
  })");
  const SceneDescription s = parse_scene(j, "scene.json", ".");
  EXPECT_FLOAT_EQ(camera_at(s, 5).eye[2], 20.f);
  EXPECT_FLOAT_EQ(camera_at(s, 5).vertical_fov_degrees, 40.f);
  EXPECT_FLOAT_EQ(camera_at(s, -3).eye[2], 10.f);  // held before the first key
  EXPECT_FLOAT_EQ(camera_at(s, 99).eye[2], 30.f);  // and after the last
  EXPECT_EQ(error_of(nlohmann::json::parse(R"({"camera": {"path": [{"frame": 2}, {"frame": 1}]},
                                              "objects": [{"generator": {"type": "rock"}}]})")),
            "scene.json: camera.path[1].frame must be greater than the previous key's frame");
}

}  // namespace
}  // namespace thicket::hybrid
