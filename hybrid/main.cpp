// The thicket command line. Exit codes: 0 success, 2 bad usage or bad input (the message names
// the file and what is wrong), 1 any other failure.
#include <CLI/CLI.hpp>

#include <cmath>
#include <filesystem>
#include <iostream>

#include "hybrid/atomic_file.h"
#include "hybrid/classification_report.h"
#include "hybrid/demo.h"
#include "hybrid/input_error.h"
#include "hybrid/mesh_import.h"
#include "hybrid/pipeline.h"
#include "hybrid/prepared_object.h"
#include "hybrid/scene.h"
#include "render/image_io.h"

namespace {

using namespace thicket::hybrid;

constexpr int kBadInput = 2;

void check_output_path(const std::string& path) {
  const auto parent = std::filesystem::path(path).parent_path();
  if (!parent.empty() && !std::filesystem::is_directory(parent)) {
    throw InputError(path + ": the output folder " + parent.string() + " does not exist");
  }
  const auto ext = std::filesystem::path(path).extension().string();
  if (ext != ".png" && ext != ".exr") {
    throw InputError(path + ": output must be .png or .exr (got '" + ext + "')");
  }
}

int run_render(const std::string& scene_path, const std::string& out, bool no_simplify, int spp,
               long long seed, int threads, const std::string& stats_path) {
  check_output_path(out);
  SceneDescription scene = load_scene(scene_path);
  if (spp > 0) {
    const int n = static_cast<int>(std::lround(std::sqrt(spp)));
    if (n * n != spp) throw InputError("--spp " + std::to_string(spp) +
                                       ": must be a perfect square (1, 4, 9, 16, ...)");
    scene.render.samples_per_axis = n;
  }
  if (seed >= 0) scene.render.seed = static_cast<uint64_t>(seed);
  if (threads >= 0) scene.render.threads = threads;
  std::vector<PreparedObject> objects = prepare_scene(scene);
  const FrameResult frame = render_frame(objects, scene, !no_simplify);
  thicket::render::write_image(out, frame.image);
  if (!stats_path.empty()) {
    nlohmann::json stats = to_json(frame);
    stats["scene"] = scene_path;
    stats["image"] = out;
    write_file_atomically(stats_path, stats.dump(2) + "\n");
  }
  std::cerr << "rendered " << out << ": " << frame.triangles << " triangles, "
            << frame.render_stats.trace_seconds << " s trace\n";
  return 0;
}

int run_classify(const std::string& mesh_path, bool json) {
  const TriangleSoup soup = load_mesh(mesh_path);
  const nlohmann::json report = classification_report(soup, ClassificationSettings{});
  if (json) {
    std::cout << report.dump() << "\n";
    return 0;
  }
  std::cout << mesh_path << ": " << report["components"] << " connected components\n";
  for (const auto& reason : report["reasons"]) std::cout << "  " << reason.get<std::string>() << "\n";
  std::cout << "  element detail: " << report["element_detail"].size() << " mesh(es)\n";
  std::cout << "  aggregate: " << report["aggregate"]["elements"] << " elements in "
            << report["aggregate"]["groups"].size() << " group(s)\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"thicket: renders scenes with enormous geometric detail, simplifying connected "
               "meshes by decimation and aggregates (leaves, grass, hair) stochastically"};
  app.require_subcommand(1);

  std::string scene_path, out, stats_path;
  bool no_simplify = false;
  int spp = 0, threads = -1;
  long long seed = -1;
  CLI::App* render = app.add_subcommand("render", "Render a scene file to an image");
  render->add_option("scene", scene_path, "Scene file (JSON)")->required();
  render->add_option("-o,--output", out, "Output image (.png or .exr)")->required();
  render->add_flag("--no-simplify", no_simplify, "Render every object whole (the reference)");
  render->add_option("--spp", spp, "Samples per pixel, a perfect square (overrides the scene)");
  render->add_option("--seed", seed, "Sampling seed (overrides the scene)");
  render->add_option("--threads", threads, "Rendering threads, 0 = all (the image is the same)");
  render->add_option("--stats", stats_path, "Write per-object decisions and timings as JSON");

  std::string mesh_path;
  bool json = false;
  CLI::App* classify = app.add_subcommand("classify", "Classify a mesh's geometry into element "
                                                       "and aggregate detail");
  classify->add_option("mesh", mesh_path, "Mesh file (.obj or .off)")->required();
  classify->add_flag("--json", json, "Print one JSON object");

  std::string demo_out = "thicket-demo";
  CLI::App* demo = app.add_subcommand("demo", "Render the built-in demo scene near to far, "
                                               "simplified and unsimplified, and print a table");
  demo->add_option("--out", demo_out, "Output folder");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kBadInput;
  }
  try {
    if (*render) return run_render(scene_path, out, no_simplify, spp, seed, threads, stats_path);
    if (*classify) return run_classify(mesh_path, json);
    if (*demo) return run_demo(demo_out, std::cout);
  } catch (const InputError& e) {
    std::cerr << "thicket: " << e.what() << "\n";
    return kBadInput;
  } catch (const std::exception& e) {
    std::cerr << "thicket: " << e.what() << "\n";
    return 1;
  }
  return 1;
}
