// Hair: a furball grown in patches, sharp, with motion blur, defocus and its own spin, at two
// sizes: one lambda for the whole creature against a lambda per patch (section 3.1).

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "bench/demo.h"
#include "bench/plot.h"
#include "bench/runner.h"
#include "bench/suites/suite.h"

namespace thicket::bench {
using namespace hybrid;

namespace {

// One frame of the hair suite: its camera, b and distance.
struct Result {
  std::string camera;
  double b = 0, distance = 0;
};

// The hair suite's table (every row of every frame) and its time-against-error plot.
void hair_summary(Runner& run, const SceneDescription& scene, const PreparedObject& furball,
                  size_t hairs, const std::vector<Result>& results) {
  // The rows of each frame, found after all were added (the row vector grows).
  const std::vector<BenchRow>& rows = run.rows();
  std::ostringstream& out = run.summary();
  out << "### Hair: " << hairs << " hairs (two Bezier segments each) on a furball, "
      << furball.patch_count() << " patches\n\n"
      << scene.camera.width << " x " << scene.camera.height << " pixels, "
      << scene.render.samples_per_axis * scene.render.samples_per_axis
      << " samples per pixel. *one lambda* plans the whole creature at one lambda; *per patch* "
         "gives every patch its own lambda from its own size and blur (section 3.1), blended across "
         "patch borders; *per patch, steps* without the blend. Time is "
         "simplify + build + trace; error over the creature's pixels against the unsimplified "
         "frame with the same camera; *other seed* is the unsimplified creature sampled with "
         "another seed, the renderer's own noise.\n\n"
      << "| camera | b | setting | lambda | hairs rendered | frame (s) | time % | scene (MB) | "
         "memory % | RMSE | SSIM |\n"
      << "|---|---|---|---|---|---|---|---|---|---|---|\n";
  PlotSeries front{"per patch (default h_blur)", kBlue, {}, {}, false, true, {}};
  PlotSeries single{"one lambda", kOrange, {}, {}, false, true, {}};
  PlotSeries sweep{"per patch, h_blur swept", kGreen, {}, {}, false, true, {}};
  for (size_t i = 0; i < results.size(); ++i) {
    const int f = static_cast<int>(i);
    const BenchRow* full = nullptr;
    for (const BenchRow& r : rows) {
      if (r.frame == f && r.setting == "full") full = &r;
    }
    for (const BenchRow& r : rows) {
      if (r.frame != f) continue;
      const double tp = 100.0 * r.frame_seconds() / full->frame_seconds();
      const double mp = 100.0 * double(r.scene_bytes) / double(full->scene_bytes);
      char line[512];
      std::snprintf(line, sizeof line,
                    "| %s | %.2g | %s | %.3f | %zu | %.2f | %.0f | %.1f | %.0f | %s | %s |\n",
                    results[i].camera.c_str(), results[i].b, r.setting.c_str(), r.lambda,
                    r.elements_rendered, r.frame_seconds(), tp, megabytes(r.scene_bytes), mp,
                    r.setting == "full" ? "-" : format("%.4f", r.rmse).c_str(),
                    r.setting == "full" ? "-" : format("%.3f", r.ssim).c_str());
      out << line;
      if (r.setting == "per patch") front.x.push_back(tp), front.y.push_back(r.rmse);
      if (r.setting == "one lambda") single.x.push_back(tp), single.y.push_back(r.rmse);
      if (r.setting.rfind("h_blur", 0) == 0) sweep.x.push_back(tp), sweep.y.push_back(r.rmse);
    }
  }
  out << "\n";
  const std::string path = run.output(run.suite() + "-hair-tradeoff.png");
  if (!path.empty()) {
    Plot plot;
    plot.title = "Hair: time against error";
    plot.x_label = "frame time, % of unsimplified";
    plot.y_label = "RMSE over the creature";
    plot.series = {front, single, sweep};
    write_plot(path, plot);
  }
}

}  // namespace

void hair(Runner& run) {
  SceneDescription scene = demo_scene(10.0);
  scene.source = "<bench hair>";
  scene.render.progress = false;
  scene.camera.width = 320;
  scene.camera.height = 240;
  scene.render.samples_per_axis = 4;  // 16 samples per pixel: k_max of Eq 23, and the blur's
  ObjectDescription furball;
  furball.name = "furball";
  FurballSettings fur;  // 200,000 hairs of two Bezier segments, 96 patches
  furball.source = fur;
  scene.objects = {furball};
  run.note("preparing a furball of " + std::to_string(fur.hairs) + " hairs");
  Timed prepared = prepare_timed(scene);
  std::vector<PreparedObject>& objects = prepared.objects;
  const std::set<uint32_t> ids{objects[0].id};

  // Each camera: sharp, moving sideways during the shutter (motion blur), focused in front of
  // the creature (defocus), and still while the creature spins (object motion); at two
  // distances.
  struct Camera {
    std::string name;
    LensDescription lens;
  };
  std::vector<Camera> cameras(4);
  cameras[0].name = "sharp";
  cameras[1].name = "motion blur";
  cameras[1].lens.shutter_close = 1.f;
  cameras[2].name = "defocus";
  cameras[2].lens.lens_radius = 0.04f;
  // The creature itself turning about the vertical axis during the shutter (object motion):
  // its head and tail move fastest and its middle least, so lambda must vary within it (the
  // paper's rats, section 3.1).
  cameras[3].name = "spinning";
  cameras[3].lens.shutter_close = 1.f;
  constexpr float kSpinDegrees = 8.f;  // per frame: the head moves ~15 element sizes
  const std::vector<double> b_values = {0.4, 0.15};
  // A warm-up frame, not recorded (start-up costs).
  place_camera(scene, distance_for_b(objects, scene, b_values.front()));
  render_frame(objects, scene, false);

  std::vector<Result> results;
  const std::vector<double> h_blur_values = {0.5, 0.35, 0.2, 0.1};
  int frame = 0;
  for (double b : b_values) {
    const double d = distance_for_b(objects, scene, b);
    for (const Camera& camera : cameras) {
      SceneDescription s = scene;
      place_camera(s, d);
      s.lens = camera.lens;
      if (camera.name == "motion blur") {
        // Sideways across the view by 3 % of the distance over the shutter: the creature
        // smears over about a tenth of its own width.
        s.lens.velocity = {0.03f * static_cast<float>(d), 0.f, -0.01f * static_cast<float>(d)};
      }
      if (camera.name == "defocus") s.lens.focus_distance = 0.6f * static_cast<float>(d);
      if (camera.name == "spinning") {
        s.objects[0].motion.spin = {0.f, kSpinDegrees, 0.f};
        objects[0].motion =
            s.objects[0].motion.end_transform(render::kIdentityTransform, s.objects[0].position);
      }
      Result r;
      r.camera = camera.name;
      r.b = b, r.distance = d;
      const Measured full = measure(objects, s, false, nullptr, 2);
      run.add("hair", "full", frame, d, s, full, &full.frame, ids, prepared.seconds);
      // The renderer's own noise: the unsimplified creature with another sampling seed.
      SceneDescription other = s;
      other.render.seed = s.render.seed + 98;
      const Measured noise = measure(objects, other, false, nullptr, 1);
      run.add("hair", "other seed", frame, d, other, noise, &full.frame, ids, prepared.seconds);
      SceneDescription whole = s;
      whole.simplification.patches = false;
      const Measured one = measure(objects, whole, true, nullptr, 2);
      run.add("hair", "one lambda", frame, d, whole, one, &full.frame, ids, prepared.seconds);
      const Measured per_patch = measure(objects, s, true, nullptr, 2);
      run.add("hair", "per patch", frame, d, s, per_patch, &full.frame, ids, prepared.seconds);
      // Each patch's lambda up to its border, not blended across it (stochastic/patches.h).
      SceneDescription steps = s;
      steps.simplification.patch_blend = false;
      const Measured stepped = measure(objects, steps, true, nullptr, 1);
      run.add("hair", "per patch, steps", frame, d, steps, stepped, &full.frame, ids,
              prepared.seconds);
      if (s.lens.blurs() || s.motion_blurs()) {
        for (double h_blur : h_blur_values) {
          SceneDescription swept = s;
          swept.simplification.h_blur = h_blur;
          const Measured m = measure(objects, swept, true, nullptr, 1);
          run.add("hair", "h_blur=" + format("%.2g", h_blur), frame, d, swept, m, &full.frame, ids,
                  prepared.seconds);
        }
      }
      objects[0].motion.reset();  // the next camera sees it still
      results.push_back(r);
      ++frame;
    }
  }
  hair_summary(run, scene, objects[0], fur.hairs, results);
}

}  // namespace thicket::bench
