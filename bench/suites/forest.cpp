// Forest: a few plant prototypes placed as many instances over the horizon view, every instance
// planned by its own size on screen, the instances at one level of one prototype sharing one
// simplified copy (SimplificationSettings::instance_levels), beside what the same scene would
// need flattened (every instance its own geometry).

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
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
#include "files/atomic_file.h"
#include "hybrid/frame/scene_json.h"
#include "hybrid/input_error.h"
#include "render/image_io.h"

namespace thicket::bench {
using namespace hybrid;

namespace {

// Prototype i: its own generator seed and a shape of its own (height, width, leaf size, twigs,
// flowers) from a low-discrepancy sequence in i, so no two prototypes look alike.
PackedPlant forest_prototype(size_t i, uint32_t leaves) {
  const auto f = [&](double a) { return std::fmod(a * static_cast<double>(i + 1), 1.0); };
  PackedPlant p;
  p.order_seed = 1 + i;
  SagebrushSettings& s = p.settings;
  s.seed = 7000 + static_cast<uint64_t>(i);
  s.leaves = leaves;
  s.height = static_cast<float>(0.7 + 0.9 * f(0.618034));
  s.width = static_cast<float>(0.8 + 1.0 * f(0.754878));
  s.leaf_length = static_cast<float>(0.016 + 0.010 * f(0.569840));
  s.leaf_width = 0.4f * s.leaf_length;
  s.flower_fraction = static_cast<float>(0.4 * f(0.362123));
  s.leaves_per_twig = 32 + 16 * static_cast<uint32_t>(4.0 * f(0.822700));
  return p;
}

struct ForestSize {
  size_t instances = 0, prototypes = 0;
  uint32_t leaves = 0;  // per prototype
};

ForestSize forest_size(const BenchOptions& options) {
  ForestSize size{options.forest_instances, options.forest_prototypes,
                  static_cast<uint32_t>(options.forest_leaves)};
  if (size.prototypes < 1 || size.instances < size.prototypes) {
    throw InputError("bench forest: --instances (" + std::to_string(size.instances) +
                     ") must be at least --prototypes (" + std::to_string(size.prototypes) +
                     "), and that at least 1");
  }
  if (options.forest_leaves < 100 || options.forest_leaves > 10000000) {
    throw InputError("bench forest: --leaves (leaves per prototype) must be from 100 to "
                     "10,000,000, not " + std::to_string(options.forest_leaves));
  }
  return size;
}

// The horizon view with the terrain first, then the prototypes (rendered only through their
// instances): every instance a prototype (by a hash of its index), turned about y and scaled
// by 0.75 to 1.25, at its place of the horizon view's uniform layout.
SceneDescription forest_scene(const std::vector<PackedPlant>& prototypes, size_t instances) {
  SceneDescription base = demo_scene(10.0);
  base.source = "<bench forest>";
  base.render.progress = false;
  base.objects.clear();
  base.camera.vertical_fov_degrees = 45.f;
  SceneDescription scene = horizon_scene(base);
  const size_t first_prototype = scene.objects.size();
  for (size_t i = 0; i < prototypes.size(); ++i) {
    ObjectDescription plant;
    plant.name = "prototype-" + std::to_string(i);
    plant.source = ElementsSource{prototypes[i].file};
    scene.objects.push_back(plant);
  }
  const Places places = horizon_places(scene.camera, instances);
  scene.instances.resize(instances);
  for (size_t k = 0; k < instances; ++k) {
    InstanceDescription& instance = scene.instances[k];
    instance.name = "tree-" + std::to_string(k);
    instance.object = first_prototype + static_cast<size_t>(unit_hash(3 * k + 1) *
                                                            static_cast<double>(prototypes.size()));
    const float turn = static_cast<float>(360.0 * unit_hash(3 * k + 2));
    const float scale = static_cast<float>(0.75 + 0.5 * unit_hash(3 * k + 3));
    instance.transform = compose_transform(places[k], {0.f, turn, 0.f}, {scale, scale, scale});
  }
  return scene;
}

// What the instances show (each counted at its own place) and how their copies spread over
// prototypes and levels.
struct InstanceTally {
  size_t shown_leaves = 0, shown_triangles = 0, skipped = 0, blended = 0;
  size_t prototypes = 0;   // with an instance drawn
  size_t level_slots = 0;  // (prototype, level) pairs the instances are drawn with
  // The levels each prototype's instances span, 2^(-j / levels) from the largest lambda's j to
  // the smallest's, summed over the prototypes: a bound on the copies.
  size_t level_span = 0;
};

InstanceTally tally_instances(const FrameResult& f, const std::vector<PreparedObject>& objects,
                              const SceneDescription& scene) {
  InstanceTally t;
  std::map<size_t, std::set<double>> levels_of;  // per prototype, the lambda levels of its copies
  for (size_t k = 0; k < scene.instances.size(); ++k) {
    const ObjectPlan& p = f.plans[objects.size() + k];
    if (p.skipped || !p.aggregate) {
      t.skipped += p.skipped ? 1 : 0;
      continue;
    }
    const PreparedObject& o = objects[scene.instances[k].object];
    t.shown_leaves += p.aggregate->elements_rendered;
    t.shown_triangles += static_cast<size_t>(
        std::llround(double(p.aggregate->elements_rendered) * double(o.element_file->triangle_count()) /
                     double(std::max<size_t>(o.element_count(), 1))));
    t.blended += p.aggregate->shared_levels.size() > 1 ? 1 : 0;
    for (const AggregatePlan::SharedLevel& l : p.aggregate->shared_levels) {
      levels_of[scene.instances[k].object].insert(l.lambda);
    }
  }
  const int per_halving = scene.simplification.instance_levels;
  const auto j = [&](double lambda) { return std::llround(-std::log2(lambda) * per_halving); };
  for (const auto& [object, levels] : levels_of) {
    t.level_slots += levels.size();
    t.level_span += static_cast<size_t>(j(*levels.begin()) - j(*levels.rbegin())) + 1;
  }
  t.prototypes = levels_of.size();
  return t;
}

// The scene's size and how it was made, for the summary.
struct ForestScale {
  size_t leaves = 0, flat_triangles = 0, prototype_bytes = 0, reused = 0;
  double pack_seconds = 0, total_seconds = 0;
};

// One frame's column of the summary's table, and its times.
std::string time_line(const char* name, const FrameResult& f, const BenchRow& r,
                      double prepare_seconds) {
  return std::string("| ") + name + " | " + format("%.2f", prepare_seconds) + " | " +
         format("%.2f", f.plan_seconds) + " | " + format("%.2f", f.simplify_seconds - f.plan_seconds) +
         " | " + format("%.2f", f.render_stats.build_seconds) + " | " +
         format("%.2f", f.render_stats.trace_seconds) + " | " + format("%.2f", r.frame_seconds()) +
         " |\n";
}

std::string forest_summary(const ForestSize& size, const SceneDescription& scene,
                           const std::vector<PreparedObject>& objects, const ForestScale& scale,
                           const Measured& simple, const Measured* full,
                           const std::vector<BenchRow>& rows) {
  const FrameResult& f = simple.frame;
  const InstanceTally t = tally_instances(f, objects, scene);
  const BenchRow& s = *find_row(rows, "forest", "simplified", 0);
  const BenchRow* r = find_row(rows, "forest", "full", 0);
  const auto mb = [](double bytes) { return format("%.0f", bytes / (1024.0 * 1024.0)); };
  std::ostringstream text;
  text << "### Forest: " << size.instances << " instances of " << size.prototypes
       << " prototypes of " << size.leaves << " leaves (" << scale.leaves
       << " leaves in the scene) over the horizon view\n\n"
       << "Each prototype a sagebrush of its own seed and shape, packed into its own element file ("
       << format("%.2f", scale.prototype_bytes / 1e9) << " GB in all) in "
       << format("%.0f", scale.pack_seconds) << " s (" << scale.reused << " reused from the "
       << "cache). The instances spread with uniform area density over the view's ground wedge "
       << "from " << format("%g", kHorizonNear) << " to " << format("%g", kHorizonFar)
       << " units, each a prototype turned about y and scaled by 0.75 to 1.25; every instance "
       << "planned by its own size on screen, those on one level of one prototype sharing one "
       << "simplified copy (instance_levels " << scene.simplification.instance_levels
       << " per halving of lambda), an instance between two levels drawn with both. Whole run "
       << "(pack, prepare, frames) " << format("%.1f", scale.total_seconds) << " s.\n\n"
       << "| | instanced, simplified | instanced, unsimplified | flattened, unsimplified |\n"
       << "|---|---|---|---|\n"
       << "| leaves | " << f.instance_copy_elements << " in " << f.instance_copies
       << " shared copies; " << t.shown_leaves << " drawn through the instances | "
       << (full ? std::to_string(full->frame.instance_copy_elements) + " in " +
                      std::to_string(full->frame.instance_copies) + " copies; " +
                      std::to_string(r->elements_rendered) + " drawn"
                : std::string("not rendered"))
       << " | " << scale.leaves << " |\n"
       << "| triangles traced | " << f.triangles << " | "
       << (full ? std::to_string(full->frame.triangles) : std::string("-")) << " | "
       << scale.flat_triangles << " |\n"
       << "| scene memory (MB) | " << mb(double(f.scene_bytes)) << " | "
       << (full ? mb(double(full->frame.scene_bytes)) : std::string("-")) << " | "
       << mb(double(scale.flat_triangles) * kBytesPerTriangle) << " (by the pipeline's "
       << kBytesPerTriangle << " B per triangle; the simplified instances flattened: "
       << mb(double(t.shown_triangles) * kBytesPerTriangle) << ") |\n"
       << "| peak RSS (MB) | " << mb(double(s.peak_rss_bytes)) << " | "
       << (r ? mb(double(r->peak_rss_bytes)) : std::string("-")) << " | |\n";
  if (r) {
    text << "| against the unsimplified frame | RMSE " << format("%.4f", s.rmse)
         << " over the instances' pixels, SSIM " << format("%.4f", s.ssim_image)
         << " over the image | | |\n";
  }
  text << "\n| frame | prepare (s) | plan (s) | simplify (s) | build (s) | trace (s) | frame (s) |\n"
       << "|---|---|---|---|---|---|---|\n"
       << time_line("instanced, simplified", f, s, s.prepare_seconds);
  if (r) text << time_line("instanced, unsimplified", full->frame, *r, r->prepare_seconds);
  text << "\nInstances traced " << f.instances << " (skipped: " << t.skipped << "), " << t.blended
       << " blended between two levels; distinct copies " << f.instance_copies << ", one per "
       << "(prototype, level) pair the instances use (" << t.level_slots << "), of the "
       << t.level_span << " levels the " << t.prototypes << " prototypes' instances span. "
       << "Read from the element files: " << mb(double(simple.load_bytes)) << " MB.\n\n";
  return text.str();
}

}  // namespace

void forest(Runner& run, const BenchOptions& options) {
  const ForestSize size = forest_size(options);
  const auto suite_start = Clock::now();
  std::vector<PackedPlant> prototypes;
  for (size_t i = 0; i < size.prototypes; ++i) prototypes.push_back(forest_prototype(i, size.leaves));
  PlantCache cache(options.cache_dir);
  size_t reused = 0;
  const double pack_seconds =
      pack_plants(run, prototypes, cache, options.cache_dir, "forest prototype", reused);

  SceneDescription scene = forest_scene(prototypes, size.instances);
  const size_t first_prototype = scene.objects.size() - size.prototypes;

  run.note("preparing " + std::to_string(size.prototypes) + " prototypes and the terrain");
  Timed prepared = prepare_timed(scene);
  std::vector<PreparedObject>& objects = prepared.objects;

  // The scene as placed, and what it would take flattened: every instance its prototype's whole
  // geometry, the pipeline's bytes per triangle (geometry and BVH).
  ForestScale scale;
  for (const InstanceDescription& instance : scene.instances) {
    const PreparedObject& o = objects[instance.object];
    scale.leaves += o.element_file->element_count();
    scale.flat_triangles += o.element_file->triangle_count();
  }
  size_t instanced_triangles = 0;
  for (size_t i = 0; i < objects.size(); ++i) {
    const size_t triangles =
        i < first_prototype ? objects[i].mesh.face_count() : objects[i].element_file->triangle_count();
    instanced_triangles += triangles;
    if (i < first_prototype) scale.flat_triangles += triangles;
    if (i >= first_prototype) scale.prototype_bytes += objects[i].element_file->counters().file_bytes;
  }
  std::set<uint32_t> instance_ids;
  for (size_t k = 0; k < size.instances; ++k) {
    instance_ids.insert(static_cast<uint32_t>(objects.size() + k));
  }

  // Unsimplified through the instances (one whole copy per prototype) when that fits in 60 % of
  // the machine's memory by the pipeline's estimate, as the reference of the simplified frame.
  std::optional<Measured> full;
  if (double(instanced_triangles) * kBytesPerTriangle < 0.6 * double(physical_memory_bytes())) {
    reopen_element_files(objects);
    full = measure(objects, scene, false, nullptr);
    full->load_bytes = element_bytes_touched(objects);
    BenchRow& r = run.add("forest", "full", 0, 0, scene, *full, nullptr, instance_ids,
                          prepared.seconds);
    r.plan_seconds = full->frame.plan_seconds;
  }
  reopen_element_files(objects);
  Measured simple = measure(objects, scene, true, nullptr);
  simple.load_bytes = element_bytes_touched(objects);
  BenchRow& row = run.add("forest", "simplified", 0, 0, scene, simple,
                          full ? &full->frame : nullptr, instance_ids, prepared.seconds);
  row.plan_seconds = simple.frame.plan_seconds;
  scale.total_seconds = seconds_since(suite_start);
  scale.pack_seconds = pack_seconds;
  scale.reused = reused;

  run.summary() << forest_summary(size, scene, objects, scale, simple,
                                  full ? &*full : nullptr, run.rows());
  const std::string path = run.output(run.suite() + ".png");
  if (!path.empty()) {
    render::Image image = half(simple.frame.image);
    draw_text(image, 6, 16, "forest, simplified", 13, {1.f, 1.f, 1.f});
    render::write_image(path, image);
  }
  // The scene as a file, for `thicket render` and `thicket slurm`, and the frame it gives, every
  // channel: only with a kept cache folder, since the scene names its element files.
  if (!options.cache_dir.empty()) {
    const std::string scene_path = run.output(run.suite() + "-scene.json");
    if (!scene_path.empty()) {
      files::write_file_atomically(scene_path, resolved_json(scene).dump() + "\n");
      render::write_image(run.output(run.suite() + ".exr"), simple.frame.image);
    }
  }
}

}  // namespace thicket::bench
