#include "render/progress.h"

#include <unistd.h>

#include <cstdio>

namespace thicket::render::detail {
namespace {

constexpr double kDelaySeconds = 1.0;   // shorter renders print nothing
constexpr double kRedrawSeconds = 0.1;  // faster redraws only cost terminal time
constexpr int kBarWidth = 40;

double seconds(std::chrono::steady_clock::duration d) {
  return std::chrono::duration<double>(d).count();
}

}  // namespace

ProgressBar::ProgressBar(size_t total, bool enabled)
    : total_(total),
      enabled_(enabled && total > 0 && ::isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

ProgressBar::~ProgressBar() {
  if (!drawn_) return;
  draw(done_.load());
  std::fputc('\n', stderr);
}

void ProgressBar::advance(size_t n) {
  const size_t done = done_.fetch_add(n) + n;
  if (!enabled_) return;
  std::unique_lock<std::mutex> lock(mutex_, std::try_to_lock);
  if (!lock.owns_lock()) return;
  const auto now = std::chrono::steady_clock::now();
  if (seconds(now - start_) < kDelaySeconds || seconds(now - last_draw_) < kRedrawSeconds) return;
  last_draw_ = now;
  draw(done);
}

void ProgressBar::draw(size_t done) {
  const double fraction = static_cast<double>(done) / static_cast<double>(total_);
  const double elapsed = seconds(std::chrono::steady_clock::now() - start_);
  const int filled = static_cast<int>(fraction * kBarWidth);
  char bar[kBarWidth + 1];
  for (int i = 0; i < kBarWidth; ++i) bar[i] = i < filled ? '#' : '.';
  bar[kBarWidth] = '\0';
  const double remaining = fraction > 0 ? elapsed * (1.0 - fraction) / fraction : 0.0;
  std::fprintf(stderr, "\rrender [%s] %5.1f%%  %.1f s, %.1f s left ", bar, 100.0 * fraction,
               elapsed, remaining);
  std::fflush(stderr);
  drawn_ = true;
}

}  // namespace thicket::render::detail
