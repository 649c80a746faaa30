// Internal to thicket_bench (not installed): what every suite measures with. A frame rendered a
// few times and the fastest kept, the element-file load of its prefixes, the process's peak
// resident memory; the masks and luminance statistics of an object's pixels; and the Runner,
// which turns measured frames into BenchRows, prints progress and names the output files.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "bench/bench.h"
#include "hybrid/frame/pipeline.h"
#include "hybrid/frame/prepared_object.h"
#include "render/image.h"

namespace thicket::bench {

using Clock = std::chrono::steady_clock;
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double seconds_since(Clock::time_point start);
double megabytes(size_t bytes);
// snprintf of one value into a string (64 characters at most).
std::string format(const char* fmt, double value);

// Every aggregate of a scene packed into a priority-ordered element file, so a frame's load is
// what a renderer streaming its assets would read. Removed with the runner.
class Packs {
 public:
  explicit Packs(const std::string& tag);
  ~Packs();
  Packs(const Packs&) = delete;
  Packs& operator=(const Packs&) = delete;

  void add(const hybrid::PreparedObject& o);
  const std::string* path(uint32_t id) const {
    const auto it = paths_.find(id);
    return it == paths_.end() ? nullptr : &it->second;
  }

 private:
  std::filesystem::path dir_;
  std::map<uint32_t, std::string> paths_;
};

struct Measured {
  hybrid::FrameResult frame;
  double load_seconds = 0;
  size_t load_bytes = 0;
  size_t peak_rss = 0;
  bool peak_rss_per_frame = false;
};

// The build every measure() renders with, in place of its scene's render.bvh_quality (none: the
// scene's own). run_bench sets it from BenchOptions::bvh_quality for the suite it runs, so that
// every suite's frames can be measured at one build without each suite passing it along.
void measure_with_bvh_quality(std::optional<render::BvhQuality> quality);

// Renders the frame `repeats` times and keeps the fastest (the images are identical: renders
// are deterministic): on a shared machine the minimum is the time least disturbed by others.
// With packs, also times a fresh open and prefix read of each aggregate's element file.
Measured measure(std::vector<hybrid::PreparedObject>& objects,
                 const hybrid::SceneDescription& scene, bool simplify, const Packs* packs,
                 int repeats = 1);

// Pixels showing any of `ids` in either image.
std::vector<uint8_t> object_mask(const render::Image& a, const render::Image& b,
                                 const std::set<uint32_t>& ids);

struct LumaStats {
  double mean = kNaN, stddev = kNaN;
  size_t pixels = 0;
};
// Rec. 709 luminance Y = 0.2126 R + 0.7152 G + 0.0722 B (as render/compare.h's SSIM), population
// standard deviation, over the masked pixels.
LumaStats luma_stats(const render::Image& image, const std::vector<uint8_t>& mask);

// The rows of one suite, its progress lines, summary and output files.
class Runner {
 public:
  Runner(std::string suite, const BenchOptions& options)
      : suite_(std::move(suite)), options_(options), start_(Clock::now()) {}

  // The row of `m` compared with `reference` over the pixels of `ids` (reference null: no
  // comparison, error fields NaN). b, lambda and alpha are those of the first object in `ids`.
  BenchRow& add(const std::string& scene, const std::string& setting, int frame,
                double distance, const hybrid::SceneDescription& s, const Measured& m,
                const hybrid::FrameResult* reference, const std::set<uint32_t>& ids,
                double prepare_seconds);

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
  const BenchOptions& options() const { return options_; }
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
  std::vector<hybrid::PreparedObject> objects;
  double seconds = 0;
};
// The scene prepared as `thicket render` prepares it (no texture coordinates), timed.
Timed prepare_timed(const hybrid::SceneDescription& scene);

// Where a frame's time goes, as its summary prints it: "load 1.0 %, simplify 0.7 %, build 2.3 %,
// trace 96.1 % of 0.094 s" (the shares of frame_seconds()).
std::string frame_shares(const BenchRow& row);

// The row of (scene, setting, frame), or null.
const BenchRow* find_row(const std::vector<BenchRow>& rows, const std::string& scene,
                         const std::string& setting, int frame);

}  // namespace thicket::bench
