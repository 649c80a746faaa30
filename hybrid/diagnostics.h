// What thicket says on stderr besides errors: notes (a flag or key that has no effect, a budget
// that lowered the detail, a cache that cannot be written), progress of slow steps, and the
// verbosity that chooses among them. The library says it through here, so a program that links
// thicket decides where it goes (set_diagnostics_sink) and how much (set_verbosity); the CLI's
// --quiet and --verbose set the verbosity.
#pragma once

#include <chrono>
#include <functional>
#include <string>

namespace thicket::hybrid {

enum class Verbosity {
  quiet,    // errors only (they are exceptions, not diagnostics)
  normal,   // notes, and progress of steps that take more than a second on a terminal
  verbose,  // also every step's start and time, terminal or not
};

void set_verbosity(Verbosity verbosity);
Verbosity verbosity();

// Where diagnostics go: one line at a time, without its newline (default: std::cerr with
// "thicket: " in front). Not thread-safe to change while a step runs.
void set_diagnostics_sink(std::function<void(const std::string& line)> sink);

// A note for the user: printed unless quiet.
void note(const std::string& text);
// The same, at most once per key in the process (e.g. per cache folder).
void note_once(const std::string& key, const std::string& text);
// Printed only when verbose.
void detail(const std::string& text);

// A slow step, timed from construction to destruction. Verbose: its start and its time are
// printed. Normal: when stderr is a terminal and the step ran longer than a second, its time is
// printed when it ends (and a line when it passes one second, so a long step is never silent).
class ProgressStep {
 public:
  explicit ProgressStep(std::string what);
  ~ProgressStep();
  ProgressStep(const ProgressStep&) = delete;
  ProgressStep& operator=(const ProgressStep&) = delete;
  double seconds() const;

 private:
  std::string what_;
  std::chrono::steady_clock::time_point start_;
  struct Watch;
  Watch* watch_ = nullptr;  // the one-second announcement, when one is due
};

}  // namespace thicket::hybrid
