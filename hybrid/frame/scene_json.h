// The scene file's JSON, both ways (hybrid/frame/scene.h's load_scene reads files with it).
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "hybrid/frame/scene.h"

namespace thicket::hybrid {

// Parses a scene file's JSON (load_scene's errors: InputError naming `source` and the key's
// path); mesh paths are resolved against base_folder.
SceneDescription parse_scene(const nlohmann::json& json, const std::string& source,
                             const std::string& base_folder);
// The inverse of parse_scene (mesh paths as given): for writing the demo's scene file.
nlohmann::json to_json(const SceneDescription& scene);
// to_json with every key the reader reads written out, defaults included (the lens, every
// motion, render.threads), and file paths made absolute: `thicket scene SCENE --resolved`.
// Like to_json, it writes an instance's position, rotation and scale as the transform they
// compose. parse_scene of it gives the same scene wherever the result is saved.
nlohmann::json resolved_json(const SceneDescription& scene);

}  // namespace thicket::hybrid
