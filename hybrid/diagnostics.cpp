#include "hybrid/diagnostics.h"

#include <unistd.h>

#include <condition_variable>
#include <cstdio>
#include <iostream>
#include <mutex>
#include <set>
#include <thread>

namespace thicket::hybrid {
namespace {

std::mutex g_mutex;  // guards the sink's output and the once-keys
Verbosity g_verbosity = Verbosity::normal;
std::function<void(const std::string&)> g_sink;
std::set<std::string> g_once;

void say(const std::string& line) {
  std::lock_guard<std::mutex> lock(g_mutex);
  if (g_sink) {
    g_sink(line);
  } else {
    std::cerr << "thicket: " << line << "\n" << std::flush;
  }
}

bool on_terminal() { return ::isatty(STDERR_FILENO) == 1; }

std::string seconds_text(double s) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f s", s);
  return text;
}

}  // namespace

void set_verbosity(Verbosity verbosity) { g_verbosity = verbosity; }
Verbosity verbosity() { return g_verbosity; }

void set_diagnostics_sink(std::function<void(const std::string& line)> sink) {
  std::lock_guard<std::mutex> lock(g_mutex);
  g_sink = std::move(sink);
}

void note(const std::string& text) {
  if (g_verbosity != Verbosity::quiet) say("note: " + text);
}

void note_once(const std::string& key, const std::string& text) {
  {
    std::lock_guard<std::mutex> lock(g_mutex);
    if (!g_once.insert(key).second) return;
  }
  note(text);
}

void detail(const std::string& text) {
  if (g_verbosity == Verbosity::verbose) say(text);
}

// A thread that waits one second for the step to end and, if it has not, says it is running.
struct ProgressStep::Watch {
  std::mutex mutex;
  std::condition_variable done_signal;
  bool done = false;
  bool announced = false;
  std::thread thread;

  explicit Watch(const std::string& what) {
    thread = std::thread([this, what] {
      std::unique_lock<std::mutex> lock(mutex);
      if (done_signal.wait_for(lock, std::chrono::seconds(1), [this] { return done; })) return;
      announced = true;
      lock.unlock();
      say(what + " ...");
    });
  }
  // Returns whether the running line was printed.
  bool finish() {
    {
      std::lock_guard<std::mutex> lock(mutex);
      done = true;
    }
    done_signal.notify_one();
    thread.join();
    return announced;
  }
};

ProgressStep::ProgressStep(std::string what)
    : what_(std::move(what)), start_(std::chrono::steady_clock::now()) {
  if (g_verbosity == Verbosity::verbose) {
    say(what_ + " ...");
  } else if (g_verbosity == Verbosity::normal && on_terminal()) {
    watch_ = new Watch(what_);
  }
}

ProgressStep::~ProgressStep() {
  const bool announced = watch_ != nullptr && watch_->finish();
  delete watch_;
  if (g_verbosity == Verbosity::verbose || announced) {
    say(what_ + ": " + seconds_text(seconds()));
  }
}

double ProgressStep::seconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

}  // namespace thicket::hybrid
