// thicket scene: a scene with every default filled in, the schema and the key reference.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "../run_thicket.h"
#include "hybrid/frame/scene_keys.h"

namespace {

using nlohmann::json;
using thicket::test::run_thicket;

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string temp(const std::string& name) {
  return testing::TempDir() + "/scene_command_" +
         ::testing::UnitTest::GetInstance()->current_test_info()->name() + "_" + name;
}

TEST(SceneCommand, ResolvedPrintsEveryDefaultAndReadsBackToItself) {
  const auto r = run_thicket("scene " THICKET_SOURCE_DIR "/data/demo.json --resolved");
  ASSERT_EQ(r.code, 0) << r.output;
  const json resolved = json::parse(r.output);
  EXPECT_EQ(resolved["render"]["threads"], 0);  // not in data/demo.json: its default
  EXPECT_EQ(resolved["camera"]["lens_radius"], 0.0);
  EXPECT_EQ(resolved["objects"][0]["motion"]["spin"], json::array({0.0, 0.0, 0.0}));
  EXPECT_EQ(resolved["objects"][0]["smooth"], true);
  EXPECT_FALSE(resolved["objects"][0].contains("simplification"));  // none given
  // A scene file is resolved without the flag too; the printed scene resolves to itself.
  EXPECT_EQ(run_thicket("scene " THICKET_SOURCE_DIR "/data/demo.json").output, r.output);
  std::ofstream(temp("resolved.json")) << r.output;
  const auto again = run_thicket("scene " + temp("resolved.json") + " --resolved");
  EXPECT_EQ(again.code, 0) << again.output;
  EXPECT_EQ(again.output, r.output);
}

TEST(SceneCommand, BadScenesExitTwoWithTheReadersMessage) {
  const auto r = run_thicket("scene " THICKET_SOURCE_DIR "/tests/corpus/scene-h-out-of-range.json");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("simplification.h must be in (0, 1/2]"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.rfind("thicket: ", 0), 0u) << r.output;  // the message alone, no JSON
  const auto unknown =
      run_thicket("scene " THICKET_SOURCE_DIR "/tests/corpus/scene-unknown-key.json");
  EXPECT_EQ(unknown.code, 2);
  EXPECT_NE(unknown.output.find("did you mean 'fov'?"), std::string::npos) << unknown.output;
  const auto missing = run_thicket("scene " + temp("missing.json"));
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.output.find("cannot open the scene file"), std::string::npos);
}

TEST(SceneCommand, SchemaAndMarkdownAreTheCommittedOnes) {
  const auto schema = run_thicket("scene --schema");
  EXPECT_EQ(schema.code, 0);
  EXPECT_EQ(schema.output, read_text(THICKET_SOURCE_DIR "/data/scene.schema.json"));
  const auto markdown = run_thicket("scene --markdown");
  EXPECT_EQ(markdown.code, 0);
  EXPECT_EQ(markdown.output, thicket::hybrid::scene_keys_markdown());
  EXPECT_NE(read_text(THICKET_SOURCE_DIR "/hybrid/frame/scene_file.md").find(markdown.output),
            std::string::npos);
}

TEST(SceneCommand, ExactlyOneThingToPrint) {
  for (const std::string args : {"scene", "scene --schema --markdown",
                                 "scene " THICKET_SOURCE_DIR "/data/demo.json --schema"}) {
    const auto r = run_thicket(args);
    EXPECT_EQ(r.code, 2) << args;
    EXPECT_NE(r.output.find("give a scene file"), std::string::npos) << args << ": " << r.output;
  }
}

}  // namespace
