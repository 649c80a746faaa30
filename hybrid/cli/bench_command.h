#pragma once
#include "hybrid/cli/command.h"
namespace thicket::hybrid::cli {
// thicket bench SUITE [--out DIR]
Command add_bench_command(CLI::App& parent);
}  // namespace thicket::hybrid::cli
