// The suites' sizes (the receding suite and `quick`, its CI-sized copy) and the scenes and
// cameras they share: the demo's viewing path, the camera at a given b, the blurred cameras.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "bench/demo.h"
#include "bench/runner.h"
#include "bench/suites/suite.h"
#include "hybrid/frame/frame_plan.h"

namespace thicket::bench {
using namespace hybrid;

SuiteConfig receding_config() {
  SuiteConfig c;  // the demo plant: 320,000 leaves, the paper's Figure 2 and 11 plant
  c.receding_b = {1.0, 0.7, 0.5, 0.3, 0.2, 0.1, 0.07, 0.05, 0.03, 0.02, 0.01};
  c.tradeoff_b = {0.3, 0.1, 0.03};
  c.h_values = {0.5, 0.35, 0.2, 0.1};
  c.h_blur_values = {0.5, 0.35, 0.2, 0.1};
  return c;
}

// Small enough for CI (seconds): 6,000 leaves twice the demo's size, so the crown stays closed
// and b = 1 falls at ~75 px (B0 = extent / leaf size); images of 128 x 96 pixels.
SuiteConfig quick_config() {
  SuiteConfig c;
  c.plant.leaves = 6000;
  c.plant.leaf_length = 0.04f;
  c.plant.leaf_width = 0.016f;
  c.plant.leaves_per_twig = 32;
  c.width = 128;
  c.height = 96;
  c.receding_b = {1.0, 0.3, 0.1, 0.03};
  c.figure2_b = 0.4;
  c.figure2_zoom = 3;
  c.tradeoff_b = {0.3, 0.1};
  c.h_values = {0.5, 0.2};
  c.h_blur_values = {0.5, 0.2};
  c.dolly_frames = 24;
  c.dolly_b0 = 0.6;
  c.dolly_b1 = 0.3;
  c.dolly_width = 128;
  c.dolly_height = 96;
  c.repeats = 1;  // CI checks images, never times
  return c;
}

// The demo's viewing direction (demo_scene): from a little above, toward the plant's middle.
void place_camera(SceneDescription& s, double distance, const std::array<float, 3>& look_at) {
  const float d = static_cast<float>(distance);
  s.camera.look_at = look_at;
  s.camera.eye = {look_at[0] + 0.3f * d, look_at[1] + 0.25f * d, look_at[2] + 0.92f * d};
}

SceneDescription plant_scene(const SuiteConfig& c) {
  SceneDescription s = demo_scene(10.0);
  s.source = "<bench>";
  s.objects.resize(1);  // the plant alone against the sky, as in the paper's Figure 11
  s.objects[0].source = c.plant;
  s.camera.width = c.width;
  s.camera.height = c.height;
  s.render.samples_per_axis = c.samples_per_axis;
  s.render.progress = false;  // the bench draws its own progress
  // The paper's corrections alone, as its figures and ablations (subset, area, area + contrast)
  // were made: the escape weights and the silhouette factor, on by default in scenes, are what
  // the fidelity suite measures.
  s.simplification.visibility_correction = false;
  s.simplification.coverage = false;
  return s;
}

// b of the scene's first object, as the frame plans it.
double b_at(const std::vector<PreparedObject>& objects, const SceneDescription& s) {
  return plan_frame(objects, s, true).objects.at(0).aggregate->b;
}

// The camera distance along the demo's path at which the object's b (Eq 2) is `target`. b is
// about proportional to 1/distance once the object is a few sizes away, so d *= b / target
// converges in a few steps; the loop stops at 1e-6 relative.
double distance_for_b(const std::vector<PreparedObject>& objects, SceneDescription s,
                      double target, const std::array<float, 3>& look_at) {
  double d = 10.0;
  for (int step = 0; step < 60; ++step) {
    place_camera(s, d, look_at);
    const double b = b_at(objects, s);
    if (std::abs(b / target - 1.0) < 1e-6) break;
    d *= std::clamp(b / target, 0.25, 4.0);
  }
  return d;
}

std::vector<BlurCamera> blur_cameras() {
  return {{"motion blur", "tradeoff motion blur", "tradeoff-motion-blur"},
          {"defocus", "tradeoff defocus", "tradeoff-defocus"}};
}

double largest_extent(const PreparedObject& o) {
  double extent = 0;
  for (int axis = 0; axis < 3; ++axis) {
    extent = std::max(extent, double(o.statistics.bounds_max[axis]) - o.statistics.bounds_min[axis]);
  }
  return extent;
}

void blur_lens(SceneDescription& s, const std::string& camera, double extent, double distance,
               double amount) {
  s.lens = LensDescription{};
  if (camera == "motion blur") {
    // `amount` of the plant's extent over the shutter, across the view: place_camera looks
    // along -(0.3, 0.25, 0.92), and (0.95, 0, -0.31) is horizontal and perpendicular to it.
    const float v = static_cast<float>(amount * extent);
    s.lens.shutter_close = 1.f;
    s.lens.velocity = {0.95f * v, 0.f, -0.31f * v};
  } else {
    // Focused at 0.6 of the distance: the circle of confusion at the plant, as a fraction of
    // its size, is 2 R (1 - 0.6) / (0.6 extent) = 1.33 R / extent; R = 0.75 amount extent.
    s.lens.lens_radius = static_cast<float>(0.75 * amount * extent);
    s.lens.focus_distance = 0.6f * static_cast<float>(distance);
  }
}

std::string h_blur_setting(double h_blur) { return "h_blur=" + format("%g", h_blur); }

std::string h_setting(const char* mode, double h) { return std::string(mode) + " h=" + format("%g", h); }

}  // namespace thicket::bench
