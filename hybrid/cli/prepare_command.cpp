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
#include <utility>
#include <vector>

#include "hybrid/cli/cli_conventions.h"
#include "hybrid/cli/frame_tiles.h"
#include "hybrid/diagnostics.h"
#include "hybrid/frame/frame_plan.h"
#include "hybrid/frame/scene_overrides.h"
#include "hybrid/frame/simplify_object.h"
#include "hybrid/input_error.h"

namespace thicket::hybrid::cli {
namespace {

struct PrepareCommandOptions {
  std::string scene, frames;
  std::vector<std::string> assignments;  // --set, as render takes them
  CommonFlags common;
};

// Which objects some frame of first..last decimates, planned as thicket render plans them for
// each frame's camera (planning does no geometry work); instance copies count for their object.
std::vector<bool> decimated_in(const std::vector<PreparedObject>& objects,
                               const SceneDescription& scene, long first, long last) {
  std::vector<bool> decimated(objects.size(), false);
  for (long frame = first; frame <= last; ++frame) {
    SceneDescription at = scene;
    at.camera = camera_at(scene, static_cast<double>(frame));
    const FramePlan plan = plan_frame(objects, at, true);
    for (size_t i = 0; i < plan.objects.size() && i < objects.size(); ++i) {
      if (plan.objects[i].mesh && plan.objects[i].mesh->decimated) decimated[i] = true;
    }
    for (const InstanceGroup& group : plan.groups) {
      if (group.plan.mesh && group.plan.mesh->decimated) decimated[group.object] = true;
    }
  }
  return decimated;
}

int run(const PrepareCommandOptions& o) {
  const std::string cache = o.common.apply();
  if (cache.empty()) {
    throw InputError(
        "thicket prepare fills the cache folder, and there is none (--no-cache, or "
        "THICKET_CACHE_DIR set empty): give --cache-dir DIR");
  }
  // Checked before any work.
  const std::pair<long, long> frames =
      o.frames.empty() ? std::pair<long, long>{0, 0} : parse_frames(o.frames);
  bool camera_given = true;
  const SceneDescription scene = load_scene(o.scene, o.assignments, &camera_given);
  PrepareOptions prepare = rendering_prepare_options(cache);
  prepare.write_prepared = true;  // the renders sharing the cache then read every object
  std::vector<PreparedObject> objects = prepare_scene(scene, prepare);
  // With --frames, only the meshes those frames decimate (a scene without a camera is framed
  // from what it renders, which planning here does not follow: every mesh then).
  std::vector<bool> needed(objects.size(), true);
  if (!o.frames.empty() && camera_given) {
    needed = decimated_in(objects, scene, frames.first, frames.second);
  }
  size_t meshes = 0;
  for (size_t i = 0; i < objects.size(); ++i) {
    PreparedObject& object = objects[i];
    // A render decimates only objects it may simplify; each may need a level in some frame.
    if (!object.simplify || !object.has_mesh() || !needed[i]) continue;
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
  app->add_option("--frames", o->frames,
                  "Frames A:B of the shot: only the meshes they decimate get their progressive "
                  "mesh recorded (a render needing another records it itself)")
      ->default_str("every mesh any frame may decimate");
  app->add_option("--set", o->assignments,
                  "Set any scene key, KEY.PATH=VALUE, as thicket render --set does (objects "
                  "changed there are other assets); repeatable");
  o->common.add_to(app, true);
  return {app, [o] { return run(*o); }};
}

}  // namespace thicket::hybrid::cli
