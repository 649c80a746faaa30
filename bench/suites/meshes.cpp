// Meshes: the image error of decimated levels against the full mesh across faces_per_pixel, with
// smooth shading and flat, against the renderer's own noise, on a sphere, a pebble and a rough
// rock; the measurement behind the default faces_per_pixel (bench/meshlod.md).

#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "bench/demo.h"
#include "bench/runner.h"
#include "bench/suites/suite.h"

namespace thicket::bench {
using namespace hybrid;

namespace {

// Budgets swept, and the camera's distances (the mesh 200 down to 25 pixels wide).
const std::vector<double> kFacesPerPixel{0.02, 0.05, 0.1, 0.2, 0.5, 1.0, 2.0, 4.0};
const std::vector<double> kDistances{3.0, 6.0, 12.0, 24.0};

// The demo's rock generator at three roughnesses (bumps of that fraction of the radius): a
// sphere (0), a pebble (0.05) and the demo's rock (0.25, bumps a few faces wide at full
// resolution: detail a decimated level cannot keep).
struct Subject {
  const char* name;
  float roughness;
};
const std::vector<Subject> kSubjects{{"sphere", 0.0f}, {"pebble", 0.05f}, {"rock", 0.25f}};

// The subject (about 200,000 faces) alone against the sky, in the demo's light and view.
SceneDescription subject_scene(const Subject& subject, bool smooth) {
  SceneDescription s = demo_scene(10.0);
  s.source = "<bench>";
  s.objects = {s.objects[1]};
  s.objects[0].name = subject.name;
  s.objects[0].get<RockSettings>()->roughness = subject.roughness;
  s.objects[0].position = {0.f, 0.f, 0.f};
  s.objects[0].smooth = smooth;
  s.render.progress = false;
  return s;
}

const char* shading(bool smooth) { return smooth ? "smooth" : "flat"; }
std::string budget(bool smooth, double fpp) { return format("%g", fpp) + " " + shading(smooth); }

// Full, other seed and every budget of one subject and shading at every distance.
void sweep(Runner& run, const Subject& subject, bool smooth) {
  SceneDescription scene = subject_scene(subject, smooth);
  run.note(std::string("preparing the ") + subject.name + " (" + shading(smooth) + ")");
  Timed prepared = prepare_timed(scene);
  std::vector<PreparedObject>& objects = prepared.objects;
  const std::set<uint32_t> ids{objects[0].id};
  const std::string s = shading(smooth);
  for (size_t i = 0; i < kDistances.size(); ++i) {
    const int frame = static_cast<int>(i);
    place_camera(scene, kDistances[i], {0.f, 0.f, 0.f});
    const Measured full = measure(objects, scene, false, nullptr);
    run.add(subject.name, s + " full", frame, kDistances[i], scene, full, &full.frame, ids,
            prepared.seconds);
    SceneDescription other = scene;
    other.render.seed = scene.render.seed + 98;
    run.add(subject.name, s + " other seed", frame, kDistances[i], other,
            measure(objects, other, false, nullptr), &full.frame, ids, prepared.seconds);
    for (double fpp : kFacesPerPixel) {
      SceneDescription v = scene;
      v.simplification.faces_per_pixel = fpp;
      run.add(subject.name, budget(smooth, fpp), frame, kDistances[i], v,
              measure(objects, v, true, nullptr), &full.frame, ids, prepared.seconds);
    }
  }
}

// The smallest budget whose error is within the noise at every distance ("none" if none is).
std::string smallest_within_noise(const std::vector<BenchRow>& rows, const Subject& subject,
                                  bool smooth) {
  for (double fpp : kFacesPerPixel) {
    bool within = true;
    for (size_t i = 0; i < kDistances.size(); ++i) {
      const BenchRow* r = find_row(rows, subject.name, budget(smooth, fpp), int(i));
      const BenchRow* noise =
          find_row(rows, subject.name, std::string(shading(smooth)) + " other seed", int(i));
      within = within && r->rmse <= noise->rmse;
    }
    if (within) return format("%g", fpp);
  }
  return "none of the budgets";
}

void subject_table(Runner& run, const Subject& subject) {
  const std::vector<BenchRow>& rows = run.rows();
  std::ostringstream& out = run.summary();
  out << "#### " << subject.name << " (roughness " << subject.roughness << ")\n\n"
      << "| distance | mesh (px) | faces_per_pixel | faces smooth | RMSE smooth | faces flat | "
         "RMSE flat |\n|---|---|---|---|---|---|---|\n";
  auto row = [&](const std::string& setting, int i, bool smooth) {
    return find_row(rows, subject.name, std::string(shading(smooth)) + " " + setting, i);
  };
  for (size_t d = 0; d < kDistances.size(); ++d) {
    const int i = static_cast<int>(d);
    const BenchRow* noise = row("other seed", i, true);
    // The mesh's width: the side of a square of its pixels.
    out << format("| %g", kDistances[d])
        << format(" | %.0f", std::sqrt(double(noise->object_pixels))) << " | noise (full mesh) | "
        << row("full", i, true)->faces_rendered << format(" | %.4f", noise->rmse) << " | "
        << row("full", i, false)->faces_rendered
        << format(" | %.4f |\n", row("other seed", i, false)->rmse);
    for (double fpp : kFacesPerPixel) {
      const BenchRow* sm = find_row(rows, subject.name, budget(true, fpp), i);
      const BenchRow* fl = find_row(rows, subject.name, budget(false, fpp), i);
      char line[200];
      std::snprintf(line, sizeof line, "| %g | | %g | %zu | %.4f | %zu | %.4f |\n", kDistances[d],
                    fpp, sm->faces_rendered, sm->rmse, fl->faces_rendered, fl->rmse);
      out << line;
    }
  }
  out << "\nSmallest faces_per_pixel within the noise at every distance: smooth "
      << smallest_within_noise(rows, subject, true) << ", flat "
      << smallest_within_noise(rows, subject, false) << ".\n\n";
}

}  // namespace

void meshes(Runner& run) {
  for (const Subject& subject : kSubjects) {
    sweep(run, subject, true);
    sweep(run, subject, false);
  }
  const SceneDescription s = subject_scene(kSubjects[0], true);
  run.summary() << "### Mesh budgets from the image\n\n"
                << "The demo's rock generator alone against the sky, " << s.camera.width << " x "
                << s.camera.height << " pixels, "
                << s.render.samples_per_axis * s.render.samples_per_axis
                << " samples per pixel, the demo's sun and sky, shadows; decimated to "
                   "`faces_per_pixel` times its projected box (rounded up to a power of two, "
                   "never below 64 faces), against the full mesh with the same shading and "
                   "sampling seed. RMSE: RGB, over the mesh's pixels; *noise*: the full mesh "
                   "with another sampling seed.\n\n";
  for (const Subject& subject : kSubjects) subject_table(run, subject);
}

}  // namespace thicket::bench
