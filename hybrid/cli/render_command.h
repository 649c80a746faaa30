#pragma once
#include "hybrid/cli/command.h"
namespace thicket::hybrid::cli {
// thicket render SCENE -o OUT [--no-simplify] [--spp N] [--seed S] [--threads T] [--stats FILE]
Command add_render_command(CLI::App& parent);
}  // namespace thicket::hybrid::cli
