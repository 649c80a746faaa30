// The receding plant (the paper's Figure 11): the plant alone against the sky from b = 1 to
// b = 0.01, unsimplified, simplified, with another sampling seed and removed.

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

void receding(Runner& run, const SuiteConfig& c) {
  SceneDescription scene = plant_scene(c);
  run.note("preparing a " + std::to_string(c.plant.leaves) + "-leaf plant");
  Timed prepared = prepare_timed(scene);
  std::vector<PreparedObject>& objects = prepared.objects;
  Packs packs(run.suite() + "-receding");
  packs.add(objects[0]);
  std::vector<PreparedObject> none;  // the plant removed: the floor of every frame
  const std::set<uint32_t> plant{objects[0].id};
  // A warm-up frame, not recorded: the first render of a process pays for page faults and
  // Embree's and TBB's start-up.
  place_camera(scene, distance_for_b(objects, scene, c.receding_b.front()));
  measure(objects, scene, false, &packs);

  for (size_t i = 0; i < c.receding_b.size(); ++i) {
    const int frame = static_cast<int>(i);
    const double d = distance_for_b(objects, scene, c.receding_b[i]);
    place_camera(scene, d);
    const Measured full = measure(objects, scene, false, &packs, c.repeats);
    run.add("receding", "full", frame, d, scene, full, &full.frame, plant, prepared.seconds);
    const Measured simplified = measure(objects, scene, true, &packs, c.repeats);
    run.add("receding", "simplified", frame, d, scene, simplified, &full.frame, plant,
            prepared.seconds);
    // The renderer's own noise: another sampling seed of the unsimplified plant. A simplified
    // plant is another random subset of its leaves, so this is the error to compare it with.
    SceneDescription other = scene;
    other.render.seed = scene.render.seed + 98;
    const Measured noise = measure(objects, other, false, &packs, c.repeats);
    run.add("receding", "other seed", frame, d, other, noise, &full.frame, plant,
            prepared.seconds);
    const Measured removed = measure(none, scene, false, nullptr, c.repeats);
    run.add("receding", "removed", frame, d, scene, removed, nullptr, plant, prepared.seconds);
  }

  // Table and plot: percentages of the unsimplified frame at the same b.
  const std::vector<BenchRow>& rows = run.rows();
  std::ostringstream& out = run.summary();
  out << "### Receding plant (Figure 11)\n\n"
      << c.plant.leaves << " leaves, " << c.width << " x " << c.height << " pixels, "
      << c.samples_per_axis * c.samples_per_axis
      << " samples per pixel, the plant alone against the sky. *time* is load + simplify + "
         "build + trace; *removed* is the same frame without the plant.\n\n"
      << "| b | distance | lambda | leaves | triangles | full (s) | simplified (s) | removed (s) "
         "| time % | floor % | build full / simplified (s) | full (MB) | simplified (MB) | "
         "memory % | RSS full / simplified (MB) | RMSE plant | noise RMSE | SSIM plant |\n"
      << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  PlotSeries time_s{"simplified: time", kRed, {}, {}, true, true, {}};
  PlotSeries memory_s{"simplified: memory", kBlue, {}, {}, true, true, {}};
  PlotSeries time_floor{"plant removed: time (floor)", kOrange, {}, {}, true, true, {}};
  for (size_t i = 0; i < c.receding_b.size(); ++i) {
    const int frame = static_cast<int>(i);
    const BenchRow* full = find_row(rows, "receding", "full", frame);
    const BenchRow* simple = find_row(rows, "receding", "simplified", frame);
    const BenchRow* noise = find_row(rows, "receding", "other seed", frame);
    const BenchRow* removed = find_row(rows, "receding", "removed", frame);
    const double tp = 100.0 * simple->frame_seconds() / full->frame_seconds();
    const double fp = 100.0 * removed->frame_seconds() / full->frame_seconds();
    const double mp = 100.0 * double(simple->scene_bytes) / double(full->scene_bytes);
    time_s.x.push_back(simple->b), time_s.y.push_back(tp);
    memory_s.x.push_back(simple->b), memory_s.y.push_back(mp);
    time_floor.x.push_back(simple->b), time_floor.y.push_back(fp);
    char line[640];
    std::snprintf(line, sizeof line,
                  "| %.3g | %.1f | %.3g | %zu | %zu | %.3f | %.3f | %.3f | %.1f | %.1f | "
                  "%.3f / %.3f | %.1f | %.2f | %.2f | %.0f / %.0f | %.4f | %.4f | %.3f |\n",
                  simple->b, simple->distance, simple->lambda, simple->elements_rendered,
                  simple->faces_rendered, full->frame_seconds(), simple->frame_seconds(),
                  removed->frame_seconds(), tp, fp, full->build_seconds, simple->build_seconds,
                  megabytes(full->scene_bytes), megabytes(simple->scene_bytes), mp,
                  megabytes(full->peak_rss_bytes), megabytes(simple->peak_rss_bytes),
                  simple->rmse, noise->rmse, simple->ssim);
    out << line;
  }
  const BenchRow* near_full = find_row(rows, "receding", "full", 0);
  const int last = static_cast<int>(c.receding_b.size()) - 1;
  const BenchRow* far_simple = find_row(rows, "receding", "simplified", last);
  const BenchRow* far_full = find_row(rows, "receding", "full", last);
  char line[512];
  std::snprintf(line, sizeof line,
                "\nNear (b = %.3g) to far (b = %.3g): scene memory %.1f MB -> %.2f MB (%.2f %%; "
                "the paper: 409.3 MB -> 3.4 MB, 0.83 %%), frame time %.3f s -> %.3f s (%.2f %% "
                "of the unsimplified far frame's %.3f s; the paper: 239.3 s -> 1.7 s, 0.71 %%).\n\n",
                near_full->b, far_simple->b, megabytes(near_full->scene_bytes),
                megabytes(far_simple->scene_bytes),
                100.0 * double(far_simple->scene_bytes) / double(near_full->scene_bytes),
                near_full->frame_seconds(), far_simple->frame_seconds(),
                100.0 * far_simple->frame_seconds() / far_full->frame_seconds(),
                far_full->frame_seconds());
  out << line;
  // Where the time goes, so the next bottleneck shows: the near frame is mostly its BVH build,
  // the far simplified frame mostly the trace of the sky around it.
  const BenchRow* far_removed = find_row(rows, "receding", "removed", last);
  out << "Share of frame time: near unsimplified " << frame_shares(*near_full)
      << "; far unsimplified " << frame_shares(*far_full) << "; far simplified "
      << frame_shares(*far_simple) << "; far, plant removed " << frame_shares(*far_removed)
      << ".\n\n";
  const std::string path = run.output(run.suite() + "-figure11.png");
  if (!path.empty()) {
    Plot plot;
    plot.title = "Receding plant (Figure 11): % of the unsimplified frame (plant removed: 0 bytes)";
    plot.x_label = "b (size on screen / size where a leaf is a pixel)";
    plot.y_label = "% of unsimplified";
    plot.log_x = plot.log_y = true;
    plot.series = {time_s, memory_s, time_floor};
    write_plot(path, plot);
  }
}

}  // namespace thicket::bench
