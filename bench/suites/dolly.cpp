// Smooth animation: a dolly along the receding path, with and without the transition band, the
// plant placed as an instance (its copies shared by level and blended between levels), and the
// camera held while lambda replays the dolly's (popping).

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "bench/plot.h"
#include "bench/runner.h"
#include "bench/suites/suite.h"
#include "render/compare.h"

namespace thicket::bench {
using namespace hybrid;

namespace {

// A popping pixel: its luminance (Rec. 709) jumps by more than `jump` between two frames.
size_t popping_pixels(const render::Image& a, const render::Image& b,
                      const std::vector<uint8_t>& mask, double jump) {
  size_t n = 0;
  for (size_t p = 0; p < mask.size(); ++p) {
    if (!mask[p]) continue;
    double y = 0;
    const double w[3] = {0.2126, 0.7152, 0.0722};
    for (int k = 0; k < 3; ++k) y += w[k] * (b.rgb[3 * p + k] - a.rgb[3 * p + k]);
    n += std::abs(y) > jump;
  }
  return n;
}

// One sequence of the dolly: its frames' differences from the previous frame.
struct Sequence {
  const char* scene;
  const char* setting;
  bool simplify, held;
  bool instanced = false;  // the plant placed as an instance of itself
  double transition;
  std::vector<double> difference;
  std::vector<size_t> popping;
  render::Image previous;
};

// The dolly's table (spikes, popping pixels per sequence) and its plot.
void dolly_summary(Runner& run, const SuiteConfig& c, const std::vector<Sequence>& sequences,
                   double pop_jump) {
  // A spike: a frame whose difference is more than 1.5 x the unsimplified sequence's at the same
  // step (moving camera; the unsimplified sequence changes smoothly, by the camera's motion
  // alone), or, with the camera held, more than 1.5 x the band's median difference.
  constexpr double kSpike = 1.5;
  std::ostringstream& out = run.summary();
  char head[1024];
  std::snprintf(head, sizeof head,
                "### Smooth animation: a dolly from b = %g to b = %g\n\n"
                "%d frames, %d x %d pixels; frame-to-frame RMSE over the plant's pixels. *dolly*: "
                "the camera moves along the receding path; *dolly held*: the camera held at the "
                "middle distance and lambda replaying the dolly's, so nothing but the changing "
                "detail level changes the image (the unsimplified plant would not change at all). "
                "*ratio*: a frame's difference over the unsimplified sequence's at the same step "
                "(moving) or over the median of the band-0.1 sequence (held); a *spike* is a "
                "ratio above %g. *popping pixels*: pixels whose luminance jumps by more than %.4f "
                "(10 %% of the plant's mean) in one frame.\n\n"
                "| sequence | mean difference | max difference | mean ratio | max ratio | spikes | "
                "popping pixels per frame (mean / max) |\n|---|---|---|---|---|---|---|\n",
                c.dolly_b0, c.dolly_b1, c.dolly_frames, c.dolly_width, c.dolly_height, kSpike,
                pop_jump);
  out << head;
  Plot plot;
  plot.title = "Dolly: frame-to-frame difference of the plant";
  plot.x_label = "frame";
  plot.y_label = "RMSE against the previous frame";
  plot.log_y = true;
  const std::array<float, 3> colours[] = {kBlack, kBlue, kRed, kGreen, kOrange};
  std::vector<double> held_band = sequences[3].difference;
  std::sort(held_band.begin(), held_band.end());
  const double held_median = held_band.empty() ? 1.0 : held_band[held_band.size() / 2];
  for (size_t k = 0; k < sequences.size(); ++k) {
    const Sequence& q = sequences[k];
    double mean = 0, max = 0, mean_ratio = 0, max_ratio = 0, pops = 0;
    size_t max_pops = 0;
    int spikes = 0;
    PlotSeries series{std::string(q.scene) + ": " + q.setting, colours[k], {}, {}, true, false, {}};
    for (size_t i = 0; i < q.difference.size(); ++i) {
      const double base = q.held ? held_median : sequences[0].difference[i];
      const double ratio = q.difference[i] / base;
      mean += q.difference[i], max = std::max(max, q.difference[i]);
      mean_ratio += ratio, max_ratio = std::max(max_ratio, ratio);
      spikes += ratio > kSpike;
      pops += double(q.popping[i]), max_pops = std::max(max_pops, q.popping[i]);
      series.x.push_back(double(i + 1));
      series.y.push_back(q.difference[i]);
    }
    const double n = std::max<double>(1.0, double(q.difference.size()));
    char line[256];
    std::snprintf(line, sizeof line, "| %s: %s | %.5f | %.5f | %.2f | %.2f | %d | %.1f / %zu |\n",
                  q.scene, q.setting, mean / n, max, mean_ratio / n, max_ratio, spikes, pops / n,
                  max_pops);
    out << line;
    plot.series.push_back(series);
  }
  out << "\n";
  const std::string path = run.output(run.suite() + "-dolly.png");
  if (!path.empty()) write_plot(path, plot);
}

}  // namespace

void dolly(Runner& run, const SuiteConfig& c) {
  SceneDescription scene = plant_scene(c);
  scene.camera.width = c.dolly_width;
  scene.camera.height = c.dolly_height;
  Timed prepared = prepare_timed(scene);
  std::vector<PreparedObject>& objects = prepared.objects;
  const std::set<uint32_t> plant{objects[0].id};
  const double d0 = distance_for_b(objects, scene, c.dolly_b0);
  const double d1 = distance_for_b(objects, scene, c.dolly_b1);
  const double d_held = std::sqrt(d0 * d1);
  // A pixel pops when its luminance jumps by more than 10 % of the unsimplified plant's mean
  // luminance in one frame: a change of that size in one place is what the eye catches as a
  // flicker in a still region (for a plant of mean luminance 0.06, about 8/255 in sRGB).
  double pop_jump = 0;
  std::vector<Sequence> sequences = {{"dolly", "full", false, false, false, 0.1, {}, {}, {}},
                                     {"dolly", "band 0.1", true, false, false, 0.1, {}, {}, {}},
                                     {"dolly", "band 0", true, false, false, 0.0, {}, {}, {}},
                                     {"dolly held", "band 0.1", true, true, false, 0.1, {}, {}, {}},
                                     {"dolly held", "band 0", true, true, false, 0.0, {}, {}, {}},
                                     {"dolly instanced", "band 0.1", true, false, true, 0.1, {}, {}, {}}};
  // The instance's own object id (instances are numbered after the scene's objects).
  const std::set<uint32_t> instance_plant{static_cast<uint32_t>(objects.size())};
  SceneDescription held = scene;
  place_camera(held, d_held);
  const Measured held_full = measure(objects, held, false, nullptr);
  run.add("dolly held", "full", 0, d_held, held, held_full, &held_full.frame, plant,
          prepared.seconds);
  {
    const auto mask = object_mask(held_full.frame.image, held_full.frame.image, plant);
    pop_jump = 0.1 * luma_stats(held_full.frame.image, mask).mean;
  }
  for (int f = 0; f < c.dolly_frames; ++f) {
    // Geometric steps: b (about 1/distance) falls by the same factor every frame.
    const double u = c.dolly_frames > 1 ? double(f) / (c.dolly_frames - 1) : 0.0;
    const double d = d0 * std::pow(d1 / d0, u);
    place_camera(scene, d);
    Measured full;
    double lambda = 1;  // the dolly's lambda at this frame, which the held camera replays
    for (Sequence& q : sequences) {
      SceneDescription s = q.held ? held : scene;
      if (q.instanced) s.instances = {InstanceDescription{}};  // object 0, the plant, in place
      s.simplification.transition = q.transition;
      if (q.held) s.simplification.lambda_override = lambda;
      Measured m = measure(objects, s, q.simplify, nullptr);
      if (!q.simplify) full = m;
      const FrameResult& reference = q.held ? held_full.frame : full.frame;
      const std::set<uint32_t>& ids = q.instanced ? instance_plant : plant;
      BenchRow& row = run.add(q.scene, q.setting, f, q.held ? d_held : d, s, m, &reference, ids,
                              prepared.seconds);
      if (!q.held && !q.instanced && q.simplify) lambda = row.lambda;
      if (f > 0) {
        auto mask = object_mask(q.previous, m.frame.image, ids);
        row.frame_difference = render::compare(q.previous, m.frame.image, &mask).rmse;
        row.popping_pixels = popping_pixels(q.previous, m.frame.image, mask, pop_jump);
        q.difference.push_back(row.frame_difference);
        q.popping.push_back(row.popping_pixels);
      }
      q.previous = std::move(m.frame.image);
    }
  }
  dolly_summary(run, c, sequences, pop_jump);
}

}  // namespace thicket::bench
