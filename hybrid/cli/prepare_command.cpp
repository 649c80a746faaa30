// thicket prepare: imports the scene as thicket render does, stores every object's import (the
// classified mesh, the aggregate in its priority order with its measured statistics and patches:
// hybrid/frame/prepared_cache.h) and records the progressive mesh of every object a render
// could decimate, into the cache folder (content-addressed files written through
// files::AtomicFile, so two prepares of one asset at once write the same bytes under the same
// name and never a partial file). Element files need nothing more: thicket pack wrote them in
// their priority order with their statistics.
#include "hybrid/cli/prepare_command.h"

#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "hybrid/cli/cli_conventions.h"
#include "hybrid/diagnostics.h"
#include "hybrid/frame/scene_overrides.h"
#include "hybrid/frame/simplify_object.h"
#include "hybrid/input_error.h"

namespace thicket::hybrid::cli {
namespace {

struct PrepareCommandOptions {
  std::string scene;
  std::vector<std::string> assignments;  // --set, as render takes them
  CommonFlags common;
};

int run(const PrepareCommandOptions& o) {
  const std::string cache = o.common.apply();
  if (cache.empty()) {
    throw InputError(
        "thicket prepare fills the cache folder, and there is none (--no-cache, or "
        "THICKET_CACHE_DIR set empty): give --cache-dir DIR");
  }
  const SceneDescription scene = load_scene(o.scene, o.assignments);
  PrepareOptions prepare = rendering_prepare_options(cache);
  prepare.write_prepared = true;  // the renders sharing the cache then read every object
  std::vector<PreparedObject> objects = prepare_scene(scene, prepare);
  size_t meshes = 0;
  for (PreparedObject& object : objects) {
    // A render decimates only objects it may simplify; each may need a level in some frame.
    if (!object.simplify || !object.has_mesh()) continue;
    if (object.progressive_cache_folder.empty()) {
      throw InputError("--cache-dir " + cache + ": cannot write progressive meshes there");
    }
    record_progressive_mesh(object);
    ++meshes;
  }
  if (verbosity() != Verbosity::quiet) {
    std::cerr << "prepared " << o.scene << ": " << objects.size() << " objects, " << meshes
              << " progressive meshes in " << cache << "\n";
  }
  return 0;
}

}  // namespace

PrepareOptions rendering_prepare_options(const std::string& cache_folder) {
  // Without texture coordinates: the renderer does not use them, and their seams would stop
  // decimation short of the screen budget (PrepareOptions).
  PrepareOptions prepare;
  prepare.texcoords = false;
  prepare.cache_folder = cache_folder;
  // What thicket prepare imported is read, never imported again (hybrid/frame/prepared_cache.h).
  prepare.read_prepared = true;
  return prepare;
}

Command add_prepare_command(CLI::App& parent) {
  auto o = std::make_shared<PrepareCommandOptions>();
  CLI::App* app = parent.add_subcommand(
      "prepare", "Do a scene's per-asset work once, into the cache folder that renders then read");
  app->add_option("scene", o->scene, "Scene file (JSON)")->required();
  app->add_option("--set", o->assignments,
                  "Set any scene key, KEY.PATH=VALUE, as thicket render --set does (objects "
                  "changed there are other assets); repeatable");
  o->common.add_to(app, true);
  return {app, [o] { return run(*o); }};
}

}  // namespace thicket::hybrid::cli
