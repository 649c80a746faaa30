// Internal to render/: a one-line progress bar for long renders. Drawn on stderr only when stderr
// is a terminal and the work has run for at least a second, so tests, pipes and short renders
// never see it. Thread-safe; it reads only counters, so it can never change an image.
#pragma once

#include <atomic>
#include <chrono>
#include <cstddef>
#include <mutex>

namespace thicket::render::detail {

class ProgressBar {
 public:
  ProgressBar(size_t total, bool enabled);
  ~ProgressBar();  // finishes the line if anything was drawn
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  // Marks n more units done; redraws at most ten times a second (a try_lock: tracing threads
  // never wait for the terminal).
  void advance(size_t n = 1);

 private:
  void draw(size_t done);
  size_t total_;
  bool enabled_, drawn_ = false;
  std::atomic<size_t> done_{0};
  std::mutex mutex_;
  std::chrono::steady_clock::time_point start_, last_draw_;
};

}  // namespace thicket::render::detail
