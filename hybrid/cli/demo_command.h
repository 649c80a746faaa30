#pragma once
#include "hybrid/cli/command.h"
namespace thicket::hybrid::cli {
// thicket demo [--out DIR]
Command add_demo_command(CLI::App& parent);
}  // namespace thicket::hybrid::cli
