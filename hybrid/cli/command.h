// One `thicket` subcommand: its CLI11 sub-app (options bound to state the command owns) and the
// function that runs it once parsing succeeded. Exit codes: 0 success, 2 bad input (throw
// InputError), 1 other failures (throw anything else).
#pragma once

#include <CLI/CLI.hpp>

#include <functional>

namespace thicket::hybrid::cli {

struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

}  // namespace thicket::hybrid::cli
