// Time against error: every setting's frame time, scene memory and error over a sweep, the
// fronts of (time, error) and (memory, error), and their plots; the receding plant's sweep of h
// and the corrections.

#include <algorithm>
#include <cstdio>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "bench/plot.h"
#include "bench/runner.h"
#include "bench/suites/suite.h"

namespace thicket::bench {
using namespace hybrid;

struct Mode {
  const char* name;
  bool area, contrast;
};
constexpr Mode kModes[] = {{"subset", false, false}, {"area", true, false},
                           {"area+contrast", true, true}};

// Points on the front of (time, error): no other point is at least as good in both and better
// in one.
std::vector<bool> pareto_front(const std::vector<double>& time, const std::vector<double>& error) {
  std::vector<bool> front(time.size(), true);
  for (size_t i = 0; i < time.size(); ++i) {
    for (size_t j = 0; j < time.size(); ++j) {
      if (i != j && time[j] <= time[i] && error[j] <= error[i] &&
          (time[j] < time[i] || error[j] < error[i])) {
        front[i] = false;
      }
    }
  }
  return front;
}

// One point per setting: its frame time summed over the experiment's frames as % of the
// unsimplified frames' sum, and its error (`error_of`) averaged over them.
struct TradeoffPoint {
  std::string setting;
  double time_percent = 0, error = 0, scene_percent = 0;
};
std::vector<TradeoffPoint> tradeoff_points(const std::vector<BenchRow>& rows,
                                           const std::string& scene,
                                           const std::vector<std::string>& settings,
                                           const std::function<double(const BenchRow&)>& error_of) {
  double full_time = 0, full_bytes = 0;
  for (const BenchRow& r : rows) {
    if (r.scene == scene && r.setting == "full") full_time += r.frame_seconds(), full_bytes += r.scene_bytes;
  }
  std::vector<TradeoffPoint> points;
  for (const std::string& setting : settings) {
    TradeoffPoint p;
    p.setting = setting;
    double time = 0, bytes = 0;
    int n = 0;
    for (const BenchRow& r : rows) {
      if (r.scene != scene || r.setting != setting) continue;
      time += r.frame_seconds(), bytes += r.scene_bytes, p.error += error_of(r), ++n;
    }
    p.time_percent = 100.0 * time / full_time;
    p.scene_percent = 100.0 * bytes / full_bytes;
    p.error /= std::max(n, 1);
    points.push_back(p);
  }
  return points;
}

void tradeoff_summary(Runner& run, const std::string& title, const std::string& scene,
                      const std::vector<std::string>& settings, const std::string& default_setting,
                      const std::function<double(const BenchRow&)>& error_of,
                      const std::string& error_name, const std::string& plot_name,
                      const std::function<std::array<float, 3>(const std::string&)>& colour_of,
                      const std::function<std::vector<std::string>(const std::string&)>& series_of,
                      const std::string& noise_setting) {
  const std::vector<TradeoffPoint> points = tradeoff_points(run.rows(), scene, settings, error_of);
  std::vector<double> t, e;
  for (const TradeoffPoint& p : points) t.push_back(p.time_percent), e.push_back(p.error);
  std::vector<double> m;
  for (const TradeoffPoint& p : points) m.push_back(p.scene_percent);
  const std::vector<bool> front = pareto_front(t, e);
  // Memory is deterministic (it follows the triangle count), time is not: settings that render
  // the same triangles differ in time by noise alone, so the memory front is given beside it.
  const std::vector<bool> memory_front = pareto_front(m, e);
  // The unsimplified frame with another sampling seed: not a setting (it is on no front), the
  // error a simplified frame, another random subset of the elements, cannot be expected to beat.
  std::optional<TradeoffPoint> noise;
  if (!noise_setting.empty()) noise = tradeoff_points(run.rows(), scene, {noise_setting}, error_of)[0];
  std::ostringstream& out = run.summary();
  out << "| setting | frame time % | scene memory % | " << error_name
      << " | on the time front | on the memory front |\n"
      << "|---|---|---|---|---|---|\n";
  bool default_on_front = false, default_on_memory_front = false;
  for (size_t i = 0; i < points.size(); ++i) {
    char line[256];
    std::snprintf(line, sizeof line, "| %s%s | %.1f | %.1f | %.4f | %s | %s |\n",
                  points[i].setting.c_str(),
                  points[i].setting == default_setting ? " (default)" : "", points[i].time_percent,
                  points[i].scene_percent, points[i].error, front[i] ? "yes" : "",
                  memory_front[i] ? "yes" : "");
    out << line;
    if (points[i].setting == default_setting) {
      default_on_front = front[i];
      default_on_memory_front = memory_front[i];
    }
  }
  if (noise) {
    char line[256];
    std::snprintf(line, sizeof line, "| %s (unsimplified; the renderer's noise) | %.1f | %.1f | %.4f | | |\n",
                  noise->setting.c_str(), noise->time_percent, noise->scene_percent, noise->error);
    out << line;
  }
  out << "\nThe default (" << default_setting << ") is " << (default_on_front ? "on" : "NOT on")
      << " the front of (time, error) and " << (default_on_memory_front ? "on" : "NOT on")
      << " the front of (memory, error).\n\n";

  // Two plots: against time, and against memory (deterministic); the unsimplified frame is the
  // point (100 %, 0).
  for (const bool memory : {false, true}) {
    const std::string path =
        run.output(run.suite() + "-" + plot_name + (memory ? "-memory" : "") + ".png");
    if (path.empty()) return;
    Plot plot;
    plot.title = memory ? title.substr(0, title.find(':')) + ": memory against error" : title;
    plot.x_label = memory ? "scene memory, % of unsimplified" : "frame time, % of unsimplified";
    plot.y_label = error_name;
    plot.series.push_back(PlotSeries{"unsimplified", kBlack, {100.0}, {0.0}, false, true, {}});
    plot.width = 960;
    plot.legend_outside = true;
    // A point may belong to several lines (the default is on the h and the h_blur sweeps); each
    // line is drawn through its points in the order of their memory (deterministic: the order
    // of the sweep's element counts), also on the time plot, where noise may reorder them.
    std::map<std::string, size_t> index;
    std::vector<std::vector<size_t>> members;
    std::vector<bool> coloured;  // a line takes its colour from a point on it alone
    for (size_t i = 0; i < points.size(); ++i) {
      const std::vector<std::string> names = series_of(points[i].setting);
      for (const std::string& name : names) {
        if (!index.count(name)) {
          index[name] = members.size();
          members.emplace_back();
          coloured.push_back(false);
          plot.series.push_back(
              PlotSeries{name, colour_of(points[i].setting), {}, {}, true, true, {}});
        }
        const size_t k = index[name];
        members[k].push_back(i);
        if (names.size() == 1 && !coloured[k]) {
          plot.series[1 + k].color = colour_of(points[i].setting);
          coloured[k] = true;
        }
      }
    }
    for (size_t k = 0; k < members.size(); ++k) {
      PlotSeries& series = plot.series[1 + k];
      auto x_of = [&](size_t i) { return memory ? points[i].scene_percent : points[i].time_percent; };
      std::stable_sort(members[k].begin(), members[k].end(), [&](size_t a, size_t b) {
        return points[a].scene_percent < points[b].scene_percent;
      });
      for (const size_t i : members[k]) {
        series.x.push_back(x_of(i));
        series.y.push_back(points[i].error);
        const std::string& label = points[i].setting;
        size_t h = label.find("h_blur=");
        if (h == std::string::npos) h = label.find("h=");
        series.point_labels.push_back((h == std::string::npos ? label : label.substr(h)) +
                                      (label == default_setting ? " (default)" : ""));
      }
    }
    if (noise) {
      plot.series.push_back(PlotSeries{"other seed (the renderer's noise)", kGrey,
                                       {memory ? noise->scene_percent : noise->time_percent},
                                       {noise->error}, false, true, {}});
    }
    write_plot(path, plot);
  }
}

void tradeoff(Runner& run, const SuiteConfig& c) {
  SceneDescription scene = plant_scene(c);
  Timed prepared = prepare_timed(scene);
  std::vector<PreparedObject>& objects = prepared.objects;
  Packs packs(run.suite() + "-tradeoff");
  packs.add(objects[0]);
  const std::set<uint32_t> plant{objects[0].id};
  std::vector<std::string> settings;
  for (const Mode& m : kModes) {
    for (double h : c.h_values) settings.push_back(h_setting(m.name, h));
  }
  for (size_t i = 0; i < c.tradeoff_b.size(); ++i) {
    const int frame = static_cast<int>(i);
    const double d = distance_for_b(objects, scene, c.tradeoff_b[i]);
    place_camera(scene, d);
    if (i == 0) measure(objects, scene, false, &packs);  // warm-up, not recorded
    const Measured full = measure(objects, scene, false, &packs, c.repeats);
    run.add("tradeoff", "full", frame, d, scene, full, &full.frame, plant, prepared.seconds);
    for (const Mode& m : kModes) {
      for (double h : c.h_values) {
        SceneDescription s = scene;
        s.simplification.h = h;
        s.simplification.area = s.simplification.depth = m.area;
        s.simplification.contrast = m.contrast;
        const Measured simplified = measure(objects, s, true, &packs, c.repeats);
        run.add("tradeoff", h_setting(m.name, h), frame, d, s, simplified, &full.frame, plant,
                prepared.seconds);
      }
    }
  }
  std::ostringstream& out = run.summary();
  out << "### Time against error: the receding plant\n\n"
      << "Each setting at b = ";
  for (size_t i = 0; i < c.tradeoff_b.size(); ++i) out << (i ? ", " : "") << c.tradeoff_b[i];
  out << " (transition band 0.1): frame time and scene memory summed over those frames as % of "
         "the unsimplified frames, plant RMSE averaged over them.\n\n";
  tradeoff_summary(
      run, "Receding plant: time against error", "tradeoff", settings, "area+contrast h=0.5",
      [](const BenchRow& r) { return r.rmse; }, "plant RMSE", "tradeoff",
      [](const std::string& s) {
        return s.rfind("subset", 0) == 0 ? kRed : s.rfind("area+contrast", 0) == 0 ? kBlue : kGreen;
      },
      [](const std::string& s) { return std::vector<std::string>{s.substr(0, s.find(' '))}; });
}

}  // namespace thicket::bench
