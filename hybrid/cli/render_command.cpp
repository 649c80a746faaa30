#include "hybrid/cli/render_command.h"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "hybrid/cli/cli_conventions.h"
#include "hybrid/cli/frame_tiles.h"
#include "hybrid/cli/prepare_command.h"
#include "hybrid/cli/texture_support.h"
#include "hybrid/cli/version.h"
#include "hybrid/diagnostics.h"
#include "hybrid/frame/framing_camera.h"
#include "hybrid/frame/pipeline.h"
#include "hybrid/frame/prepared_object.h"
#include "hybrid/frame/scene.h"
#include "hybrid/frame/scene_overrides.h"
#include "hybrid/frame/stats_json.h"
#include "hybrid/input_error.h"
#include "files/atomic_file.h"
#include "render/device.h"
#include "render/image_io.h"

namespace thicket::hybrid::cli {
namespace {

struct RenderOptions {
  std::string scene, out, stats, frames, max_memory, size, eye, look_at;
  std::string tile, region;              // a part of the frame (frame_tiles.h)
  std::vector<std::string> assignments;  // --set
  double fov = 0;
  bool no_simplify = false;
  int spp = 0, threads = -1;
  long long seed = -1;
  CommonFlags common;
};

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
    // Less than a kilobyte holds no frame: a typo (0.5 meant 0.5G), not a budget.
    if (!(value * factor >= 1024) || !std::isfinite(value * factor)) {
      throw std::invalid_argument("value");
    }
    return static_cast<size_t>(value * factor);
  } catch (const std::exception&) {
    throw InputError("--max-memory " + text + ": expected a size of at least 1K, such as 512M or 2G");
  }
}

// "x,y,z" (or "[x, y, z]") as a JSON array for a scene key.
std::string vector_value(const std::string& flag, const std::string& text) {
  float v[3];
  char tail = 0;
  std::string plain = text;
  for (char& c : plain) {
    if (c == '[' || c == ']') c = ' ';
  }
  if (std::sscanf(plain.c_str(), " %f , %f , %f %c", &v[0], &v[1], &v[2], &tail) != 3 ||
      !std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2])) {
    throw InputError(flag + " " + text + ": expected three numbers x,y,z");
  }
  return "[" + std::to_string(v[0]) + "," + std::to_string(v[1]) + "," + std::to_string(v[2]) + "]";
}

// Every scene override, in the order they apply: --set first, then the dedicated flags.
std::vector<std::string> scene_assignments(const RenderOptions& o) {
  std::vector<std::string> all = o.assignments;
  if (!o.size.empty()) {
    int w = 0, h = 0;
    char tail = 0;
    if (std::sscanf(o.size.c_str(), "%dx%d%c", &w, &h, &tail) != 2 || w < 1 || h < 1 ||
        w > 65536 || h > 65536) {
      throw InputError("--size " + o.size + ": expected WIDTHxHEIGHT in pixels, each in [1, 65536]");
    }
    all.push_back("render.width=" + std::to_string(w));
    all.push_back("render.height=" + std::to_string(h));
  }
  if (!o.eye.empty()) all.push_back("camera.eye=" + vector_value("--eye", o.eye));
  if (!o.look_at.empty()) all.push_back("camera.look_at=" + vector_value("--look-at", o.look_at));
  if (o.fov > 0) all.push_back("camera.fov=" + std::to_string(o.fov));
  return all;
}

// Checks every output before any work: a typo in -o should not cost an import and a render.
void check_outputs(const RenderOptions& o, long first, long last, bool animation) {
  const std::vector<std::string> inputs = {o.scene};
  // The first and the last frame: the pattern's folder and extension are the same for all.
  check_image_output(animation ? frame_path(o.out, first) : o.out, "-o", inputs);
  if (animation) check_image_output(frame_path(o.out, last), "-o", inputs);
  if (!o.stats.empty()) check_output_file(o.stats, "--stats", {".json"}, inputs);
  if (o.tile.empty() && o.region.empty()) return;
  if (!o.tile.empty() && !o.region.empty()) throw InputError("give --tile or --region, not both");
  if (!o.tile.empty()) parse_tile(o.tile);
  // Only EXR records where a part goes in its frame (its data window), which assemble needs.
  if (lower_extension(o.out) != ".exr") {
    throw InputError("-o " + o.out +
                     ": a tile (--tile, --region) is written as .exr, whose data window records "
                     "its place in the frame");
  }
}

// The part of the frame to render; empty for the whole frame. Planning still sees the whole
// frame's camera, so every object gets the detail it has in a whole-frame render.
render::PixelRegion frame_region(const RenderOptions& o, const SceneDescription& scene) {
  const int w = scene.camera.width, h = scene.camera.height;
  if (!o.tile.empty()) return tile_region(parse_tile(o.tile), w, h);
  if (!o.region.empty()) return parse_region(o.region, w, h);
  return {};
}

// Objects' own files are inputs too: an output must not replace a mesh the scene reads.
void check_outputs_against(const RenderOptions& o, const SceneDescription& scene, long first,
                           bool animation) {
  std::vector<std::string> inputs;
  for (const ObjectDescription& d : scene.objects) {
    if (const MeshSource* m = d.get<MeshSource>()) inputs.push_back(m->path);
    if (const ElementsSource* e = d.get<ElementsSource>()) inputs.push_back(e->path);
    if (const CurvesSource* c = d.get<CurvesSource>()) inputs.push_back(c->path);
  }
  check_image_output(animation ? frame_path(o.out, first) : o.out, "-o", inputs);
  if (!o.stats.empty()) check_output_file(o.stats, "--stats", {".json"}, inputs);
}

// A 65536 x 65536 frame is a legal size and 120 GiB of pixels: refused before the import, with
// what it needs (the image's channels: colour, alpha, depth, id, lambda and the sample sums).
void check_image_fits(const SceneDescription& scene) {
  const double needed = 32.0 * double(scene.camera.width) * double(scene.camera.height);
  const double memory = double(::sysconf(_SC_PHYS_PAGES)) * double(::sysconf(_SC_PAGE_SIZE));
  if (memory > 0 && needed > 0.5 * memory) {
    throw InputError(scene.source + ": a " + std::to_string(scene.camera.width) + " x " +
                     std::to_string(scene.camera.height) + " image needs " +
                     std::to_string(needed / (1u << 30)) + " GiB for its pixels; this machine has " +
                     std::to_string(memory / (1u << 30)) + " GiB (render it in parts with --size "
                     "and --set camera.*, or at a smaller size)");
  }
}

void apply_flags(const RenderOptions& o, SceneDescription& scene) {
  if (o.spp > 0) scene.render.samples_per_axis = static_cast<int>(std::lround(std::sqrt(o.spp)));
  if (o.seed >= 0) scene.render.seed = static_cast<uint64_t>(o.seed);
  if (o.threads >= 0) scene.render.threads = o.threads;
}

nlohmann::json run_settings(const SceneDescription& scene, const RenderOptions& o) {
  const int n = scene.render.samples_per_axis;
  return {{"width", scene.camera.width},     {"height", scene.camera.height},
          {"spp", n * n},                    {"seed", scene.render.seed},
          {"threads", scene.render.threads}, {"simplify", !o.no_simplify},
          {"max_memory", o.max_memory}};
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

int run(const RenderOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  const std::string cache = o.common.apply();
  const bool animation = !o.frames.empty();
  const auto [first, last] = animation ? parse_frames(o.frames) : std::pair<long, long>{0, 0};
  check_outputs(o, first, last, animation);
  const size_t max_bytes = o.max_memory.empty() ? 0 : parse_size(o.max_memory);
  bool camera_given = true;
  SceneDescription scene = load_scene(o.scene, scene_assignments(o), &camera_given);
  check_outputs_against(o, scene, first, animation);
  apply_flags(o, scene);
  check_image_fits(scene);
  scene.render.region = frame_region(o, scene);
  if (animation && last > first && scene.camera_path.empty()) {
    note("--frames " + o.frames + ": the scene has no camera.path, so every frame is the same");
  }
  // Import once; every frame reuses the classification, priority orders and mesh levels.
  std::vector<PreparedObject> objects = prepare_scene(scene, rendering_prepare_options(cache));
  require_texture_support(objects);
  const double import_seconds = seconds_since(start);
  if (!camera_given) {
    scene.camera = framing_camera(rendered_bounds(objects, scene), scene.camera);
    const auto& c = scene.camera;
    note("the scene has no camera: looking at (" + std::to_string(c.look_at[0]) + ", " +
         std::to_string(c.look_at[1]) + ", " + std::to_string(c.look_at[2]) + ") from (" +
         std::to_string(c.eye[0]) + ", " + std::to_string(c.eye[1]) + ", " +
         std::to_string(c.eye[2]) + "), framing the scene's bounds (set camera.eye, --eye ...)");
  }
  nlohmann::json frames = nlohmann::json::array();
  render::Device device;  // one Embree device for every frame of the run
  for (long frame = first; frame <= last; ++frame) {
    SceneDescription at = scene;
    at.camera = camera_at(scene, static_cast<double>(frame));
    const std::string out = animation ? frame_path(o.out, frame) : o.out;
    FrameResult result;
    {
      const ProgressStep step("rendering " + out + " (" + std::to_string(at.camera.width) + " x " +
                              std::to_string(at.camera.height) + ")");
      result = render_frame(objects, at, !o.no_simplify, max_bytes, &device);
    }
    if (result.detail_scale < 1.0) {
      note("--max-memory " + o.max_memory + " lowered the detail of " + out + " to " +
           std::to_string(100.0 * result.detail_scale) + " % of what its screen size asks");
    }
    nlohmann::json stats = to_json(result);
    stats["frame"] = frame;
    stats["image"] = out;
    frames.push_back(stats);
    // A path that cannot be written is the user's to fix: exit 2 like any other bad input.
    try {
      render::write_image(out, result.image);
    } catch (const std::runtime_error& e) {
      throw InputError(e.what());
    }
    if (verbosity() != Verbosity::quiet) {
      std::cerr << "rendered " << out << ": " << result.triangles << " triangles, "
                << result.render_stats.trace_seconds << " s trace\n";
    }
  }
  if (!o.stats.empty()) {
    // One schema for a still and an animation: the run's fields and "frames"; a still also
    // keeps its one frame's fields at the top level, where they always were.
    nlohmann::json stats = animation ? nlohmann::json::object() : frames[0];
    stats["frames"] = frames;
    stats["scene"] = o.scene;
    stats["version"] = version();
    stats["commit"] = commit();
    stats["settings"] = run_settings(scene, o);
    stats["import_seconds"] = import_seconds;
    stats["total_seconds"] = seconds_since(start);
    try {
      files::write_file_atomically(o.stats, stats.dump(2) + "\n");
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
  app->add_option("-o,--output", o->out,
                  "Output image: .exr (every channel, float), .png, or any format OpenImageIO "
                  "writes (.jpg .tif .hdr ...; case-insensitive)")
      ->required();
  app->add_flag("--no-simplify", o->no_simplify, "Render every object whole (the reference)");
  app->add_option("--spp", o->spp, "Samples per pixel, a perfect square (default: the scene's)")
      ->check(perfect_square())
      ->default_str("scene");
  app->add_option("--seed", o->seed, "Sampling seed (default: the scene's)")
      ->check(integer_at_least(0))
      ->default_str("scene");
  app->add_option("--threads", o->threads,
                  "Rendering threads, 0 = all; the image is the same (default: the scene's)")
      ->check(integer_at_least(0))
      ->default_str("scene");
  app->add_option("--size", o->size, "Image size in pixels, WIDTHxHEIGHT (e.g. 1920x1080)")
      ->default_str("scene");
  app->add_option("--eye", o->eye, "Camera position x,y,z in scene units (camera.eye)")
      ->default_str("scene");
  app->add_option("--look-at", o->look_at, "Point the camera looks at, x,y,z (camera.look_at)")
      ->default_str("scene");
  app->add_option("--fov", o->fov, "Vertical field of view in degrees (camera.fov)")
      ->check(CLI::Range(0.01, 179.0))
      ->default_str("scene");
  app->add_option("--set", o->assignments,
                  "Set any scene key, KEY.PATH=VALUE (JSON value), e.g. --set render.shadows=false "
                  "--set objects[0].color=[1,0,0]; repeatable, applied before the flags above");
  app->add_option("--stats", o->stats,
                  "Write the run's settings, version, times and every frame's per-object "
                  "decisions as JSON (.json)");
  app->add_option("--max-memory", o->max_memory,
                  "Memory budget for each frame's geometry and BVH (bytes, or 512M, 2G): detail is "
                  "reduced to fit (said on stderr), or the render is refused with the size it needs")
      ->default_str("none");
  app->add_option("--frames", o->frames,
                  "Render frames A:B along the camera path; '#'s in the output name become the "
                  "frame number (f####.png)");
  app->add_option("--tile", o->tile,
                  "Render only tile I/N of the frame (0 <= I < N): band I of N bands of whole "
                  "16-pixel rows, with the samples it has in the whole frame; output .exr, for "
                  "thicket assemble");
  app->add_option("--region", o->region,
                  "Render only pixels x0,y0,x1,y1 ([x0, x1) x [y0, y1)) of the frame; output .exr");
  o->common.add_to(app, true);
  return {app, [o] { return run(*o); }};
}

}  // namespace thicket::hybrid::cli
