#include "hybrid/cli/render_command.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <filesystem>
#include <iostream>
#include <memory>

#include "hybrid/frame/pipeline.h"
#include "hybrid/frame/prepared_object.h"
#include "hybrid/frame/scene.h"
#include "hybrid/frame/stats_json.h"
#include "hybrid/input_error.h"
#include "hybrid/io/atomic_file.h"
#include "render/device.h"
#include "render/image_io.h"

namespace thicket::hybrid::cli {
namespace {

struct RenderOptions {
  std::string scene, out, stats, frames, max_memory;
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

// The output path of one frame of an animation: a run of '#' in the name becomes the frame
// number, zero-padded to its length ("f####.png" -> "f0012.png"); without one, ".NNNN" goes
// before the extension.
std::string frame_path(const std::string& pattern, long frame) {
  const size_t first = pattern.find('#');
  char number[32];
  if (first == std::string::npos) {
    std::snprintf(number, sizeof number, ".%04ld", frame);
    const std::filesystem::path p(pattern);
    return (p.parent_path() / (p.stem().string() + number + p.extension().string())).string();
  }
  size_t last = first;
  while (last + 1 < pattern.size() && pattern[last + 1] == '#') ++last;
  std::snprintf(number, sizeof number, "%0*ld", static_cast<int>(last - first + 1), frame);
  return pattern.substr(0, first) + number + pattern.substr(last + 1);
}

// "512M", "2G", "1.5G", "300000000": bytes, with an optional K, M or G (powers of 1024).
size_t parse_size(const std::string& text) {
  try {
    size_t used = 0;
    const double value = std::stod(text, &used);
    const std::string unit = text.substr(used);
    double factor = 1;
    if (unit == "K" || unit == "k") factor = 1024.0;
    else if (unit == "M" || unit == "m") factor = 1024.0 * 1024;
    else if (unit == "G" || unit == "g") factor = 1024.0 * 1024 * 1024;
    else if (!unit.empty()) throw std::invalid_argument("unit");
    if (!(value > 0) || !std::isfinite(value)) throw std::invalid_argument("value");
    return static_cast<size_t>(value * factor);
  } catch (const std::exception&) {
    throw InputError("--max-memory " + text + ": expected a size such as 512M or 2G");
  }
}

std::pair<long, long> parse_frames(const std::string& text) {
  const size_t colon = text.find(':');
  try {
    size_t used = 0;
    const long a = std::stol(text.substr(0, colon), &used);
    if (colon == std::string::npos) return {a, a};
    const long b = std::stol(text.substr(colon + 1));
    if (b < a) throw std::invalid_argument("empty range");
    return {a, b};
  } catch (const std::exception&) {
    throw InputError("--frames " + text + ": expected A:B with integers A <= B");
  }
}

int run(const RenderOptions& o) {
  // Outputs are checked first: a typo in -o should not cost a render.
  const bool animation = !o.frames.empty();
  const auto [first, last] = animation ? parse_frames(o.frames) : std::pair<long, long>{0, 0};
  for (long frame = first; frame <= last; ++frame) {
    check_output_path(animation ? frame_path(o.out, frame) : o.out);
  }
  const size_t max_bytes = o.max_memory.empty() ? 0 : parse_size(o.max_memory);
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
  // Import once; every frame reuses the classification, priority orders and mesh levels.
  // Without texture coordinates: the renderer does not use them, and their seams would stop
  // decimation short of the screen budget (PrepareOptions).
  PrepareOptions prepare;
  prepare.texcoords = false;
  std::vector<PreparedObject> objects = prepare_scene(scene, prepare);
  nlohmann::json all_stats = nlohmann::json::array();
  render::Device device;  // one Embree device for every frame of the run
  for (long frame = first; frame <= last; ++frame) {
    SceneDescription at = scene;
    at.camera = camera_at(scene, static_cast<double>(frame));
    const std::string out = animation ? frame_path(o.out, frame) : o.out;
    const FrameResult result = render_frame(objects, at, !o.no_simplify, max_bytes, &device);
    nlohmann::json stats = to_json(result);
    stats["frame"] = frame;
    stats["image"] = out;
    all_stats.push_back(stats);
    // A path that cannot be written is the user's to fix: exit 2 like any other bad input.
    try {
      render::write_image(out, result.image);
    } catch (const std::runtime_error& e) {
      throw InputError(e.what());
    }
    std::cerr << "rendered " << out << ": " << result.triangles << " triangles, "
              << result.render_stats.trace_seconds << " s trace\n";
  }
  if (!o.stats.empty()) {
    nlohmann::json stats = animation ? nlohmann::json{{"frames", all_stats}} : all_stats[0];
    stats["scene"] = o.scene;
    try {
      write_file_atomically(o.stats, stats.dump(2) + "\n");
    } catch (const std::runtime_error& e) {
      throw InputError(e.what());
    }
  }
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
  app->add_option("--max-memory", o->max_memory,
                  "Memory budget for each frame's geometry and BVH (512M, 2G): detail is reduced "
                  "to fit, or the render is refused with the size it needs");
  app->add_option("--frames", o->frames,
                  "Render frames A:B along the camera path; '#'s in the output name become the "
                  "frame number (f####.png)");
  return {app, [o] { return run(*o); }};
}

}  // namespace thicket::hybrid::cli
