// The key table (hybrid/frame/scene_keys.h) against the reader, the settings structs' defaults,
// the committed schema and key reference, and the repository's scene files.
#include "hybrid/frame/scene_keys.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "hybrid/frame/scene.h"
#include "hybrid/frame/scene_json.h"
#include "hybrid/input_error.h"
#include "json_schema_subset.h"

namespace thicket::hybrid {
namespace {

using nlohmann::json;

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string error_of(const json& j) {
  try {
    parse_scene(j, "scene.json", ".");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// A scene with every key the table has, each with a value of its own (not all defaults).
json full_scene() {
  return json::parse(R"({
    "$schema": "../data/scene.schema.json",
    "camera": {"eye": [1, 2, 3], "look_at": [0, 0.5, 0], "up": [0, 1, 0], "fov": 35,
               "lens_radius": 0.01, "focus_distance": 3, "shutter": [0, 0.5],
               "velocity": [0.1, 0, 0],
               "path": [{"frame": 0, "eye": [1, 2, 3], "look_at": [0, 0, 0], "fov": 30},
                        {"frame": 4}]},
    "render": {"width": 32, "height": 24, "spp": 9, "seed": 5, "threads": 2, "shadows": false,
               "sky_samples": 2},
    "lights": {"sun": {"direction": [0, 1, 0], "irradiance": [1, 1, 1]},
               "sky": {"radiance": [0.1, 0.2, 0.3]}},
    "simplification": {"enabled": true, "h": 0.4, "lambda_model": "footprint",
                       "transition": 0.05, "area": false, "depth": false, "coverage": true,
                       "contrast": false, "occluders": true, "lambda": 0.5, "patches": false,
                       "patch_blend": false, "faces_per_pixel": 2, "h_blur": 0.3,
                       "instance_levels": 4, "max_element_faces": 100,
                       "max_element_relative_size": 0.1, "min_aggregate_elements": 50},
    "objects": [
      {"name": "plant", "generator": {"type": "sagebrush", "seed": 2, "leaves": 1000,
       "height": 2, "width": 1, "leaf_length": 0.03, "leaf_width": 0.01,
       "flower_fraction": 0.5, "leaves_per_twig": 16},
       "color": [0.2, 0.6, 0.2], "position": [1, 0, 0], "scale": 2, "simplify": false,
       "smooth": false, "crease_angle": 30, "order_seed": 7,
       "motion": {"velocity": [0, 0, 1], "spin": [0, 10, 0]},
       "simplification": {"h": 0.2}},
      {"generator": {"type": "terrain", "seed": 3, "size": 10, "resolution": 20, "height": 1,
                     "flat_radius": 1}},
      {"generator": {"type": "rock", "seed": 4, "radius": 0.4, "segments": 20, "rings": 10,
                     "roughness": 0.1, "color": [0.5, 0.4, 0.3]}},
      {"generator": {"type": "grass", "seed": 5, "blades": 100, "size": 2, "height": 0.2,
                     "width": 0.01, "seed_head_fraction": 0.1, "patches": 2}},
      {"generator": {"type": "furball", "seed": 6, "hairs": 100, "radius": 0.2,
                     "hair_length": 0.04, "hair_width": 0.001, "rings": 2, "segments": 3}},
      {"name": "statue", "mesh": "statue.obj"},
      {"name": "shrub", "elements": "shrub.thkel"},
      {"name": "fur", "curves": "fur.hair"}
    ],
    "instances": [
      {"object": "shrub", "name": "near", "position": [4, 0, -6], "rotation": [0, 35, 0],
       "scale": 0.8, "motion": {"velocity": [1, 0, 0], "spin": [0, 0, 5]}},
      {"object": "shrub", "transform": [1, 0, 0, -9, 0, 1, 0, 0, 0, 0, 1, -40]}
    ]
  })");
}

// The table paths of the keys in a scene file (objects[0].generator.leaves ->
// objects[].generator(sagebrush).leaves), each looked up in the table, which throws for a key
// it does not have.
void collect_patterns(const json& j, const std::string& prefix, std::set<std::string>& out) {
  std::string variant_prefix = prefix;
  if (j.contains("type") && j["type"].is_string() && !prefix.empty()) {
    variant_prefix = prefix + "(" + j["type"].get<std::string>() + ")";
  }
  for (const auto& item : j.items()) {
    const std::string& name = item.key();
    const std::string own = name == "type" ? prefix : variant_prefix;
    const std::string pattern = own.empty() ? name : own + "." + name;
    const SceneKey& k = scene_key(pattern);
    out.insert(pattern);
    if (k.type == KeyType::section) {
      collect_patterns(item.value(), *k.same_as ? k.same_as : pattern, out);
    } else if (k.type == KeyType::list) {
      for (const json& entry : item.value()) collect_patterns(entry, pattern + "[]", out);
    }
  }
}

TEST(SceneKeys, AKeyNotInTheTableIsAProgrammingError) {
  EXPECT_THROW(scene_key("render.samples"), std::logic_error);
  EXPECT_THROW(scene_key("objects[].generator(tree).seed"), std::logic_error);
  EXPECT_EQ(scene_key("render.spp").type, KeyType::integer);
}

TEST(SceneKeys, EveryKeyOfTheTableIsReadByTheReaderAndEveryKeyWrittenIsInTheTable) {
  // parse_scene rejects a key it does not read (finish()), and throws std::logic_error if it
  // asks for one the table lacks; so a scene with every table key that parses proves both.
  const json full = full_scene();
  const SceneDescription scene = parse_scene(full, "full.json", ".");
  std::set<std::string> seen;
  collect_patterns(full, "", seen);
  collect_patterns(resolved_json(scene), "", seen);  // what the writer writes, too
  for (const SceneKey& k : scene_keys()) {
    EXPECT_TRUE(seen.count(k.path)) << k.path << " is in the table but not in full_scene()";
  }
}

// The scene `base` with `value` at a table path (its first entry where it names a list).
void put(json& at, const std::string& pattern, const json& value) {
  const size_t dot = pattern.find('.');
  std::string part = pattern.substr(0, dot);
  std::string variant;
  if (const size_t open = part.find('('); open != std::string::npos) {
    variant = part.substr(open + 1, part.size() - open - 2);
    part.resize(open);
  }
  const bool list = part.size() > 2 && part.substr(part.size() - 2) == "[]";
  if (list) part.resize(part.size() - 2);
  if (dot == std::string::npos) {
    at[part] = value;
    return;
  }
  json* next = &at[part];
  if (list) {
    if (!next->is_array() || next->empty()) *next = json::array({json::object()});
    next = &(*next)[0];
  }
  if (!variant.empty()) (*next)["type"] = variant;
  put(*next, pattern.substr(dot + 1), value);
}

json scene_with(const SceneKey& k, const json& value) {
  json scene = {{"objects", json::array({{{"generator", {{"type", "rock"}}}}})}};
  if (std::string(k.path).rfind("instances[]", 0) == 0) {
    scene["instances"] = json::array({{{"object", "object0"}}});
  }
  put(scene, k.path, value);
  return scene;
}

// The concrete JSON path of a table path in scene_with's scene.
std::string concrete(const std::string& pattern) {
  std::string path;
  for (size_t i = 0; i < pattern.size(); ++i) {
    if (pattern[i] == '(') {
      i = pattern.find(')', i);
    } else if (pattern.compare(i, 2, "[]") == 0) {
      path += "[0]", ++i;
    } else {
      path += pattern[i];
    }
  }
  return path;
}

json number_like(const SceneKey& k, double x) {
  if (k.type == KeyType::integer) return json(static_cast<long long>(std::floor(x)));
  if (k.type == KeyType::vec3) return json::array({x, x, x});
  if (k.type == KeyType::shutter) return json::array({0.0, x});
  return json(x);
}

TEST(SceneKeys, TheReaderAndTheSchemaApplyEveryRangeOfTheTable) {
  const json schema = scene_schema();
  int checked = 0;
  for (const SceneKey& k : scene_keys()) {
    if (!k.has_range() || k.type == KeyType::list) continue;
    for (const double inside : {k.min, k.max}) {
      if (!std::isfinite(inside)) continue;
      const json scene = scene_with(k, number_like(k, inside));
      EXPECT_EQ(error_of(scene), "") << k.path << " = " << inside;
      EXPECT_EQ(test::schema_problem(schema, scene), "") << k.path << " = " << inside;
    }
    const double outside = std::isfinite(k.max) ? 2 * k.max + 1 : k.min - 1;
    const json scene = scene_with(k, number_like(k, outside));
    EXPECT_EQ(error_of(scene), "scene.json: " + concrete(k.path) + " " + k.range_error)
        << scene.dump();
    EXPECT_NE(test::schema_problem(schema, scene), "") << k.path << " = " << outside;
    ++checked;
  }
  EXPECT_GT(checked, 40);  // 52 when written: far fewer would mean the loop skips keys
}

TEST(SceneKeys, TheReaderAndTheSchemaCheckEveryKeysType) {
  // A value of another type for every key: the reader names the key, the schema rejects it.
  const json schema = scene_schema();
  for (const SceneKey& k : scene_keys()) {
    if (k.type == KeyType::section || k.type == KeyType::list) continue;
    const json wrong =
        k.type == KeyType::boolean || k.type == KeyType::string ? json(1) : json("x");
    const json scene = scene_with(k, wrong);
    EXPECT_EQ(error_of(scene).rfind("scene.json: " + concrete(k.path) + " must be", 0), 0u)
        << k.path << ": " << error_of(scene);
    EXPECT_NE(test::schema_problem(schema, scene), "") << k.path;
  }
}

TEST(SceneKeys, TheReaderAndTheSchemaCheckEveryChoice) {
  const json schema = scene_schema();
  for (const SceneKey& k : scene_keys()) {
    if (!*k.choices) continue;
    const json scene = scene_with(k, "nonsense");
    EXPECT_EQ(error_of(scene),
              "scene.json: " + concrete(k.path) + " " + choice_error(k, "nonsense"));
    EXPECT_NE(test::schema_problem(schema, scene), "") << k.path;
  }
}

TEST(SceneKeys, DefaultsAreTheSettingsStructsOwn) {
  EXPECT_EQ(key_default(scene_key("objects[].generator(sagebrush).leaves")),
            SagebrushSettings{}.leaves);
  EXPECT_EQ(key_default(scene_key("objects[].generator(furball).hair_width")).get<float>(),
            FurballSettings{}.hair_width);
  EXPECT_EQ(key_default(scene_key("objects[].generator(rock).segments")), RockSettings{}.segments);
  EXPECT_EQ(key_default(scene_key("simplification.h_blur")), SimplificationSettings{}.h_blur);
  const render::RenderSettings render;
  EXPECT_EQ(key_default(scene_key("render.spp")),
            render.samples_per_axis * render.samples_per_axis);
  EXPECT_EQ(key_default(scene_key("render.threads")), render.threads);
  EXPECT_EQ(key_default(scene_key("camera.fov")), render::PinholeCamera{}.vertical_fov_degrees);
  EXPECT_EQ(key_default(scene_key("instances[].scale")), json::array({1.0, 1.0, 1.0}));
  // Every key says its default, as a value or in words (sections and lists have none).
  for (const SceneKey& k : scene_keys()) {
    if (k.type == KeyType::section || k.type == KeyType::list || *k.default_note || k.required) {
      continue;
    }
    EXPECT_FALSE(key_default(k).is_null()) << k.path << " has no default";
  }
}

TEST(SceneKeys, TheCommittedSchemaIsTheGeneratedOne) {
  // Regenerate with: thicket scene --schema > data/scene.schema.json
  EXPECT_EQ(read_text(THICKET_SOURCE_DIR "/data/scene.schema.json"), scene_schema().dump(2) + "\n");
}

// The generated key reference in hybrid/frame/scene_file.md, between its two markers.
std::string committed_reference() {
  const std::string doc = read_text(THICKET_SOURCE_DIR "/hybrid/frame/scene_file.md");
  const std::string begin = "<!-- generated by `thicket scene --markdown` -->\n";
  const std::string end = "<!-- end of the generated reference -->";
  const size_t from = doc.find(begin), to = doc.find(end);
  if (from == std::string::npos || to == std::string::npos) return "(markers missing)";
  return doc.substr(from + begin.size(), to - from - begin.size());
}

TEST(SceneKeys, TheCommittedKeyReferenceIsTheGeneratedOne) {
  EXPECT_EQ(committed_reference(), scene_keys_markdown());
  for (const SceneKey& k : scene_keys()) {
    EXPECT_NE(committed_reference().find("| `" + std::string(k.path) + "` |"), std::string::npos)
        << k.path;
  }
}

TEST(SceneKeys, TheRepositorysScenesValidateAgainstTheSchema) {
  const json schema = scene_schema();
  EXPECT_EQ(
      test::schema_problem(schema, json::parse(read_text(THICKET_SOURCE_DIR "/data/demo.json"))),
      "");
  // The example at the top of scene_file.md.
  const std::string doc = read_text(THICKET_SOURCE_DIR "/hybrid/frame/scene_file.md");
  const size_t from = doc.find("```json\n") + 8;
  const json example = json::parse(doc.substr(from, doc.find("```", from) - from));
  EXPECT_EQ(test::schema_problem(schema, example), "");
  EXPECT_EQ(test::schema_problem(schema, full_scene()), "");
  EXPECT_EQ(test::schema_problem(schema, resolved_json(parse_scene(full_scene(), "f.json", "."))),
            "");
}

TEST(SceneKeys, TheSchemaAcceptsEverySceneFileInTheRepositoryThatTheReaderAccepts) {
  // And rejects those the reader rejects, but for a rule JSON Schema cannot state.
  // (A perfect square; a camera whose eye, look_at and up leave no view; a zero sun direction.)
  const std::set<std::string> beyond_the_schema = {"scene-spp-not-square.json",
                                                   "scene-eye-is-look-at.json",
                                                   "scene-zero-up.json", "scene-zero-sun.json"};
  const json schema = scene_schema();
  int files = 0;
  for (const char* folder : {"data", "examples", "tests", "bench"}) {
    for (const auto& entry : std::filesystem::recursive_directory_iterator(THICKET_SOURCE_DIR "/" +
                                                                           std::string(folder))) {
      const std::string name = entry.path().filename().string();
      if (entry.path().extension() != ".json" || name == "expected.json" ||
          name == "scene.schema.json") {
        continue;
      }
      const json scene = json::parse(read_text(entry.path().string()), nullptr, false);
      if (scene.is_discarded()) continue;  // scene-syntax-error.json
      const std::string reader = error_of(scene), problem = test::schema_problem(schema, scene);
      const bool expected = reader.empty() || beyond_the_schema.count(name);
      EXPECT_EQ(problem.empty(), expected) << entry.path() << ": " << reader << " / " << problem;
      ++files;
    }
  }
  EXPECT_GE(files, 20);  // data/demo.json, tests/corpus and tests/fuzz/corpus/scene
}

TEST(SceneKeys, TheSchemaStatesTheRulesBetweenKeys) {
  // Two sources, none, a transform with a position, a generator of no type, a key of another
  // generator's type, an instance of no object: each rejected by the reader and the schema.
  const json schema = scene_schema();
  const std::pair<const char*, const char*> cases[] = {
      {R"({"objects": [{"mesh": "a.obj", "generator": {"type": "rock"}}]})", "needs exactly one"},
      {R"({"objects": [{"name": "a"}]})", "needs exactly one"},
      {R"({"objects": [{"name": "a", "mesh": "a.obj"}],
           "instances": [{"object": "a", "position": [0, 0, 0],
                          "transform": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0]}]})",
       "cannot be combined with position"},
      {R"({"objects": [{"generator": {"seed": 1}}]})", "type must be"},
      {R"({"objects": [{"generator": {"type": "rock", "leaves": 10}}]})", "unknown key"},
      {R"({"objects": [{"mesh": "a.obj"}], "instances": [{"name": "x"}]})", "must name one"}};
  for (const auto& [text, message] : cases) {
    const json scene = json::parse(text);
    EXPECT_NE(error_of(scene).find(message), std::string::npos) << text << ": " << error_of(scene);
    EXPECT_NE(test::schema_problem(schema, scene), "") << text;
  }
}

TEST(SceneKeys, ResolvedScenesReadBackToTheSameScene) {
  for (const json& j :
       {full_scene(), json::parse(read_text(THICKET_SOURCE_DIR "/data/demo.json"))}) {
    const json resolved = resolved_json(parse_scene(j, "a.json", "."));
    // Read back from another folder: the absolute paths still name the same files.
    EXPECT_EQ(resolved_json(parse_scene(resolved, "b.json", "/elsewhere")), resolved);
    EXPECT_EQ(resolved["render"]["threads"], j["render"].value("threads", 0));
    EXPECT_TRUE(resolved["camera"].contains("shutter"));
    EXPECT_TRUE(resolved["objects"][0].contains("motion"));
    EXPECT_EQ(resolved["objects"][0].contains("simplification"),
              j["objects"][0].contains("simplification"));
  }
  const json resolved = resolved_json(parse_scene(full_scene(), "a.json", "."));
  EXPECT_FALSE(resolved["objects"][1].contains("simplification"));       // only where it was given
  EXPECT_FALSE(resolved["objects"][1]["generator"].contains("leaves"));  // terrain: its own keys
  EXPECT_EQ(resolved["objects"][1]["generator"]["flat_radius"], 1.0);
  EXPECT_EQ(resolved["objects"][2]["generator"]["color"], json::array({0.5, 0.4, 0.3}));
  EXPECT_EQ(resolved["objects"][0]["simplification"]["h"], 0.2);
  EXPECT_EQ(resolved["objects"][0]["simplification"]["transition"], 0.05);  // the scene's
}

}  // namespace
}  // namespace thicket::hybrid
