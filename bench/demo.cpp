#include "bench/demo.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "hybrid/frame/stats_json.h"
#include "hybrid/frame/scene_json.h"
#include "files/atomic_file.h"
#include "hybrid/frame/pipeline.h"
#include "hybrid/frame/prepared_object.h"
#include "render/compare.h"
#include "render/heat_map.h"
#include "render/image_io.h"
#include "render/labels.h"

namespace thicket::bench {
using namespace hybrid;

std::vector<double> demo_distances() { return {3.0, 12.0, 40.0, 120.0}; }

SceneDescription demo_scene(double distance) {
  SceneDescription s;
  s.source = "<demo>";
  s.camera.width = 480;
  s.camera.height = 360;
  s.camera.vertical_fov_degrees = 30.f;
  // Looking at the plant's middle from a little above, at the given distance.
  const float d = static_cast<float>(distance);
  s.camera.look_at = {0.f, 0.5f, 0.f};
  s.camera.eye = {0.3f * d, 0.5f + 0.25f * d, 0.92f * d};
  s.render.samples_per_axis = 4;  // 16 samples per pixel: k_max = 16 (Eq 23)
  s.render.seed = 1;
  s.lighting.sun_direction = {0.4f, 0.8f, 0.45f};
  s.lighting.sun_irradiance = {3.2f, 3.0f, 2.7f};
  s.lighting.sky_radiance = {0.35f, 0.42f, 0.55f};
  ObjectDescription plant;
  plant.name = "sagebrush";
  plant.source = SagebrushSettings{};
  ObjectDescription ground;
  ground.name = "terrain";
  TerrainSettings terrain;
  terrain.size = 120.f;      // fills the far views to the horizon: never decimated
  terrain.resolution = 240;  // 114,242 triangles
  terrain.height = 3.f;
  ground.source = terrain;
  ObjectDescription rock;  // element detail small on screen when far: decimated
  rock.name = "rock";
  rock.source = RockSettings{};
  rock.position = {-1.2f, 0.f, -0.3f};
  s.objects = {plant, rock, ground};
  return s;
}

namespace {

// Pixels that show the plant in either image.
std::vector<uint8_t> object_mask(const render::Image& a, const render::Image& b, uint32_t id) {
  std::vector<uint8_t> mask(a.object_id.size());
  for (size_t i = 0; i < mask.size(); ++i) {
    mask[i] = a.object_id[i] == id || b.object_id[i] == id;
  }
  return mask;
}

std::string megabytes(size_t bytes) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f", static_cast<double>(bytes) / (1024.0 * 1024.0));
  return text;
}

// The captions of a distance's comparison: what each image is and its numbers.
std::vector<std::string> compare_labels(const FrameResult& full, const FrameResult& simple,
                                        const render::Comparison& plant) {
  const AggregatePlan& a = *simple.plans[0].aggregate;
  // Short enough for the demo's 480-pixel images at the band's 13-pixel font.
  char left[128], right[160];
  std::snprintf(left, sizeof left, "full: %zu leaves, %zu triangles",
                full.plans[0].aggregate->elements_rendered, full.triangles);
  std::snprintf(right, sizeof right, "simplified: lambda %.3g, %zu leaves, plant RMSE %.4f",
                a.lambda, a.elements_rendered, plant.rmse);
  return {left, right};
}

}  // namespace

int run_demo(const std::string& out_dir, std::ostream& log) {
  namespace fs = std::filesystem;
  fs::create_directories(out_dir);
  const auto t0 = std::chrono::steady_clock::now();
  SceneDescription scene = demo_scene(demo_distances().front());
  log << "preparing the demo scene: " << scene.objects[0].get<SagebrushSettings>()->leaves
      << "-leaf plant and a terrain...\n";
  PrepareOptions render;  // as thicket render prepares: no texture coordinates
  render.texcoords = false;
  std::vector<PreparedObject> objects = prepare_scene(scene, render);
  const double prepare_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  log << "  " << objects[0].element_count() << " leaves in "
      << objects[0].statistics.groups.size() << " groups, rock " << objects[1].mesh.face_count()
      << " faces, terrain " << objects[2].mesh.face_count() << " faces, prepared in "
      << prepare_seconds << " s\n";

  std::ostringstream table;
  table << "| distance | B (px) | b | lambda | alpha | leaves | triangles | new LOD (s) | "
           "simplify (s) | build (s) | trace (s) | frame (s) | memory (MB) | RMSE plant | "
           "RMSE image | plant mean |\n"
        << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  nlohmann::json all_stats = nlohmann::json::array();
  for (double distance : demo_distances()) {
    scene = demo_scene(distance);
    const FrameResult full = render_frame(objects, scene, /*simplify=*/false);
    const FrameResult simple = render_frame(objects, scene, /*simplify=*/true);
    const auto mask = object_mask(full.image, simple.image, objects[0].id);
    const render::Comparison plant = render::compare(full.image, simple.image, &mask);
    const render::Comparison image = render::compare(full.image, simple.image);
    const std::string stem = out_dir + "/distance-" + std::to_string(int(distance));
    render::write_image(stem + "-full.png", full.image);
    render::write_image(stem + "-simplified.png", simple.image);
    render::write_image(stem + "-compare.png",
                        render::labelled_side_by_side({&full.image, &simple.image},
                                                      compare_labels(full, simple, plant)));
    // Lambda per pixel, like the paper's Figure 14 (right).
    render::write_image(stem + "-lambda.png", render::lambda_heat_map(simple.image));
    auto mean_luma = [](const render::Comparison& c, bool second) {
      double sum = 0;
      for (const auto& ch : c.channels) sum += second ? ch.mean_b : ch.mean_a;
      return sum / 3;
    };
    auto row = [&](const FrameResult& f, const char* label, const render::Comparison* p,
                   const render::Comparison* i) {
      const AggregatePlan& a = *f.plans[0].aggregate;
      char line[512];
      std::snprintf(line, sizeof line,
                    "| %g %s | %.0f | %.3g | %.3g | %.3g | %zu | %zu | %.2f | %.2f | %.2f | "
                    "%.2f | %.2f | %s | %s | %s | %.4f |\n",
                    distance, label, a.B, a.b, a.lambda, a.alpha, a.elements_rendered,
                    f.triangles, f.new_level_seconds, f.simplify_seconds,
                    f.render_stats.build_seconds, f.render_stats.trace_seconds,
                    f.simplify_seconds + f.render_stats.build_seconds +
                        f.render_stats.trace_seconds,
                    megabytes(f.scene_bytes).c_str(),
                    p ? std::to_string(p->rmse).substr(0, 6).c_str() : "-",
                    i ? std::to_string(i->rmse).substr(0, 6).c_str() : "-",
                    mean_luma(plant, p != nullptr));
      table << line;
    };
    row(full, "full", nullptr, nullptr);
    row(simple, "simplified", &plant, &image);
    nlohmann::json entry = {{"distance", distance},
                            {"full", to_json(full)},
                            {"simplified", to_json(simple)},
                            {"rmse_plant", plant.rmse},
                            {"rmse_image", image.rmse},
                            {"psnr_image", std::isfinite(image.psnr) ? image.psnr : 999.0}};
    all_stats.push_back(entry);
    log << "  distance " << distance << ": lambda " << simple.plans[0].aggregate->lambda
        << ", plant RMSE " << plant.rmse << "\n";
  }
  files::write_file_atomically(out_dir + "/demo.json", to_json(demo_scene(demo_distances()[2])).dump(2));
  files::write_file_atomically(out_dir + "/demo-stats.json", all_stats.dump(2));
  files::write_file_atomically(out_dir + "/demo-table.md", table.str());
  log << "\n" << table.str() << "\nimages, demo.json and demo-stats.json in " << out_dir << "\n";
  return 0;
}

}  // namespace thicket::bench
