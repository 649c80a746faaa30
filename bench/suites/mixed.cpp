// Mixed: the demo scene (plant, rock, terrain) at the demo's distances, mesh decimation and
// stochastic simplification alone and together, sharp and through the blurred cameras.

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

// The mixed frames through the two blurred cameras of the receding sweep.
void mixed_blurred(Runner& run, std::vector<PreparedObject>& objects, const Packs& packs,
                   const std::vector<double>& distances,
                   const std::set<uint32_t>& simplified_objects, double prepare_seconds) {
  std::ostringstream& out = run.summary();
  // The same frames through the two blurred cameras of the receding sweep (blur_lens: about a
  // tenth of the plant's size on screen), both paths on: h_blur swept at the default h, and
  // size only. Error over the plant and the rock (blur changes the plant's plan alone).
  const double extent = largest_extent(objects[0]);
  const double default_h_blur = SimplificationSettings{}.h_blur;
  struct Blurred {
    std::string name;
    double h_blur;
  };
  std::vector<Blurred> blurred{{"both h=0.5", default_h_blur}};  // the default
  for (double hb : {0.5, 0.35, 0.1}) blurred.push_back({"both " + h_blur_setting(hb), hb});
  blurred.push_back({"both size only", kSizeOnlyHBlur});
  std::vector<std::string> names;
  for (const Blurred& b : blurred) names.push_back(b.name);
  for (const BlurCamera& camera : blur_cameras()) {
    const std::string scene_name = "mixed " + camera.name;
    for (size_t i = 0; i < distances.size(); ++i) {
      const int frame = static_cast<int>(i);
      SceneDescription s = demo_scene(distances[i]);
      s.render.progress = false;
      blur_lens(s, camera.name, extent, distances[i]);
      const Measured full = measure(objects, s, false, &packs, 2);
      run.add(scene_name, "full", frame, distances[i], s, full, &full.frame, simplified_objects,
              prepare_seconds);
      SceneDescription other = s;
      other.render.seed = s.render.seed + 98;
      const Measured noise = measure(objects, other, false, &packs, 1);
      run.add(scene_name, "other seed", frame, distances[i], other, noise, &full.frame,
              simplified_objects, prepare_seconds);
      for (const Blurred& b : blurred) {
        SceneDescription v = s;
        v.simplification.h_blur = b.h_blur;
        const Measured m = measure(objects, v, true, &packs, 2);
        run.add(scene_name, b.name, frame, distances[i], v, m, &full.frame, simplified_objects,
                prepare_seconds);
      }
    }
    out << "### Mixed with " << camera.name << "\n\n"
        << "The demo scene through the receding sweep's " << camera.name
        << " camera (blur about a tenth of the plant's size on screen); both paths, h = 0.5; "
           "*h_blur=...* swept, *size only* with lambda_blur ~ 1. Per frame (the plant's "
           "lambda; RMSE over the plant and the rock against the unsimplified frame with the "
           "same camera):\n\n"
        << "| distance | setting | plant lambda | triangles | frame (s) | scene (MB) | RMSE "
           "plant+rock | RMSE image |\n|---|---|---|---|---|---|---|---|\n";
    std::vector<std::string> all{"full", "other seed"};
    all.insert(all.end(), names.begin(), names.end());
    for (size_t i = 0; i < distances.size(); ++i) {
      for (const std::string& name : all) {
        const BenchRow* r = find_row(run.rows(), scene_name, name, int(i));
        char line[320];
        std::snprintf(line, sizeof line, "| %g | %s%s | %.4g | %zu | %.3f | %.1f | %s | %s |\n",
                      distances[i], name.c_str(), name == "both h=0.5" ? " (default)" : "",
                      r->lambda, r->faces_rendered, r->frame_seconds(), megabytes(r->scene_bytes),
                      name == "full" ? "-" : format("%.4f", r->rmse).c_str(),
                      name == "full" ? "-" : format("%.4f", r->rmse_image).c_str());
        out << line;
      }
    }
    out << "\nOver all distances (time and memory summed, plant+rock RMSE averaged):\n\n";
    tradeoff_summary(
        run, "Demo scene, " + camera.name + ": time against error", scene_name, names,
        "both h=0.5", [](const BenchRow& r) { return r.rmse; }, "RMSE plant+rock",
        "mixed-" + camera.plot.substr(camera.plot.find('-') + 1),
        [](const std::string& s) { return s == "both size only" ? kOrange : kGreen; },
        [](const std::string& s) {
          return std::vector<std::string>{s == "both size only" ? std::string("size only (lambda_blur ~ 1)")
                                                                : std::string("h_blur swept (h 0.5)")};
        },
        "other seed");
  }
}

}  // namespace

void mixed(Runner& run) {
  SceneDescription scene = demo_scene(demo_distances().front());
  scene.render.progress = false;
  run.note("preparing the demo scene");
  Timed prepared = prepare_timed(scene);
  std::vector<PreparedObject>& objects = prepared.objects;  // plant, rock, terrain
  Packs packs(run.suite() + "-mixed");
  for (const PreparedObject& o : objects) packs.add(o);
  const std::set<uint32_t> simplified_objects{objects[0].id, objects[1].id};
  const std::vector<double> h_values = {0.5, 0.35, 0.2, 0.1};
  std::vector<std::string> settings = {"mesh only", "stochastic only"};
  for (double h : h_values) settings.push_back(h_setting("both", h));
  std::vector<double> distances = demo_distances();
  for (size_t i = 0; i < distances.size(); ++i) {
    const int frame = static_cast<int>(i);
    scene = demo_scene(distances[i]);
    scene.render.progress = false;
    if (i == 0) measure(objects, scene, false, &packs);  // warm-up, not recorded
    const Measured full = measure(objects, scene, false, &packs, 2);
    run.add("mixed", "full", frame, distances[i], scene, full, &full.frame, simplified_objects,
            prepared.seconds);
    for (const std::string& setting : settings) {
      SceneDescription s = scene;
      const bool stochastic = setting != "mesh only", mesh = setting != "stochastic only";
      objects[0].simplify = stochastic;
      objects[1].simplify = objects[2].simplify = mesh;
      if (setting.rfind("both", 0) == 0) s.simplification.h = std::stod(setting.substr(7));
      const Measured m = measure(objects, s, true, &packs, 2);
      run.add("mixed", setting, frame, distances[i], s, m, &full.frame, simplified_objects,
              prepared.seconds);
      for (PreparedObject& o : objects) o.simplify = true;
    }
  }
  std::ostringstream& out = run.summary();
  out << "### Mixed: the demo scene\n\n"
      << "The demo's plant, rock and terrain at distances ";
  for (size_t i = 0; i < distances.size(); ++i) out << (i ? ", " : "") << distances[i];
  out << " (480 x 360, 16 samples per pixel). Per frame:\n\n"
      << "| distance | setting | triangles | frame (s) | time % | new LOD (s) | scene (MB) | "
         "memory % | RMSE image | SSIM image | RMSE plant+rock |\n"
      << "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (size_t i = 0; i < distances.size(); ++i) {
    const BenchRow* full = find_row(run.rows(), "mixed", "full", int(i));
    std::vector<std::string> all{"full"};
    all.insert(all.end(), settings.begin(), settings.end());
    for (const std::string& setting : all) {
      const BenchRow* r = find_row(run.rows(), "mixed", setting, int(i));
      char line[400];
      std::snprintf(line, sizeof line,
                    "| %g | %s | %zu | %.3f | %.1f | %.2f | %.1f | %.1f | %.4f | %.4f | %.4f |\n",
                    r->distance, setting.c_str(), r->faces_rendered, r->frame_seconds(),
                    100.0 * r->frame_seconds() / full->frame_seconds(), r->new_level_seconds,
                    megabytes(r->scene_bytes), 100.0 * double(r->scene_bytes) / double(full->scene_bytes),
                    r->rmse_image, r->ssim_image, r->rmse);
      out << line;
    }
  }
  out << "\nOver all distances (time and memory summed, image RMSE averaged):\n\n";
  tradeoff_summary(
      run, "Demo scene: time against image error", "mixed", settings, "both h=0.5",
      [](const BenchRow& r) { return r.rmse_image; }, "image RMSE", "mixed",
      [](const std::string& s) {
        return s == "mesh only" ? kOrange : s == "stochastic only" ? kGreen : kBlue;
      },
      [](const std::string& s) {
        return std::vector<std::string>{s.rfind("both", 0) == 0 ? std::string("both") : s};
      });
  mixed_blurred(run, objects, packs, distances, simplified_objects, prepared.seconds);
}

}  // namespace thicket::bench
