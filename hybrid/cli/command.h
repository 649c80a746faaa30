// One `thicket` subcommand: its CLI11 sub-app (options bound to state the command owns) and the
// function that runs it once parsing succeeded. Exit codes: 0 success, 2 bad input (throw
// InputError), 1 other failures (throw anything else).
#pragma once

#include <CLI/CLI.hpp>
#include <exception>
#include <functional>
#include <iostream>

#include "hybrid/input_error.h"

namespace thicket::hybrid::cli {

struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

// Runs a parsed command with the exit codes above: InputError and any other exception are
// reported on stderr as "thicket: <what>" and give 2 and 1.
inline int run_reporting_errors(const Command& command) {
  try {
    return command.run();
  } catch (const InputError& e) {
    std::cerr << "thicket: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "thicket: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace thicket::hybrid::cli
