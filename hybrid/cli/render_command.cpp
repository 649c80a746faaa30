#include "hybrid/cli/render_command.h"

#include <unistd.h>

#include <cmath>
#include <fstream>
#include <filesystem>
#include <iostream>
#include <memory>

#include "hybrid/atomic_file.h"
#include "hybrid/input_error.h"
#include "hybrid/pipeline.h"
#include "hybrid/prepared_object.h"
#include "hybrid/scene.h"
#include "render/image_io.h"

namespace thicket::hybrid::cli {
namespace {

struct RenderOptions {
  std::string scene, out, stats;
  bool no_simplify = false;
  int spp = 0, threads = -1;
  long long seed = -1;
};

void check_output_path(const std::string& path) {
  const auto parent = std::filesystem::path(path).parent_path();
  if (!parent.empty() && !std::filesystem::is_directory(parent)) {
    throw InputError(path + ": the output folder " + parent.string() + " does not exist");
  }
  const auto ext = std::filesystem::path(path).extension().string();
  if (ext != ".png" && ext != ".exr") {
    throw InputError(path + ": output must be .png or .exr (got '" + ext + "')");
  }
  // Find out now, not after a long render, whether the folder takes new files.
  const std::string probe = path + ".probe" + std::to_string(::getpid());
  if (!std::ofstream(probe)) {
    throw InputError(path + ": cannot write to the output folder");
  }
  std::filesystem::remove(probe);
}

int run(const RenderOptions& o) {
  check_output_path(o.out);
  SceneDescription scene = load_scene(o.scene);
  if (o.spp > 0) {
    const int n = static_cast<int>(std::lround(std::sqrt(o.spp)));
    if (n * n != o.spp) {
      throw InputError("--spp " + std::to_string(o.spp) +
                       ": must be a perfect square (1, 4, 9, 16, ...)");
    }
    scene.render.samples_per_axis = n;
  }
  if (o.seed >= 0) scene.render.seed = static_cast<uint64_t>(o.seed);
  if (o.threads >= 0) scene.render.threads = o.threads;
  std::vector<PreparedObject> objects = prepare_scene(scene);
  const FrameResult frame = render_frame(objects, scene, !o.no_simplify);
  // A path that cannot be written is the user's to fix: exit 2 like any other bad input.
  try {
    render::write_image(o.out, frame.image);
    if (!o.stats.empty()) {
      nlohmann::json stats = to_json(frame);
      stats["scene"] = o.scene;
      stats["image"] = o.out;
      write_file_atomically(o.stats, stats.dump(2) + "\n");
    }
  } catch (const std::runtime_error& e) {
    throw InputError(e.what());
  }
  std::cerr << "rendered " << o.out << ": " << frame.triangles << " triangles, "
            << frame.render_stats.trace_seconds << " s trace\n";
  return 0;
}

}  // namespace

Command add_render_command(CLI::App& parent) {
  auto o = std::make_shared<RenderOptions>();
  CLI::App* app = parent.add_subcommand("render", "Render a scene file to an image");
  app->add_option("scene", o->scene, "Scene file (JSON)")->required();
  app->add_option("-o,--output", o->out, "Output image (.png or .exr)")->required();
  app->add_flag("--no-simplify", o->no_simplify, "Render every object whole (the reference)");
  app->add_option("--spp", o->spp, "Samples per pixel, a perfect square (overrides the scene)");
  app->add_option("--seed", o->seed, "Sampling seed (overrides the scene)");
  app->add_option("--threads", o->threads, "Rendering threads, 0 = all (the image is the same)");
  app->add_option("--stats", o->stats, "Write per-object decisions and timings as JSON");
  return {app, [o] { return run(*o); }};
}

}  // namespace thicket::hybrid::cli
