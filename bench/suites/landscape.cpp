// Landscape: many plants, each its own random variation, packed into element files and streamed
// from them; a field seen across, and the same plants spread out to near the horizon.

#include <unistd.h>

#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "bench/demo.h"
#include "bench/plot.h"
#include "bench/runner.h"
#include "bench/suites/suite.h"
#include "hybrid/assets/pack.h"
#include "hybrid/input_error.h"
#include "render/compare.h"
#include "render/image_io.h"
#include "render/sampling.h"
#include "stochastic/element_file.h"

namespace thicket::bench {
using namespace hybrid;

namespace {


// Where the landscape's packed plants live: the caller's folder (kept, so a second run reuses
// them), or a temporary one removed afterwards.
class PlantCache {
 public:
  explicit PlantCache(const std::string& dir) {
    if (!dir.empty()) {
      dir_ = dir;
    } else {
      dir_ = std::filesystem::temp_directory_path() /
             ("thicket-bench-" + std::to_string(::getpid()) + "-plants");
      temporary_ = true;
    }
    std::filesystem::create_directories(dir_);
  }
  ~PlantCache() {
    std::error_code ignored;
    if (temporary_) std::filesystem::remove_all(dir_, ignored);
  }
  PlantCache(const PlantCache&) = delete;
  PlantCache& operator=(const PlantCache&) = delete;
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

 private:
  std::filesystem::path dir_;
  bool temporary_ = false;
};

struct LandscapePlant {
  SagebrushSettings settings;
  std::array<float, 3> position{};
  std::string file;  // its element file
};

// The file name records every setting the plant's geometry depends on, so a cached file is
// reused only for the plant it was packed from.
std::string plant_file_name(const SagebrushSettings& s) {
  char name[160];
  std::snprintf(name, sizeof name, "sagebrush-s%llu-n%u-h%.4f-w%.4f-l%.4f-%.4f-f%.3f-t%u.thkel",
                static_cast<unsigned long long>(s.seed), s.leaves, s.height, s.width,
                s.leaf_length, s.leaf_width, s.flower_fraction, s.leaves_per_twig);
  return name;
}

// A cached file is used when it opens (header, layout and statistics check out) and holds the
// plant's leaf count in the order it would be packed in; anything else is packed anew.
bool usable_pack(const std::string& path, const LandscapePlant& plant, uint64_t order_seed) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return false;
  try {
    const stochastic::ElementFile file(path);
    return file.element_count() == plant.settings.leaves &&
           file.order() == stochastic::PriorityOrderKind::random &&
           file.order_seed() == order_seed;
  } catch (const stochastic::ElementFileError&) {
    return false;
  }
}

// Opens every element file of the scene afresh, as a new render process would: nothing
// verified, nothing counted yet.
void reopen_element_files(std::vector<PreparedObject>& objects) {
  for (PreparedObject& o : objects) {
    if (o.element_file) {
      o.element_file = std::make_shared<stochastic::ElementFile>(o.element_file->path());
    }
  }
}

size_t element_bytes_touched(const std::vector<PreparedObject>& objects) {
  size_t bytes = 0;
  for (const PreparedObject& o : objects) {
    if (o.element_file) bytes += o.element_file->counters().bytes_touched;
  }
  return bytes;
}

size_t physical_memory_bytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
  return pages > 0 && page > 0 ? static_cast<size_t>(pages) * static_cast<size_t>(page) : 0;
}

// [0, 1) from x, for the deterministic jitter of the horizon layout (render's mixer).
double unit_hash(uint64_t x) { return static_cast<double>(render::mix64(x) >> 11) * 0x1.0p-53; }

// The base-2 radical inverse of i (van der Corput): the second coordinate of a Hammersley set.
double radical_inverse_2(uint64_t i) {
  double inverse = 0, digit = 0.5;
  for (; i; i >>= 1, digit *= 0.5) inverse += digit * static_cast<double>(i & 1);
  return inverse;
}

// The landscape's two views of the same plants (the same seeds, sizes and element files):
//   field    the plants on a square grid (2.5 units apart, jittered), seen across the field from
//            its near edge, from 4 units up: most plants at middle distance.
//   horizon  the plants spread with uniform area density over the camera's ground wedge (its
//            horizontal field of view) from 2 units to kHorizonFar, seen from 2 units up
//            looking 10 degrees down, so the flat ground runs to within a few pixels of the
//            horizon: few plants near, most far (the paper's Figure 3 stretches "from the near
//            distance to the far horizon"). Places are a jittered Hammersley set: plant i at
//            area fraction (i + xi) / n of the wedge and at angle fraction radical_inverse_2(i)
//            (plus xi' / n), xi and xi' hashes of i; radius sqrt(r0^2 + u (r1^2 - r0^2)).
constexpr float kHorizonNear = 2.f;
// Where a plant (about 1 unit tall) is about one pixel tall at 360 pixels and 45 degrees.
constexpr float kHorizonFar = 400.f;

struct LandscapeView {
  std::string name;   // "field", "horizon"
  std::string scene;  // the rows' scene
  std::string image;  // SUITE-IMAGE.png
};

void landscape_view(Runner& run, const LandscapeView& view, SceneDescription scene,
                    const std::vector<LandscapePlant>& plants, size_t leaves_per_plant,
                    double pack_seconds, size_t reused) {
  const size_t plant_count = plants.size();
  for (size_t i = 0; i < plant_count; ++i) {
    ObjectDescription plant;
    plant.name = "plant-" + std::to_string(i);
    plant.source = ElementsSource{plants[i].file};
    plant.position = plants[i].position;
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

// Packs every plant into its own priority-ordered element file, two at a time: generate,
// classify, order, write, free. Only one plant's soup per thread is ever in memory, however
// many leaves the landscape has. Both views read the same files. Returns the seconds taken;
// `reused`: the plants whose cached file was usable.
double pack_plants(Runner& run, std::vector<LandscapePlant>& plants, const PlantCache& cache,
                   const std::string& cache_dir, size_t& reused_plants) {
  run.note("packing " + std::to_string(plants.size()) + " plants of " +
           std::to_string(plants.front().settings.leaves) + " leaves into " +
           (cache_dir.empty() ? std::string("a temporary folder") : cache_dir));
  const auto pack_start = Clock::now();
  std::atomic<size_t> reused{0}, done{0};
  std::mutex progress;
  tbb::parallel_for(size_t{0}, plants.size(), [&](size_t i) {
    LandscapePlant& p = plants[i];
    p.file = cache.path(plant_file_name(p.settings));
    const uint64_t order_seed = 1 + i;
    if (usable_pack(p.file, p, order_seed)) {
      ++reused;
    } else {
      PackSettings settings;
      settings.seed = order_seed;
      // The landscape's scene renders without simplification.visibility_correction: its plants'
      // escape weights would double the packing time for nothing.
      settings.escape_weights = false;
      pack_elements(generate_sagebrush(p.settings), "landscape plant " + std::to_string(i),
                    p.file, settings);
    }
    const size_t n = ++done;
    if (n % 25 == 0 || n == plants.size()) {
      std::lock_guard<std::mutex> lock(progress);
      run.note("packed " + std::to_string(n) + " of " + std::to_string(plants.size()) + " plants (" +
               format("%.0f s", seconds_since(pack_start)) + ")");
    }
  });
  reused_plants = reused;
  return seconds_since(pack_start);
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

  std::vector<LandscapePlant> plants(plant_count);
  for (size_t i = 0; i < plant_count; ++i) {
    LandscapePlant& p = plants[i];
    p.settings.seed = 1000 + static_cast<uint64_t>(i);
    p.settings.leaves = leaves_per_plant;
    // A deterministic jitter of size and place, from the plant's index.
    const double u = std::fmod(0.618034 * static_cast<double>(i + 1), 1.0);
    const double v = std::fmod(0.754878 * static_cast<double>(i + 1), 1.0);
    p.settings.height = static_cast<float>(0.8 + 0.5 * u);
    p.settings.width = static_cast<float>(1.0 + 0.5 * v);
    const int column = static_cast<int>(i) % side, row = static_cast<int>(i) / side;
    p.position = {kSpacing * static_cast<float>(column - side / 2) + 0.8f * static_cast<float>(v - 0.5),
                  0.f, -kSpacing * static_cast<float>(row) + 0.8f * static_cast<float>(u - 0.5)};
  }

  // Pack every plant into its own priority-ordered element file (pack_plants); the cache (a
  // temporary folder without --cache) lives until both views are rendered.
  PlantCache cache(options.cache_dir);
  size_t reused = 0;
  const double pack_seconds = pack_plants(run, plants, cache, options.cache_dir, reused);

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
    landscape_view(run, {"field", "landscape", "landscape"}, scene, plants, leaves_per_plant,
                   pack_seconds, reused);
  }
  if (which != "field") {
    SceneDescription scene = base;
    ObjectDescription ground;
    ground.name = "terrain";
    TerrainSettings terrain;
    // Flat beyond the farthest plant; the terrain's hills past it (up to 500 units ahead) are
    // the horizon.
    terrain.size = 2.5f * kHorizonFar;
    terrain.resolution = 240;
    terrain.height = 3.f;
    terrain.flat_radius = 1.1f * kHorizonFar;
    ground.source = terrain;
    scene.objects.push_back(ground);
    scene.camera.eye = {0.f, 2.f, 0.f};
    const float pitch = 10.f * 3.14159265f / 180.f;
    scene.camera.look_at = {0.f, 2.f - 100.f * std::tan(pitch), -100.f};
    // The view's ground wedge: the horizontal field of view about -z.
    const double aspect = double(scene.camera.width) / double(scene.camera.height);
    const double half_angle =
        std::atan(std::tan(0.5 * scene.camera.vertical_fov_degrees * 3.14159265358979 / 180.0) * aspect);
    std::vector<LandscapePlant> placed = plants;
    const double n = static_cast<double>(plant_count);
    const double r0 = kHorizonNear, r1 = kHorizonFar;
    for (size_t i = 0; i < plant_count; ++i) {
      const double u = (static_cast<double>(i) + unit_hash(2 * i)) / n;
      const double v = std::fmod(radical_inverse_2(i) + unit_hash(2 * i + 1) / n, 1.0);
      const double r = std::sqrt(r0 * r0 + u * (r1 * r1 - r0 * r0));  // uniform in area
      const double angle = (2.0 * v - 1.0) * half_angle;
      placed[i].position = {static_cast<float>(r * std::sin(angle)), 0.f,
                            static_cast<float>(-r * std::cos(angle))};
    }
    landscape_view(run, {"horizon", "landscape horizon", "horizon"}, scene, placed,
                   leaves_per_plant, pack_seconds, reused);
  }
}

}  // namespace thicket::bench
