#include "hybrid/cli/scene_command.h"

#include <iostream>
#include <memory>

#include "hybrid/frame/scene.h"
#include "hybrid/frame/scene_json.h"
#include "hybrid/frame/scene_keys.h"
#include "hybrid/input_error.h"

namespace thicket::hybrid::cli {
namespace {

struct SceneOptions {
  std::string scene;
  bool resolved = false, schema = false, markdown = false;
};

int run_scene(const SceneOptions& o) {
  if (o.schema + o.markdown + !o.scene.empty() != 1) {
    throw InputError(
        "scene: give a scene file (its keys with every default: --resolved), "
        "--schema or --markdown, one of them");
  }
  if (o.schema) {
    std::cout << scene_schema().dump(2) << "\n";
  } else if (o.markdown) {
    std::cout << scene_keys_markdown();
  } else {
    // Read in full first: a bad scene prints nothing but its error.
    const nlohmann::json resolved = resolved_json(load_scene(o.scene));
    std::cout << resolved.dump(2) << "\n";
  }
  return 0;
}

}  // namespace

Command add_scene_command(CLI::App& parent) {
  auto o = std::make_shared<SceneOptions>();
  CLI::App* app = parent.add_subcommand(
      "scene",
      "Check a scene file and print it with every default filled in, or print the "
      "scene format's JSON Schema or key reference (hybrid/frame/scene_file.md)");
  app->add_option("scene", o->scene, "Scene file (JSON) to check and print resolved");
  app->add_flag("--resolved", o->resolved,
                "Print the scene with every key, defaults included, and absolute file paths "
                "(the default with a scene file)");
  app->add_flag("--schema", o->schema,
                "Print the JSON Schema of scene files (data/scene.schema.json)");
  app->add_flag("--markdown", o->markdown,
                "Print the key reference: every key's type, unit, range, default and meaning");
  return {app, [o] { return run_scene(*o); }};
}

}  // namespace thicket::hybrid::cli
