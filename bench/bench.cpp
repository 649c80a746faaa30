// The benchmark suites behind `thicket bench` (see bench.h for what each measures). Each
// experiment renders a frame unsimplified first, then the variants at the same camera and
// sampling seed, so every error is the simplification's alone and every ratio is within one run.

#include "bench/bench.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <sys/resource.h>
#include <unistd.h>

#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>

#include "hybrid/io/atomic_file.h"
#include "bench/demo.h"
#include "hybrid/input_error.h"
#include "hybrid/assets/pack.h"
#include "hybrid/frame/pipeline.h"
#include "hybrid/frame/prepared_object.h"
#include "render/compare.h"
#include "render/image_io.h"
#include "stochastic/element_file.h"

namespace thicket::hybrid {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

double megabytes(size_t bytes) { return static_cast<double>(bytes) / (1024.0 * 1024.0); }

std::string format(const char* fmt, double value) {
  char text[64];
  std::snprintf(text, sizeof text, fmt, value);
  return text;
}

// ---------------------------------------------------------------------------------------------
// Memory

// Linux resets VmHWM to the current RSS when "5" is written to /proc/self/clear_refs (since
// 4.0); false where that is not allowed, and the peak then covers the whole process.
bool reset_peak_rss() {
  std::ofstream file("/proc/self/clear_refs");
  if (!file) return false;
  file << "5";
  file.flush();
  return static_cast<bool>(file);
}

// ---------------------------------------------------------------------------------------------
// Suite sizes

struct SuiteConfig {
  SagebrushSettings plant;
  int width = 480, height = 360, samples_per_axis = 4;
  std::vector<double> receding_b;
  double figure2_b = 0.15;
  int figure2_samples_per_axis = 8;
  int figure2_zoom = 4;
  std::vector<double> tradeoff_b;
  std::vector<double> h_values;
  // lambda_blur's h swept on blurred cameras at the tradeoff's b (empty: no blurred sweep).
  std::vector<double> h_blur_values;
  int dolly_frames = 60;
  double dolly_b0 = 0.5, dolly_b1 = 0.2;
  int dolly_width = 320, dolly_height = 240;
  int repeats = 2;  // timed frames (receding, tradeoff) rendered this often, the fastest kept
};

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

// ---------------------------------------------------------------------------------------------
// Scenes and cameras

// The demo's viewing direction (demo_scene): from a little above, toward the plant's middle.
void place_camera(SceneDescription& s, double distance) {
  const float d = static_cast<float>(distance);
  s.camera.look_at = {0.f, 0.5f, 0.f};
  s.camera.eye = {0.3f * d, 0.5f + 0.25f * d, 0.92f * d};
}

SceneDescription plant_scene(const SuiteConfig& c) {
  SceneDescription s = demo_scene(10.0);
  s.source = "<bench>";
  s.objects.resize(1);  // the plant alone against the sky, as in the paper's Figure 11
  s.objects[0].sagebrush = c.plant;
  s.camera.width = c.width;
  s.camera.height = c.height;
  s.render.samples_per_axis = c.samples_per_axis;
  s.render.progress = false;  // the bench draws its own progress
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
                      double target) {
  double d = 10.0;
  for (int step = 0; step < 60; ++step) {
    place_camera(s, d);
    const double b = b_at(objects, s);
    if (std::abs(b / target - 1.0) < 1e-6) break;
    d *= std::clamp(b / target, 0.25, 4.0);
  }
  return d;
}

// ---------------------------------------------------------------------------------------------
// Measuring one frame

// Every aggregate of a scene packed into a priority-ordered element file, so a frame's load is
// what a renderer streaming its assets would read. Removed with the runner.
class Packs {
 public:
  explicit Packs(const std::string& tag) {
    dir_ = std::filesystem::temp_directory_path() /
           ("thicket-bench-" + std::to_string(::getpid()) + "-" + tag);
    std::filesystem::create_directories(dir_);
  }
  ~Packs() {
    std::error_code ignored;
    std::filesystem::remove_all(dir_, ignored);
  }
  Packs(const Packs&) = delete;
  Packs& operator=(const Packs&) = delete;

  void add(const PreparedObject& o) {
    if (!o.has_aggregate()) return;
    const std::string path = (dir_ / ("object-" + std::to_string(o.id) + ".thkel")).string();
    stochastic::ElementFileSettings settings;
    settings.order = stochastic::PriorityOrderKind::random;
    stochastic::write_element_file(path, o.aggregate, o.statistics, settings);
    paths_[o.id] = path;
  }
  const std::string* path(uint32_t id) const {
    const auto it = paths_.find(id);
    return it == paths_.end() ? nullptr : &it->second;
  }

 private:
  std::filesystem::path dir_;
  std::map<uint32_t, std::string> paths_;
};

struct Measured {
  FrameResult frame;
  double load_seconds = 0;
  size_t load_bytes = 0;
  size_t peak_rss = 0;
  bool peak_rss_per_frame = false;
};

// Renders the frame `repeats` times and keeps the fastest (the images are identical: renders
// are deterministic): on a shared machine the minimum is the time least disturbed by others.
Measured measure(std::vector<PreparedObject>& objects, const SceneDescription& scene,
                 bool simplify, const Packs* packs, int repeats = 1) {
  Measured m;
  m.peak_rss_per_frame = reset_peak_rss();
  m.frame = render_frame(objects, scene, simplify);
  m.peak_rss = peak_rss_bytes();
  auto seconds = [](const FrameResult& f) {
    return f.simplify_seconds + f.render_stats.build_seconds + f.render_stats.trace_seconds;
  };
  for (int r = 1; r < repeats; ++r) {
    FrameResult again = render_frame(objects, scene, simplify);
    if (seconds(again) < seconds(m.frame)) m.frame = std::move(again);
  }
  if (packs) {
    for (const ObjectPlan& plan : m.frame.plans) {
      const std::string* path = packs->path(plan.id);
      if (!path || !plan.aggregate || plan.skipped) continue;
      // A fresh open per frame, as a new render process would: header, statistics, chunk table,
      // then the chunks of the prefix, each verified (checksums, offsets, indices).
      double best = std::numeric_limits<double>::infinity();
      for (int r = 0; r < repeats; ++r) {
        const auto start = Clock::now();
        stochastic::ElementFile file(*path);
        file.prefix(plan.aggregate->elements_read);
        best = std::min(best, seconds_since(start));
        if (r == 0) m.load_bytes += file.counters().bytes_touched;
      }
      m.load_seconds += best;
    }
  }
  return m;
}

// Pixels showing any of `ids` in either image.
std::vector<uint8_t> object_mask(const render::Image& a, const render::Image& b,
                                 const std::set<uint32_t>& ids) {
  std::vector<uint8_t> mask(a.object_id.size());
  for (size_t i = 0; i < mask.size(); ++i) {
    mask[i] = ids.count(a.object_id[i]) || ids.count(b.object_id[i]);
  }
  return mask;
}

struct LumaStats {
  double mean = kNaN, stddev = kNaN;
  size_t pixels = 0;
};
// Rec. 709 luminance Y = 0.2126 R + 0.7152 G + 0.0722 B (as render/compare.h's SSIM), population
// standard deviation, over the masked pixels.
LumaStats luma_stats(const render::Image& image, const std::vector<uint8_t>& mask) {
  double sum = 0, sum2 = 0;
  size_t n = 0;
  for (size_t p = 0; p < mask.size(); ++p) {
    if (!mask[p]) continue;
    const double y = 0.2126 * image.rgb[3 * p] + 0.7152 * image.rgb[3 * p + 1] +
                     0.0722 * image.rgb[3 * p + 2];
    sum += y, sum2 += y * y, ++n;
  }
  LumaStats s;
  s.pixels = n;
  if (n == 0) return s;
  s.mean = sum / n;
  s.stddev = std::sqrt(std::max(0.0, sum2 / n - s.mean * s.mean));
  return s;
}

// ---------------------------------------------------------------------------------------------
// The runner: rows, progress

class Runner {
 public:
  Runner(std::string suite, const BenchOptions& options)
      : suite_(std::move(suite)), options_(options), start_(Clock::now()) {}

  // The row of `m` compared with `reference` over the pixels of `ids` (reference null: no
  // comparison, error fields NaN). b, lambda and alpha are those of the first object in `ids`.
  BenchRow& add(const std::string& scene, const std::string& setting, int frame,
                double distance, const SceneDescription& s, const Measured& m,
                const FrameResult* reference, const std::set<uint32_t>& ids,
                double prepare_seconds) {
    BenchRow r;
    r.suite = suite_;
    r.scene = scene;
    r.setting = setting;
    r.frame = frame;
    r.distance = distance;
    r.h = s.simplification.h;
    r.transition = s.simplification.transition;
    const FrameResult& f = m.frame;
    bool first = true;
    for (const ObjectPlan& plan : f.plans) {
      if (!ids.count(plan.id) || !plan.aggregate) continue;
      const AggregatePlan& a = *plan.aggregate;
      if (first) r.b = a.b, r.lambda = a.lambda, r.alpha = a.alpha, first = false;
      r.elements += a.elements;
      if (!plan.skipped) r.elements_read += a.elements_read, r.elements_rendered += a.elements_rendered;
    }
    if (first) r.b = r.lambda = r.alpha = kNaN;
    r.prepare_seconds = prepare_seconds;
    r.load_seconds = m.load_seconds;
    r.load_bytes = m.load_bytes;
    r.simplify_seconds = f.simplify_seconds;
    r.new_level_seconds = f.new_level_seconds;
    r.build_seconds = f.render_stats.build_seconds;
    r.trace_seconds = f.render_stats.trace_seconds;
    r.geometry_bytes = f.render_stats.geometry_bytes;
    r.embree_peak_bytes = f.render_stats.embree_peak_bytes;
    r.scene_bytes = f.scene_bytes;
    r.peak_rss_bytes = m.peak_rss;
    r.peak_rss_per_frame = m.peak_rss_per_frame;
    r.faces_rendered = f.triangles;
    if (reference) {
      const auto mask = object_mask(reference->image, f.image, ids);
      const render::Comparison object = render::compare(reference->image, f.image, &mask);
      const render::Comparison image = render::compare(reference->image, f.image);
      r.object_pixels = object.pixels;
      r.rmse = object.rmse;
      r.ssim = object.ssim;
      r.rmse_image = image.rmse;
      r.ssim_image = image.ssim;
      for (int c = 0; c < 3; ++c) {
        r.mean[c] = object.channels[c].mean_b;
        r.stddev[c] = object.channels[c].stddev_b;
        r.reference_mean[c] = object.channels[c].mean_a;
        r.reference_stddev[c] = object.channels[c].stddev_a;
      }
    } else {
      r.rmse = r.ssim = r.rmse_image = r.ssim_image = kNaN;
      r.mean = r.stddev = r.reference_mean = r.reference_stddev = {kNaN, kNaN, kNaN};
    }
    r.frame_difference = kNaN;
    rows_.push_back(r);
    if (options_.progress) {
      char line[256];
      std::snprintf(line, sizeof line,
                    "bench %s [%zu frames, %.0f s] %s %s frame %d: b %.3g, %zu triangles, "
                    "%.2f s, %.1f MB\n",
                    suite_.c_str(), rows_.size(), seconds_since(start_), scene.c_str(),
                    setting.c_str(), frame, r.b, r.faces_rendered, r.frame_seconds(),
                    megabytes(r.scene_bytes));
      *options_.progress << line << std::flush;
    }
    return rows_.back();
  }

  void note(const std::string& text) {
    if (options_.progress) *options_.progress << "bench " << suite_ << ": " << text << "\n" << std::flush;
  }

  // A file name inside the output folder, or empty when nothing is written.
  std::string output(const std::string& name) {
    if (options_.out_dir.empty()) return {};
    files_.push_back(name);
    return (std::filesystem::path(options_.out_dir) / name).string();
  }

  const std::string& suite() const { return suite_; }
  std::vector<BenchRow>& rows() { return rows_; }
  std::vector<std::string>& files() { return files_; }
  std::ostringstream& summary() { return summary_; }

 private:
  std::string suite_;
  BenchOptions options_;
  Clock::time_point start_;
  std::vector<BenchRow> rows_;
  std::vector<std::string> files_;
  std::ostringstream summary_;
};

struct Timed {
  std::vector<PreparedObject> objects;
  double seconds = 0;
};
Timed prepare_timed(const SceneDescription& scene) {
  const auto start = Clock::now();
  Timed t;
  PrepareOptions render;  // as thicket render prepares: no texture coordinates
  render.texcoords = false;
  t.objects = prepare_scene(scene, render);
  t.seconds = seconds_since(start);
  return t;
}

const BenchRow* find_row(const std::vector<BenchRow>& rows, const std::string& scene,
                         const std::string& setting, int frame) {
  for (const BenchRow& r : rows) {
    if (r.scene == scene && r.setting == setting && r.frame == frame) return &r;
  }
  return nullptr;
}

// ---------------------------------------------------------------------------------------------
// Plot colours (linear RGB; the PNG writer applies the sRGB curve)

constexpr std::array<float, 3> kBlack{0.f, 0.f, 0.f};
constexpr std::array<float, 3> kRed{0.75f, 0.03f, 0.02f};
constexpr std::array<float, 3> kBlue{0.02f, 0.12f, 0.70f};
constexpr std::array<float, 3> kGreen{0.02f, 0.40f, 0.04f};
constexpr std::array<float, 3> kOrange{0.90f, 0.35f, 0.0f};
constexpr std::array<float, 3> kGrey{0.35f, 0.35f, 0.35f};
constexpr std::array<float, 3> kPurple{0.35f, 0.03f, 0.50f};

// ---------------------------------------------------------------------------------------------
// Figure 11: receding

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

// ---------------------------------------------------------------------------------------------
// Figure 2: lambda = 0.1, the corrections one by one

render::Image zoom(const render::Image& in, int factor) {
  render::Image out;
  out.width = in.width * factor;
  out.height = in.height * factor;
  out.rgb.resize(3 * size_t(out.width) * out.height);
  for (int y = 0; y < out.height; ++y) {
    for (int x = 0; x < out.width; ++x) {
      const size_t src = 3 * (size_t(y / factor) * in.width + x / factor);
      const size_t dst = 3 * (size_t(y) * out.width + x);
      for (int k = 0; k < 3; ++k) out.rgb[dst + k] = in.rgb[src + k];
    }
  }
  return out;
}

// Half the size, each pixel the mean of four (rgb only): rendered images small enough to commit.
render::Image half(const render::Image& in) {
  render::Image out;
  out.width = in.width / 2;
  out.height = in.height / 2;
  out.rgb.resize(3 * size_t(out.width) * out.height);
  for (int y = 0; y < out.height; ++y) {
    for (int x = 0; x < out.width; ++x) {
      for (int k = 0; k < 3; ++k) {
        float sum = 0;
        for (int dy = 0; dy < 2; ++dy) {
          for (int dx = 0; dx < 2; ++dx) sum += in.rgb[3 * ((size_t(2 * y + dy)) * in.width + 2 * x + dx) + k];
        }
        out.rgb[3 * (size_t(y) * out.width + x) + k] = 0.25f * sum;
      }
    }
  }
  return out;
}

// Draws text into the image's rgb (OpenImageIO render_text); false without a usable font.
bool draw_text(render::Image& image, int x, int y, const std::string& text, int size,
               const std::array<float, 3>& color);

void figure2(Runner& run, const SuiteConfig& c) {
  SceneDescription scene = plant_scene(c);
  scene.render.samples_per_axis = c.figure2_samples_per_axis;
  Timed prepared = prepare_timed(scene);
  std::vector<PreparedObject>& objects = prepared.objects;
  const std::set<uint32_t> plant{objects[0].id};
  const double d = distance_for_b(objects, scene, c.figure2_b);
  place_camera(scene, d);

  struct Variant {
    const char* setting;
    const char* caption;
    bool area, contrast;
  };
  const Variant variants[] = {{"subset", "(b) 90% excluded", false, false},
                              {"area", "(c) area corrected", true, false},
                              {"area+contrast", "(d) area + contrast", true, true}};
  const Measured full = measure(objects, scene, false, nullptr);
  run.add("figure2", "full", 0, d, scene, full, &full.frame, plant, prepared.seconds);
  std::vector<Measured> frames;
  for (const Variant& v : variants) {
    SceneDescription s = scene;
    // Exactly lambda N leaves: no transition band, so (b) is a plain 10 % subset.
    s.simplification.lambda_override = 0.1;
    s.simplification.transition = 0.0;
    s.simplification.area = s.simplification.depth = v.area;
    s.simplification.contrast = v.contrast;
    frames.push_back(measure(objects, s, true, nullptr));
    run.add("figure2", v.setting, 0, d, s, frames.back(), &full.frame, plant, prepared.seconds);
  }

  // Luminance statistics over the plant's pixels in the unsimplified image or this one.
  std::ostringstream& out = run.summary();
  out << "### Figure 2: the plant far away, lambda = 0.1\n\n"
      << c.plant.leaves << " leaves at b = " << format("%.3g", c.figure2_b) << " ("
      << c.width << " x " << c.height << " pixels, "
      << c.figure2_samples_per_axis * c.figure2_samples_per_axis
      << " samples per pixel), no transition band; luminance Y (linear Rec. 709) over the "
         "plant's pixels in either image.\n\n"
      << "| image | leaves | alpha | mean Y | std Y | mean RGB | std RGB | RMSE | SSIM |\n"
      << "|---|---|---|---|---|---|---|---|---|\n";
  std::vector<const render::Image*> images{&full.frame.image};
  for (const Measured& m : frames) images.push_back(&m.frame.image);
  const char* captions[] = {"(a) unsimplified", variants[0].caption, variants[1].caption,
                            variants[2].caption};
  const char* settings[] = {"full", "subset", "area", "area+contrast"};
  std::vector<std::string> labels;
  for (size_t i = 0; i < images.size(); ++i) {
    const auto mask = object_mask(full.frame.image, *images[i], plant);
    const LumaStats y = luma_stats(*images[i], mask);
    const BenchRow* r = find_row(run.rows(), "figure2", settings[i], 0);
    char line[400];
    std::snprintf(line, sizeof line,
                  "| %s | %zu | %.3f | %.4f | %.4f | %.4f %.4f %.4f | %.4f %.4f %.4f | %.4f | "
                  "%.3f |\n",
                  captions[i], r->elements_rendered, r->alpha, y.mean, y.stddev, r->mean[0],
                  r->mean[1], r->mean[2], r->stddev[0], r->stddev[1], r->stddev[2], r->rmse,
                  r->ssim);
    out << line;
    char label[96];
    std::snprintf(label, sizeof label, "mean %.4f  std %.4f", y.mean, y.stddev);
    labels.push_back(label);
  }
  out << "\n";

  const std::string path = run.output(run.suite() + "-figure2.png");
  if (path.empty()) return;
  // Crop every image to the plant's box in the unsimplified one (plus a margin), enlarge.
  int x0 = c.width, y0 = c.height, x1 = -1, y1 = -1;
  const render::Image& ref = full.frame.image;
  for (int y = 0; y < ref.height; ++y) {
    for (int x = 0; x < ref.width; ++x) {
      if (!plant.count(ref.object_id[size_t(y) * ref.width + x])) continue;
      x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
    }
  }
  const int margin = 4;
  render::Region region{std::max(0, x0 - margin), std::max(0, y0 - margin),
                        std::min(c.width, x1 + 1 + margin), std::min(c.height, y1 + 1 + margin)};
  if (x1 < 0) region = {0, 0, c.width, c.height};
  // Panels at least 200 px wide so the captions fit.
  const int w = region.x1 - region.x0;
  const int factor = std::max(c.figure2_zoom, (200 + w - 1) / w);
  std::vector<render::Image> panels;
  for (const render::Image* image : images) {
    render::Image panel = zoom(render::crop(*image, region), factor);
    // A caption strip below the image.
    const int strip = 40;
    panel.rgb.resize(3 * size_t(panel.width) * (panel.height + strip), 0.f);
    panel.height += strip;
    panels.push_back(std::move(panel));
  }
  for (size_t i = 0; i < panels.size(); ++i) {
    render::Image& p = panels[i];
    draw_text(p, 6, p.height - 24, captions[i], 14, {1.f, 1.f, 1.f});
    draw_text(p, 6, p.height - 7, labels[i], 13, {1.f, 1.f, 1.f});
  }
  std::vector<const render::Image*> list;
  for (const render::Image& p : panels) list.push_back(&p);
  render::Image sheet = render::side_by_side(list);
  sheet.alpha.clear(), sheet.depth.clear(), sheet.object_id.clear(), sheet.lambda.clear();
  render::write_image(path, sheet);
}

// ---------------------------------------------------------------------------------------------
// Time against error

struct Mode {
  const char* name;
  bool area, contrast;
};
constexpr Mode kModes[] = {{"subset", false, false}, {"area", true, false},
                           {"area+contrast", true, true}};

std::string h_setting(const char* mode, double h) { return std::string(mode) + " h=" + format("%g", h); }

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
                      const std::string& noise_setting = "") {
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

// Time against error with blur: the receding plant seen by a camera moving sideways during the
// shutter (motion blur) and by a thin lens focused in front of it (defocus), at the tradeoff's b.
// Each blur is about a tenth of the plant's size on screen at every b (a fixed speed and a fixed
// lens: both the blur and the plant shrink as 1/distance), so about 0.1 B0 leaf sizes. The
// planner's lambda_blur (section 3.1) multiplies lambda_size (Eq 1); h is swept at the default
// h_blur and h_blur at the default h; *size only* plans with lambda_blur ~ 1 (h_blur = 1e-300:
// lambda_blur > 0.99 at these blurs), what the planner gave before it took the camera's blur.
// The reference of each frame is the unsimplified frame with the same blurred camera.
constexpr double kSizeOnlyHBlur = 1e-300;

struct BlurCamera {
  std::string name;   // "motion blur", "defocus"
  std::string scene;  // the rows' scene: "tradeoff motion blur", ...
  std::string plot;   // "tradeoff-motion-blur", ...
};
std::vector<BlurCamera> blur_cameras() {
  return {{"motion blur", "tradeoff motion blur", "tradeoff-motion-blur"},
          {"defocus", "tradeoff defocus", "tradeoff-defocus"}};
}

// The aggregate's largest side (the plant's size in scene units).
double largest_extent(const PreparedObject& o) {
  double extent = 0;
  for (int axis = 0; axis < 3; ++axis) {
    extent = std::max(extent, double(o.statistics.bounds_max[axis]) - o.statistics.bounds_min[axis]);
  }
  return extent;
}

// The lens of one blurred camera for a plant of largest extent `extent` seen from `distance`,
// blurring by `amount` of the plant's size on screen (0.1 in the tradeoff).
void blur_lens(SceneDescription& s, const std::string& camera, double extent, double distance,
               double amount = 0.1) {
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

// ---------------------------------------------------------------------------------------------
// Smooth animation: a dolly along the receding path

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
  struct Sequence {
    const char* scene;
    const char* setting;
    bool simplify, held;
    double transition;
    std::vector<double> difference;
    std::vector<size_t> popping;
    render::Image previous;
  };
  std::vector<Sequence> sequences = {{"dolly", "full", false, false, 0.1, {}, {}, {}},
                                     {"dolly", "band 0.1", true, false, 0.1, {}, {}, {}},
                                     {"dolly", "band 0", true, false, 0.0, {}, {}, {}},
                                     {"dolly held", "band 0.1", true, true, 0.1, {}, {}, {}},
                                     {"dolly held", "band 0", true, true, 0.0, {}, {}, {}}};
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
      s.simplification.transition = q.transition;
      if (q.held) s.simplification.lambda_override = lambda;
      Measured m = measure(objects, s, q.simplify, nullptr);
      if (!q.simplify) full = m;
      const FrameResult& reference = q.held ? held_full.frame : full.frame;
      BenchRow& row = run.add(q.scene, q.setting, f, q.held ? d_held : d, s, m, &reference, plant,
                              prepared.seconds);
      if (!q.held && q.simplify) lambda = row.lambda;
      if (f > 0) {
        auto mask = object_mask(q.previous, m.frame.image, plant);
        row.frame_difference = render::compare(q.previous, m.frame.image, &mask).rmse;
        row.popping_pixels = popping_pixels(q.previous, m.frame.image, mask, pop_jump);
        q.difference.push_back(row.frame_difference);
        q.popping.push_back(row.popping_pixels);
      }
      q.previous = std::move(m.frame.image);
    }
  }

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

// ---------------------------------------------------------------------------------------------
// Mixed: the demo scene, both paths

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
              prepared.seconds);
      SceneDescription other = s;
      other.render.seed = s.render.seed + 98;
      const Measured noise = measure(objects, other, false, &packs, 1);
      run.add(scene_name, "other seed", frame, distances[i], other, noise, &full.frame,
              simplified_objects, prepared.seconds);
      for (const Blurred& b : blurred) {
        SceneDescription v = s;
        v.simplification.h_blur = b.h_blur;
        const Measured m = measure(objects, v, true, &packs, 2);
        run.add(scene_name, b.name, frame, distances[i], v, m, &full.frame, simplified_objects,
                prepared.seconds);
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

// ---------------------------------------------------------------------------------------------
// Landscape: many plants, each its own random variation, streamed from element files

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

// A 64-bit mix of x (splitmix64's finaliser): the deterministic jitter of the horizon layout.
uint64_t mix64(uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}
double unit_hash(uint64_t x) { return static_cast<double>(mix64(x) >> 11) * 0x1.0p-53; }  // [0, 1)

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
    plant.elements = plants[i].file;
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
       << " % of " << leaves << ".\n\n";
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

  // Pack every plant into its own priority-ordered element file, two at a time: generate,
  // classify, order, write, free. Only one plant's soup per thread is ever in memory, however
  // many leaves the landscape has. Both views read the same files.
  PlantCache cache(options.cache_dir);
  run.note("packing " + std::to_string(plant_count) + " plants of " +
           std::to_string(leaves_per_plant) + " leaves into " +
           (options.cache_dir.empty() ? std::string("a temporary folder") : options.cache_dir));
  const auto pack_start = Clock::now();
  std::atomic<size_t> reused{0}, done{0};
  std::mutex progress;
  tbb::parallel_for(size_t{0}, plant_count, [&](size_t i) {
    LandscapePlant& p = plants[i];
    p.file = cache.path(plant_file_name(p.settings));
    const uint64_t order_seed = 1 + i;
    if (usable_pack(p.file, p, order_seed)) {
      ++reused;
    } else {
      PackSettings settings;
      settings.seed = order_seed;
      pack_elements(generate_sagebrush(p.settings), "landscape plant " + std::to_string(i),
                    p.file, settings);
    }
    const size_t n = ++done;
    if (n % 25 == 0 || n == plant_count) {
      std::lock_guard<std::mutex> lock(progress);
      run.note("packed " + std::to_string(n) + " of " + std::to_string(plant_count) + " plants (" +
               format("%.0f s", seconds_since(pack_start)) + ")");
    }
  });
  const double pack_seconds = seconds_since(pack_start);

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
    ground.terrain = terrain;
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
    ground.terrain = terrain;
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

// ---------------------------------------------------------------------------------------------
// Hair: a furry creature grown in patches, with motion blur and depth of field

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
  furball.furball = fur;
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

  struct Result {
    std::string camera;
    double b = 0, distance = 0;
  };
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
  // The rows of each frame, found after all were added (the row vector grows).
  const std::vector<BenchRow>& rows = run.rows();
  std::ostringstream& out = run.summary();
  out << "### Hair: " << fur.hairs << " hairs (two Bezier segments each) on a furball, "
      << objects[0].patch_count() << " patches\n\n"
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

// ---------------------------------------------------------------------------------------------
// Plots

std::string find_font() {
  for (const char* path : {"/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
                           "/usr/share/fonts/truetype/liberation/LiberationSans-Regular.ttf",
                           "/usr/share/fonts/TTF/DejaVuSans.ttf",
                           "/usr/share/fonts/dejavu/DejaVuSans.ttf"}) {
    std::error_code error;
    if (std::filesystem::exists(path, error)) return path;
  }
  return {};
}

bool draw_text_buf(OIIO::ImageBuf& buf, int x, int y, const std::string& text, int size,
                   const std::array<float, 3>& color,
                   OIIO::ImageBufAlgo::TextAlignX align_x = OIIO::ImageBufAlgo::TextAlignX::Left,
                   OIIO::ImageBufAlgo::TextAlignY align_y =
                       OIIO::ImageBufAlgo::TextAlignY::Baseline) {
  static const std::string font = find_font();
  if (font.empty() || text.empty()) return false;
  const bool ok = OIIO::ImageBufAlgo::render_text(buf, x, y, text, size, font,
                                                  OIIO::cspan<float>(color.data(), 3), align_x,
                                                  align_y);
  if (!ok) {
    buf.geterror();    // fail soft: the plot is still useful without its text
    OIIO::geterror();
  }
  return ok;
}

bool draw_text(render::Image& image, int x, int y, const std::string& text, int size,
               const std::array<float, 3>& color) {
  const OIIO::ImageSpec spec(image.width, image.height, 3, OIIO::TypeDesc::FLOAT);
  OIIO::ImageBuf buf(spec, image.rgb.data());  // draws straight into the image's memory
  return draw_text_buf(buf, x, y, text, size, color);
}

// Axis ticks: 1, 2, 5 x 10^k inside [lo, hi]; on a log axis lo and hi are log10 values.
std::vector<double> ticks(double lo, double hi, bool log) {
  std::vector<double> out;
  if (log) {
    const double span = hi - lo;
    for (int k = int(std::floor(lo)) - 1; k <= int(std::ceil(hi)); ++k) {
      for (double m : {1.0, 2.0, 5.0}) {
        if (span > 4 && m != 1.0) continue;  // decades only on a wide axis
        const double v = std::log10(m) + k;
        if (v >= lo - 1e-9 && v <= hi + 1e-9) out.push_back(v);
      }
    }
    return out;
  }
  const double raw = (hi - lo) / 6.0;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  double step = magnitude;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * magnitude >= raw) {
      step = m * magnitude;
      break;
    }
  }
  for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9 * step; v += step) {
    out.push_back(std::abs(v) < 1e-12 * step ? 0.0 : v);
  }
  return out;
}

std::string tick_label(double v, bool log) {
  const double value = log ? std::pow(10.0, v) : v;
  char text[32];
  std::snprintf(text, sizeof text, "%.4g", value);  // four significant digits: 0.3, not 0.30000001
  return text;
}

}  // namespace

// ---------------------------------------------------------------------------------------------

size_t peak_rss_bytes() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmHWM:", 0) == 0) return std::stoull(line.substr(6)) * 1024;  // kB
  }
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<size_t>(usage.ru_maxrss) * 1024;  // kilobytes on Linux
}

void write_plot(const std::string& path, const Plot& plot) {
  const int W = plot.width, H = plot.height;
  // A legend outside the axes takes a column of 240 pixels on the right.
  const int legend_width = 240;
  const int left = 80, right = plot.legend_outside ? 20 + legend_width : 20, top = 52, bottom = 58;
  const OIIO::ImageSpec spec(W, H, 3, OIIO::TypeDesc::FLOAT);
  render::Image image;
  image.width = W;
  image.height = H;
  image.rgb.assign(3 * size_t(W) * H, 1.f);  // white
  OIIO::ImageBuf buf(spec, image.rgb.data());
  namespace IBA = OIIO::ImageBufAlgo;

  // Data range, in plot coordinates (log10 on log axes).
  auto tx = [&](double v) { return plot.log_x ? std::log10(v) : v; };
  auto ty = [&](double v) { return plot.log_y ? std::log10(v) : v; };
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (const PlotSeries& s : plot.series) {
    for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      const double x = tx(s.x[i]), y = ty(s.y[i]);
      if (!std::isfinite(x) || !std::isfinite(y)) continue;
      x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
    }
  }
  if (x0 > x1) x0 = 0, x1 = 1, y0 = 0, y1 = 1;  // no data: empty axes
  if (!plot.log_y && y0 > 0) y0 = 0;           // linear value axes start at zero
  auto pad = [](double& lo, double& hi) {
    const double span = hi - lo > 0 ? hi - lo : std::max(std::abs(hi), 1.0);
    lo -= 0.05 * span, hi += 0.05 * span;
  };
  pad(x0, x1), pad(y0, y1);
  const int px0 = left, px1 = W - right, py0 = H - bottom, py1 = top;  // py grows downward
  auto sx = [&](double x) { return int(std::lround(px0 + (x - x0) / (x1 - x0) * (px1 - px0))); };
  auto sy = [&](double y) { return int(std::lround(py0 + (y - y0) / (y1 - y0) * (py1 - py0))); };

  const float grid[3] = {0.85f, 0.85f, 0.85f}, black[3] = {0.f, 0.f, 0.f};
  for (double t : ticks(x0, x1, plot.log_x)) {
    IBA::render_line(buf, sx(t), py0, sx(t), py1, grid);
    draw_text_buf(buf, sx(t), py0 + 18, tick_label(t, plot.log_x), 12, kBlack,
                  IBA::TextAlignX::Center);
  }
  for (double t : ticks(y0, y1, plot.log_y)) {
    IBA::render_line(buf, px0, sy(t), px1, sy(t), grid);
    draw_text_buf(buf, px0 - 6, sy(t) + 4, tick_label(t, plot.log_y), 12, kBlack,
                  IBA::TextAlignX::Right);
  }
  IBA::render_box(buf, px0, py1, px1, py0, black);
  draw_text_buf(buf, W / 2, 20, plot.title, 16, kBlack, IBA::TextAlignX::Center);
  draw_text_buf(buf, (px0 + px1) / 2, H - 14, plot.x_label, 13, kBlack, IBA::TextAlignX::Center);
  draw_text_buf(buf, 8, top - 8, plot.y_label, 13, kBlack);

  // Series: lines two pixels wide, points as filled squares; then the legend, top right, on
  // white so that it stays readable over the data.
  for (const PlotSeries& s : plot.series) {
    const float* colour = s.color.data();
    int last_x = 0, last_y = 0;
    bool have_last = false;
    for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      const double x = tx(s.x[i]), y = ty(s.y[i]);
      if (!std::isfinite(x) || !std::isfinite(y)) {
        have_last = false;
        continue;
      }
      const int X = sx(x), Y = sy(y);
      if (s.lines && have_last) {
        IBA::render_line(buf, last_x, last_y, X, Y, {colour, 3});
        IBA::render_line(buf, last_x, last_y + 1, X, Y + 1, {colour, 3});
      }
      if (s.points) IBA::render_box(buf, X - 3, Y - 3, X + 3, Y + 3, {colour, 3}, true);
      if (i < s.point_labels.size()) draw_text_buf(buf, X + 6, Y - 5, s.point_labels[i], 11, s.color);
      last_x = X, last_y = Y, have_last = true;
    }
  }
  const float white[3] = {1.f, 1.f, 1.f};
  const int legend_height = 17 * int(plot.series.size()) + 6;
  const int lx = plot.legend_outside ? px1 + 12 + 208 : px1;  // the legend box's right edge
  IBA::render_box(buf, lx - 208, py1 + 4, lx - 4, py1 + 4 + legend_height, white, true);
  IBA::render_box(buf, lx - 208, py1 + 4, lx - 4, py1 + 4 + legend_height, grid);
  int legend_y = py1 + 18;
  for (const PlotSeries& s : plot.series) {
    const float* colour = s.color.data();
    IBA::render_box(buf, lx - 200, legend_y - 8, lx - 188, legend_y + 1, {colour, 3}, true);
    draw_text_buf(buf, lx - 182, legend_y + 1, s.label, 12, kBlack);
    legend_y += 17;
  }
  if (buf.has_error()) throw std::runtime_error("plot " + path + ": " + buf.geterror());
  render::write_image(path, image);
}

std::vector<std::string> bench_suites() {
  return {"receding", "mixed", "landscape", "hair", "quick", "blur"};
}

std::string bench_csv(const std::vector<BenchRow>& rows) {
  std::ostringstream out;
  out << "suite,scene,setting,frame,distance,b,lambda,alpha,h,transition,prepare_s,load_s,"
         "simplify_s,new_level_s,build_s,trace_s,frame_s,load_bytes,geometry_bytes,"
         "embree_peak_bytes,scene_bytes,peak_rss_bytes,peak_rss_per_frame,elements,"
         "elements_read,elements_rendered,faces_rendered,object_pixels,rmse,ssim,rmse_image,"
         "ssim_image,mean_r,mean_g,mean_b,std_r,std_g,std_b,ref_mean_r,ref_mean_g,ref_mean_b,"
         "ref_std_r,ref_std_g,ref_std_b,frame_difference,popping_pixels\n";
  auto num = [&](double v) {
    if (std::isfinite(v)) out << format("%.6g", v);
  };
  for (const BenchRow& r : rows) {
    out << r.suite << ',' << r.scene << ',' << r.setting << ',' << r.frame << ',';
    for (double v : {r.distance, r.b, r.lambda, r.alpha, r.h, r.transition, r.prepare_seconds,
                     r.load_seconds, r.simplify_seconds, r.new_level_seconds, r.build_seconds,
                     r.trace_seconds, r.frame_seconds()}) {
      num(v), out << ',';
    }
    out << r.load_bytes << ',' << r.geometry_bytes << ',' << r.embree_peak_bytes << ','
        << r.scene_bytes << ',' << r.peak_rss_bytes << ',' << (r.peak_rss_per_frame ? 1 : 0)
        << ',' << r.elements << ',' << r.elements_read << ',' << r.elements_rendered << ','
        << r.faces_rendered << ',' << r.object_pixels << ',';
    for (double v : {r.rmse, r.ssim, r.rmse_image, r.ssim_image}) num(v), out << ',';
    for (const auto* a : {&r.mean, &r.stddev, &r.reference_mean, &r.reference_stddev}) {
      for (double v : *a) num(v), out << ',';
    }
    num(r.frame_difference);
    out << ',' << r.popping_pixels << '\n';
  }
  return out.str();
}

BenchReport run_bench(const std::string& suite, const BenchOptions& options) {
  const std::vector<std::string> suites = bench_suites();
  if (std::find(suites.begin(), suites.end(), suite) == suites.end()) {
    throw InputError("bench: unknown suite \"" + suite +
                     "\" (receding, mixed, landscape, hair, quick or blur)");
  }
  if (!options.out_dir.empty()) std::filesystem::create_directories(options.out_dir);
  Runner run(suite, options);
  run.summary() << "## Suite `" << suite << "`\n\n";
  if (suite == "receding" || suite == "quick") {
    const SuiteConfig c = suite == "quick" ? quick_config() : receding_config();
    receding(run, c);
    figure2(run, c);
    tradeoff(run, c);
    tradeoff_blur(run, c);
    dolly(run, c);
  } else if (suite == "mixed") {
    mixed(run);
  } else if (suite == "hair") {
    hair(run);
  } else if (suite == "blur") {
    blur_amounts(run);
  } else {
    landscape(run, options);
  }
  BenchReport report;
  report.suite = suite;
  report.rows = run.rows();
  report.summary = run.summary().str();
  if (!options.out_dir.empty()) {
    const std::string csv = run.output(suite + ".csv");
    write_file_atomically(csv, bench_csv(report.rows));
    const std::string md = run.output(suite + "-summary.md");
    write_file_atomically(md, report.summary);
  }
  report.files = run.files();
  return report;
}

}  // namespace thicket::hybrid
