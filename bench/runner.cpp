// The runner every suite measures with (bench/runner.h), the process's peak resident memory and
// the suites' CSV (bench/bench.h).

#include "bench/runner.h"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>

#include "render/compare.h"
#include "stochastic/element_file.h"

namespace thicket::bench {
using namespace hybrid;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

double megabytes(size_t bytes) { return static_cast<double>(bytes) / (1024.0 * 1024.0); }

std::string format(const char* fmt, double value) {
  char text[64];
  std::snprintf(text, sizeof text, fmt, value);
  return text;
}

namespace {

// Linux resets VmHWM to the current RSS when "5" is written to /proc/self/clear_refs (since
// 4.0); false where that is not allowed, and the peak then covers the whole process.
bool reset_peak_rss() {
  std::ofstream file("/proc/self/clear_refs");
  if (!file) return false;
  file << "5";
  file.flush();
  return static_cast<bool>(file);
}

}  // namespace

Packs::Packs(const std::string& tag) {
  dir_ = std::filesystem::temp_directory_path() /
         ("thicket-bench-" + std::to_string(::getpid()) + "-" + tag);
  std::filesystem::create_directories(dir_);
}

Packs::~Packs() {
  std::error_code ignored;
  std::filesystem::remove_all(dir_, ignored);
}

void Packs::add(const PreparedObject& o) {
  if (!o.has_aggregate()) return;
  const std::string path = (dir_ / ("object-" + std::to_string(o.id) + ".thkel")).string();
  stochastic::ElementFileSettings settings;
  settings.order = stochastic::PriorityOrderKind::random;
  stochastic::write_element_file(path, o.aggregate, o.statistics, settings);
  paths_[o.id] = path;
}

namespace {
std::optional<render::BvhQuality> measured_bvh_quality;  // measure_with_bvh_quality's
}  // namespace

void measure_with_bvh_quality(std::optional<render::BvhQuality> quality) {
  measured_bvh_quality = quality;
}

Measured measure(std::vector<PreparedObject>& objects, const SceneDescription& described,
                 bool simplify, const Packs* packs, int repeats) {
  SceneDescription with_quality;
  if (measured_bvh_quality) {
    with_quality = described;
    with_quality.render.bvh_quality = *measured_bvh_quality;
  }
  const SceneDescription& scene = measured_bvh_quality ? with_quality : described;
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

std::vector<uint8_t> object_mask(const render::Image& a, const render::Image& b,
                                 const std::set<uint32_t>& ids) {
  std::vector<uint8_t> mask(a.object_id.size());
  for (size_t i = 0; i < mask.size(); ++i) {
    mask[i] = ids.count(a.object_id[i]) || ids.count(b.object_id[i]);
  }
  return mask;
}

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

BenchRow& Runner::add(const std::string& scene, const std::string& setting, int frame,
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

Timed prepare_timed(const SceneDescription& scene) {
  const auto start = Clock::now();
  Timed t;
  PrepareOptions render;  // as thicket render prepares: no texture coordinates
  render.texcoords = false;
  t.objects = prepare_scene(scene, render);
  t.seconds = seconds_since(start);
  return t;
}

std::string frame_shares(const BenchRow& r) {
  const double total = r.frame_seconds();
  const double share = total > 0 ? 100.0 / total : 0.0;
  char text[200];
  std::snprintf(text, sizeof text,
                "load %.1f %%, simplify %.1f %%, build %.1f %%, trace %.1f %% of %.3f s",
                share * r.load_seconds, share * r.simplify_seconds, share * r.build_seconds,
                share * r.trace_seconds, total);
  return text;
}

const BenchRow* find_row(const std::vector<BenchRow>& rows, const std::string& scene,
                         const std::string& setting, int frame) {
  for (const BenchRow& r : rows) {
    if (r.scene == scene && r.setting == setting && r.frame == frame) return &r;
  }
  return nullptr;
}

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

std::string bench_csv(const std::vector<BenchRow>& rows) {
  std::ostringstream out;
  out << "suite,scene,setting,frame,distance,b,lambda,alpha,h,transition,prepare_s,load_s,"
         "simplify_s,new_level_s,build_s,trace_s,frame_s,load_bytes,geometry_bytes,"
         "embree_peak_bytes,scene_bytes,peak_rss_bytes,peak_rss_per_frame,elements,"
         "elements_read,elements_rendered,faces_rendered,object_pixels,rmse,ssim,rmse_image,"
         "ssim_image,mean_r,mean_g,mean_b,std_r,std_g,std_b,ref_mean_r,ref_mean_g,ref_mean_b,"
         "ref_std_r,ref_std_g,ref_std_b,frame_difference,popping_pixels,plan_s\n";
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
    out << ',' << r.popping_pixels << ',';
    num(r.plan_seconds);
    out << '\n';
  }
  return out.str();
}

}  // namespace thicket::bench
