// Landscape: many plants, each its own random variation, packed into element files and streamed
// from them; a field seen across, and the same plants spread out to near the horizon.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "bench/demo.h"
#include "bench/plot.h"
#include "bench/runner.h"
#include "bench/suites/plants.h"
#include "bench/suites/suite.h"
#include "hybrid/input_error.h"
#include "render/compare.h"
#include "render/image_io.h"

namespace thicket::bench {
using namespace hybrid;

namespace {

// The landscape's two views of the same plants (the same seeds, sizes and element files):
//   field    the plants on a square grid (2.5 units apart, jittered), seen across the field from
//            its near edge, from 4 units up: most plants at middle distance.
//   horizon  the plants spread with uniform area density over the camera's ground wedge out to
//            near the horizon (plants.h: horizon_scene, horizon_places): few plants near, most
//            far (the paper's Figure 3 stretches "from the near distance to the far horizon").
struct LandscapeView {
  std::string name;   // "field", "horizon"
  std::string scene;  // the rows' scene
  std::string image;  // SUITE-IMAGE.png
};

void landscape_view(Runner& run, const LandscapeView& view, SceneDescription scene,
                    const std::vector<PackedPlant>& plants, const Places& positions,
                    size_t leaves_per_plant, double pack_seconds, size_t reused) {
  const size_t plant_count = plants.size();
  for (size_t i = 0; i < plant_count; ++i) {
    ObjectDescription plant;
    plant.name = "plant-" + std::to_string(i);
    plant.source = ElementsSource{plants[i].file};
    plant.position = positions[i];
    scene.objects.push_back(plant);
  }
  Timed prepared = prepare_timed(scene);
  std::vector<PreparedObject>& objects = prepared.objects;
  std::set<uint32_t> plant_ids;
  size_t leaves = 0, file_bytes = 0, full_triangles = 0;
  for (const PreparedObject& o : objects) {
    if (o.element_file) {
      plant_ids.insert(o.id);
      leaves += o.element_file->element_count();
      file_bytes += o.element_file->counters().file_bytes;
      full_triangles += o.element_file->triangle_count();
    }
    full_triangles += o.mesh.face_count();
  }
  // The unsimplified frame is rendered when its geometry, BVH and the whole of every file it
  // reads fit in 60 % of the machine's memory by the pipeline's own estimate; past that it
  // would be killed or swap, which is the point of this suite.
  const double full_estimate = static_cast<double>(full_triangles) * kBytesPerTriangle +
                               static_cast<double>(file_bytes);
  const bool render_full =
      full_estimate < 0.6 * static_cast<double>(physical_memory_bytes());

  std::optional<Measured> full;
  if (render_full) {
    reopen_element_files(objects);
    full = measure(objects, scene, false, nullptr);
    full->load_bytes = element_bytes_touched(objects);
    run.add(view.scene, "full", 0, 0, scene, *full, &full->frame, plant_ids, prepared.seconds);
  } else {
    run.note(view.name + ": unsimplified frame not rendered: it needs about " +
             format("%.1f GB", full_estimate / 1e9) + " (geometry, BVH, files), more than 60 % " +
             "of this machine's memory");
  }
  reopen_element_files(objects);
  Measured simple = measure(objects, scene, true, nullptr);
  simple.load_bytes = element_bytes_touched(objects);
  run.add(view.scene, "simplified", 0, 0, scene, simple, full ? &full->frame : nullptr,
          plant_ids, prepared.seconds);

  // How the plants' detail was spread: those at full detail (b >= 1), and lambda's quartiles.
  std::vector<double> lambdas;
  for (const ObjectPlan& plan : simple.frame.plans) {
    if (!plant_ids.count(plan.id) || !plan.aggregate) continue;
    lambdas.push_back(plan.skipped ? 0.0 : plan.aggregate->lambda);
  }
  std::sort(lambdas.begin(), lambdas.end());
  const auto quantile = [&](double q) {
    return lambdas.empty() ? kNaN : lambdas[static_cast<size_t>(q * static_cast<double>(lambdas.size() - 1))];
  };
  const size_t whole = static_cast<size_t>(std::count(lambdas.begin(), lambdas.end(), 1.0));
  const size_t skipped = static_cast<size_t>(std::count(lambdas.begin(), lambdas.end(), 0.0));

  const BenchRow* s = find_row(run.rows(), view.scene, "simplified", 0);
  std::ostringstream text;
  text << "### Landscape, " << view.name << " view: " << plant_count << " plants of "
       << leaves_per_plant << " leaves (" << leaves << "), each plant its own generator seed\n\n";
  if (view.name == "field") {
    text << "The plants on a square grid 2.5 units apart (jittered), seen across the field from "
            "its near edge, 4 units up.";
  } else {
    text << "The same plants with uniform area density over the view's ground wedge from "
         << format("%g", kHorizonNear) << " to " << format("%g", kHorizonFar)
         << " units (a jittered Hammersley set), seen from 2 units up looking 10 degrees down.";
  }
  text << " Each plant packed into its own element file (" << format("%.2f", file_bytes / 1e9)
       << " GB in all) in " << format("%.0f", pack_seconds) << " s (" << reused
       << " reused from the cache); import (open and check every file, the terrain) "
       << format("%.1f", prepared.seconds) << " s. Simplify includes reading each plant's prefix "
       << "from its file (warm page cache).\n\n"
       << "| setting | leaves rendered | triangles | read (MB) | simplify (s) | build (s) | "
          "trace (s) | frame (s) | scene (MB) | peak RSS (MB) | RMSE plants | SSIM image |\n"
       << "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  auto line = [&](const char* name, const BenchRow& r, bool compared) {
    char row[512];
    std::snprintf(row, sizeof row,
                  "| %s | %zu | %zu | %.0f | %.2f | %.2f | %.2f | %.2f | %.0f | %.0f | %s | %s |\n",
                  name, r.elements_rendered, r.faces_rendered, megabytes(r.load_bytes),
                  r.simplify_seconds, r.build_seconds, r.trace_seconds, r.frame_seconds(),
                  megabytes(r.scene_bytes), megabytes(r.peak_rss_bytes),
                  compared && std::isfinite(r.rmse) ? format("%.4f", r.rmse).c_str() : "-",
                  compared && std::isfinite(r.ssim_image) ? format("%.4f", r.ssim_image).c_str()
                                                          : "-");
    text << row;
  };
  if (const BenchRow* f = find_row(run.rows(), view.scene, "full", 0)) {
    line("full", *f, false);
  } else {
    text << "| full | " << leaves << " | " << full_triangles
         << " | not rendered: needs about " << format("%.1f", full_estimate / 1e9)
         << " GB by the pipeline's estimate | | | | | | | | |\n";
  }
  line("simplified", *s, true);
  text << "\nPlants at full detail (b >= 1): " << whole << "; skipped (off screen, no shadow): "
       << skipped << "; lambda over the plants: quartiles " << format("%.3g", quantile(0.25))
       << " / " << format("%.3g", quantile(0.5)) << " / " << format("%.3g", quantile(0.75))
       << ", max " << format("%.3g", quantile(1.0)) << "; leaves rendered "
       << format("%.1f", 100.0 * double(s->elements_rendered) / double(std::max<size_t>(leaves, 1)))
       << " % of " << leaves << ".\n\nShare of frame time, simplified: " << frame_shares(*s)
       << " (load is 0 here: each plant's prefix is read inside simplify).\n\n";
  run.summary() << text.str();
  const std::string path = run.output(run.suite() + "-" + view.image + ".png");
  if (!path.empty()) {
    if (full) {
      render::Image sheet = half(render::side_by_side({&full->frame.image, &simple.frame.image}));
      draw_text(sheet, 6, 16, "unsimplified", 13, {1.f, 1.f, 1.f});
      draw_text(sheet, full->frame.image.width / 2 + 8, 16, "simplified", 13, {1.f, 1.f, 1.f});
      render::write_image(path, sheet);
    } else {
      render::Image image = half(simple.frame.image);
      draw_text(image, 6, 16, "simplified", 13, {1.f, 1.f, 1.f});
      render::write_image(path, image);
    }
  }
}

}  // namespace

void landscape(Runner& run, const BenchOptions& options) {
  // Plants of at most the paper's 320,000 leaves, at least 100 of them; every plant its own
  // generator seed, size and place, so no two share geometry.
  constexpr size_t kMaxLeavesPerPlant = 320000, kMinPlants = 100, kMinLeavesPerPlant = 1000;
  const size_t total = options.landscape_leaves;
  if (total < kMinPlants * kMinLeavesPerPlant) {
    throw InputError("bench landscape: --leaves must be at least " +
                     std::to_string(kMinPlants * kMinLeavesPerPlant) + " (100 plants of 1,000)");
  }
  const std::string& which = options.landscape_view;
  if (which != "field" && which != "horizon" && which != "both") {
    throw InputError("bench landscape: --view must be field, horizon or both, not \"" + which + "\"");
  }
  const size_t plant_count =
      std::max(kMinPlants, (total + kMaxLeavesPerPlant - 1) / kMaxLeavesPerPlant);
  const auto leaves_per_plant = static_cast<uint32_t>((total + plant_count - 1) / plant_count);
  const int side = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(plant_count))));
  constexpr float kSpacing = 2.5f;
  const float field = kSpacing * static_cast<float>(side);

  std::vector<PackedPlant> plants(plant_count);
  Places field_places(plant_count);
  for (size_t i = 0; i < plant_count; ++i) {
    PackedPlant& p = plants[i];
    p.order_seed = 1 + i;
    p.settings.seed = 1000 + static_cast<uint64_t>(i);
    p.settings.leaves = leaves_per_plant;
    // A deterministic jitter of size and place, from the plant's index.
    const double u = std::fmod(0.618034 * static_cast<double>(i + 1), 1.0);
    const double v = std::fmod(0.754878 * static_cast<double>(i + 1), 1.0);
    p.settings.height = static_cast<float>(0.8 + 0.5 * u);
    p.settings.width = static_cast<float>(1.0 + 0.5 * v);
    const int column = static_cast<int>(i) % side, row = static_cast<int>(i) / side;
    field_places[i] = {kSpacing * static_cast<float>(column - side / 2) + 0.8f * static_cast<float>(v - 0.5),
                  0.f, -kSpacing * static_cast<float>(row) + 0.8f * static_cast<float>(u - 0.5)};
  }

  // Pack every plant into its own priority-ordered element file (pack_plants); the cache (a
  // temporary folder without --cache) lives until both views are rendered.
  PlantCache cache(options.cache_dir);
  size_t reused = 0;
  const double pack_seconds = pack_plants(run, plants, cache, options.cache_dir, "landscape plant", reused);

  SceneDescription base = demo_scene(10.0);
  base.source = "<bench landscape>";
  base.render.progress = false;
  base.objects.clear();
  base.camera.vertical_fov_degrees = 45.f;

  if (which != "horizon") {
    SceneDescription scene = base;
    ObjectDescription ground;
    ground.name = "terrain";
    TerrainSettings terrain;
    terrain.size = std::max(120.f, 6.f * field);
    terrain.resolution = 240;
    terrain.height = 3.f;
    terrain.flat_radius = 1.2f * field;  // the field is flat: plants placed at y = 0 stand on it
    ground.source = terrain;
    scene.objects.push_back(ground);
    // Across the field from its near edge: near plants fill the view, far ones are small.
    scene.camera.eye = {0.f, 4.f, 11.f};
    scene.camera.look_at = {0.f, 0.f, -1.3f * field};
    landscape_view(run, {"field", "landscape", "landscape"}, scene, plants, field_places,
                   leaves_per_plant,
                   pack_seconds, reused);
  }
  if (which != "field") {
    const SceneDescription scene = horizon_scene(base);
    landscape_view(run, {"horizon", "landscape horizon", "horizon"}, scene, plants,
                   horizon_places(scene.camera, plant_count), leaves_per_plant, pack_seconds,
                   reused);
  }
}

}  // namespace thicket::bench
