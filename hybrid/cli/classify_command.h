#pragma once
#include "hybrid/cli/command.h"
namespace thicket::hybrid::cli {
// thicket classify MESH [--json]
Command add_classify_command(CLI::App& parent);
}  // namespace thicket::hybrid::cli
