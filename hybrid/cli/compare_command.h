#pragma once
#include "hybrid/cli/command.h"
namespace thicket::hybrid::cli {
// thicket compare A B [--json] [--heatmap OUT.png] [--region x0,y0,x1,y1]
Command add_compare_command(CLI::App& parent);
}  // namespace thicket::hybrid::cli
