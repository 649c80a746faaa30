// Scene keys set from the command line (`thicket render SCENE --set render.width=320`): each
// assignment is applied to the scene file's JSON before it is read, so an override is checked
// exactly as the same key in the file would be (range, type, unknown-key suggestions).
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "hybrid/frame/scene.h"

namespace thicket::hybrid {

// Applies "PATH=VALUE" to `scene`. PATH is keys separated by dots, with [i] for an element of an
// array that exists ("camera.eye", "objects[1].color", "simplification.h"); missing objects on
// the way are created. VALUE is JSON ("30", "[0, 1, 5]", "true", "\"linear\"") or, when it is
// not valid JSON, a string ("linear"). Throws InputError naming the assignment.
void apply_override(nlohmann::json& scene, const std::string& assignment);

// load_scene (scene.h) with the assignments applied in order; `camera_given` (optional) says
// whether the scene, overrides included, has a "camera" section.
SceneDescription load_scene(const std::string& path, const std::vector<std::string>& assignments,
                            bool* camera_given = nullptr);

// The scene file's JSON (InputError naming the file, line and column when it is not JSON).
nlohmann::json read_scene_json(const std::string& path);

}  // namespace thicket::hybrid
