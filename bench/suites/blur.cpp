// Blurred cameras: the best h_blur against the amount of blur (`thicket bench blur`) and time
// against error with motion blur and defocus (the receding suite).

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

namespace thicket::bench {
using namespace hybrid;

// How the best h_blur moves with the amount of blur (`thicket bench blur`): the receding plant at
// b = 0.1 through both blurred cameras at 3 %, 10 % and 30 % of its size on screen (about 4, 15
// and 44 leaf sizes), h_blur swept and size only, each against the unsimplified frame with the
// same camera and beside that frame with another seed (the noise). For each amount the table
// names the largest h_blur (the fewest leaves) whose plant RMSE is within 1.1x the noise: if
// lambda_blur's form were right for every amount, that h_blur would not move.
void blur_amounts(Runner& run) {
  const SuiteConfig c = receding_config();
  SceneDescription scene = plant_scene(c);
  Timed prepared = prepare_timed(scene);
  std::vector<PreparedObject>& objects = prepared.objects;
  const std::set<uint32_t> plant{objects[0].id};
  const double extent = largest_extent(objects[0]);
  const double leaves_across = extent / objects[0].statistics.element_size;  // B0
  constexpr double kB = 0.1;
  const std::vector<double> amounts = {0.03, 0.1, 0.3};
  const std::vector<double> h_blurs = {0.5, 0.35, 0.2, 0.1};
  std::ostringstream& out = run.summary();
  for (const BlurCamera& camera : blur_cameras()) {
    const std::string scene_name = "blur amount " + camera.name;
    for (size_t i = 0; i < amounts.size(); ++i) {
      const int frame = static_cast<int>(i);
      SceneDescription s = scene;
      const double d = distance_for_b(objects, s, kB);
      place_camera(s, d);
      blur_lens(s, camera.name, extent, d, amounts[i]);
      if (i == 0) measure(objects, s, false, nullptr);  // warm-up, not recorded
      const Measured full = measure(objects, s, false, nullptr, 1);
      run.add(scene_name, "full", frame, d, s, full, &full.frame, plant, prepared.seconds);
      SceneDescription other = s;
      other.render.seed = s.render.seed + 98;
      const Measured noise = measure(objects, other, false, nullptr, 1);
      run.add(scene_name, "other seed", frame, d, other, noise, &full.frame, plant,
              prepared.seconds);
      for (double hb : h_blurs) {
        SceneDescription v = s;
        v.simplification.h_blur = hb;
        const Measured m = measure(objects, v, true, nullptr, 1);
        run.add(scene_name, h_blur_setting(hb), frame, d, v, m, &full.frame, plant,
                prepared.seconds);
      }
      SceneDescription v = s;
      v.simplification.h_blur = kSizeOnlyHBlur;
      const Measured m = measure(objects, v, true, nullptr, 1);
      run.add(scene_name, "size only", frame, d, v, m, &full.frame, plant, prepared.seconds);
    }
    out << "### The best h_blur against the amount of blur: " << camera.name << "\n\n"
        << "The receding plant (" << c.plant.leaves << " leaves) at b = " << kB
        << ", blurred by a fraction of its size on screen (in leaf sizes: that fraction of B0 = "
        << format("%.0f", leaves_across)
        << "). Each cell: leaves rendered / plant RMSE against the unsimplified frame with the "
           "same camera. *best*: the largest h_blur within 1.1x the noise.\n\n"
        << "| blur (of the plant) | leaf sizes | noise RMSE |";
    for (double hb : h_blurs) out << " " << h_blur_setting(hb) << " |";
    out << " size only | best |\n|---|---|---|";
    for (size_t k = 0; k <= h_blurs.size(); ++k) out << "---|";
    out << "---|\n";
    for (size_t i = 0; i < amounts.size(); ++i) {
      const int frame = static_cast<int>(i);
      const BenchRow* noise = find_row(run.rows(), scene_name, "other seed", frame);
      out << "| " << format("%g", amounts[i]) << " | " << format("%.0f", amounts[i] * leaves_across)
          << " | " << format("%.4f", noise->rmse) << " |";
      std::string best = "none";
      for (double hb : h_blurs) {
        const BenchRow* r = find_row(run.rows(), scene_name, h_blur_setting(hb), frame);
        out << " " << r->elements_rendered << " / " << format("%.4f", r->rmse) << " |";
        if (best == "none" && r->rmse <= 1.1 * noise->rmse) best = format("%g", hb);
      }
      const BenchRow* size = find_row(run.rows(), scene_name, "size only", frame);
      out << " " << size->elements_rendered << " / " << format("%.4f", size->rmse) << " | " << best
          << " |\n";
    }
    out << "\n";
  }
}

void tradeoff_blur(Runner& run, const SuiteConfig& c) {
  if (c.h_blur_values.empty()) return;
  SceneDescription scene = plant_scene(c);
  Timed prepared = prepare_timed(scene);
  std::vector<PreparedObject>& objects = prepared.objects;
  Packs packs(run.suite() + "-tradeoff-blur");
  packs.add(objects[0]);
  const std::set<uint32_t> plant{objects[0].id};
  const double extent = largest_extent(objects[0]);
  const double default_h = SimplificationSettings{}.h, default_h_blur = SimplificationSettings{}.h_blur;
  // h swept at the default h_blur (its names as in the sharp sweep), h_blur swept at the
  // default h (the default itself rendered once, as "area+contrast h=0.5"), and size only.
  struct Setting {
    std::string name;
    double h, h_blur;
  };
  std::vector<Setting> settings;
  for (double h : c.h_values) settings.push_back({h_setting("area+contrast", h), h, default_h_blur});
  for (double hb : c.h_blur_values) {
    if (hb != default_h_blur) settings.push_back({h_blur_setting(hb), default_h, hb});
  }
  settings.push_back({"size only", default_h, kSizeOnlyHBlur});
  const std::string default_setting = h_setting("area+contrast", default_h);

  for (const BlurCamera& camera : blur_cameras()) {
    for (size_t i = 0; i < c.tradeoff_b.size(); ++i) {
      const int frame = static_cast<int>(i);
      // The same distances as the sharp sweep: b is the plant's size on screen, blur or not.
      SceneDescription s = scene;
      const double d = distance_for_b(objects, s, c.tradeoff_b[i]);
      place_camera(s, d);
      blur_lens(s, camera.name, extent, d);
      if (i == 0) measure(objects, s, false, &packs);  // warm-up, not recorded
      const Measured full = measure(objects, s, false, &packs, c.repeats);
      run.add(camera.scene, "full", frame, d, s, full, &full.frame, plant, prepared.seconds);
      SceneDescription other = s;
      other.render.seed = s.render.seed + 98;
      const Measured noise = measure(objects, other, false, &packs, 1);
      run.add(camera.scene, "other seed", frame, d, other, noise, &full.frame, plant,
              prepared.seconds);
      for (const Setting& setting : settings) {
        SceneDescription v = s;
        v.simplification.h = setting.h;
        v.simplification.h_blur = setting.h_blur;
        const Measured m = measure(objects, v, true, &packs, c.repeats);
        run.add(camera.scene, setting.name, frame, d, v, m, &full.frame, plant, prepared.seconds);
      }
    }
  }

  std::vector<std::string> names;
  for (const Setting& setting : settings) names.push_back(setting.name);
  std::ostringstream& out = run.summary();
  for (const BlurCamera& camera : blur_cameras()) {
    out << "### Time against error with " << camera.name << ": the receding plant\n\n"
        << (camera.name == "motion blur"
                ? "The camera moves sideways by a tenth of the plant's extent over the shutter"
                : "A thin lens of radius 0.075 x the plant's extent, focused at 0.6 of the "
                  "distance")
        << " (blur about 0.1 of the plant's size on screen), at b = ";
    for (size_t i = 0; i < c.tradeoff_b.size(); ++i) out << (i ? ", " : "") << c.tradeoff_b[i];
    out << ". Per frame (lambda and leaves rendered; error against the unsimplified frame with "
           "the same camera):\n\n"
        << "| b | setting | lambda | leaves | frame (s) | scene (MB) | plant RMSE |\n"
        << "|---|---|---|---|---|---|---|\n";
    std::vector<std::string> all{"full", "other seed"};
    all.insert(all.end(), names.begin(), names.end());
    for (size_t i = 0; i < c.tradeoff_b.size(); ++i) {
      for (const std::string& name : all) {
        const BenchRow* r = find_row(run.rows(), camera.scene, name, int(i));
        char line[320];
        std::snprintf(line, sizeof line, "| %.3g | %s%s | %.4g | %zu | %.3f | %.1f | %s |\n",
                      c.tradeoff_b[i], name.c_str(), name == default_setting ? " (default)" : "",
                      r->lambda, r->elements_rendered, r->frame_seconds(),
                      megabytes(r->scene_bytes),
                      name == "full" ? "-" : format("%.4f", r->rmse).c_str());
        out << line;
      }
    }
    out << "\nOver those frames (frame time and scene memory summed as % of the unsimplified "
           "frames, plant RMSE averaged); *area+contrast h=...* at h_blur = "
        << format("%g", default_h_blur) << ", *h_blur=...* and *size only* at h = "
        << format("%g", default_h) << "; the default is h = " << format("%g", default_h)
        << ", h_blur = " << format("%g", default_h_blur) << ":\n\n";
    tradeoff_summary(
        run, "Receding plant, " + camera.name + ": time against error", camera.scene, names,
        default_setting, [](const BenchRow& r) { return r.rmse; }, "plant RMSE", camera.plot,
        [](const std::string& s) {
          return s.rfind("h_blur", 0) == 0 ? kGreen : s == "size only" ? kOrange : kBlue;
        },
        [&](const std::string& s) {
          const std::string h_line = "h swept (h_blur " + format("%g", default_h_blur) + ")";
          const std::string h_blur_line = "h_blur swept (h " + format("%g", default_h) + ")";
          if (s.rfind("h_blur", 0) == 0) return std::vector<std::string>{h_blur_line};
          if (s == "size only") return std::vector<std::string>{"size only (lambda_blur ~ 1)"};
          if (s == default_setting) return std::vector<std::string>{h_line, h_blur_line};
          return std::vector<std::string>{h_line};
        },
        "other seed");
  }
}

}  // namespace thicket::bench
