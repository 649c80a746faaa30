#pragma once
#include "hybrid/cli/command.h"
namespace thicket::hybrid::cli {
// thicket scene SCENE [--resolved] | thicket scene --schema | thicket scene --markdown
Command add_scene_command(CLI::App& parent);
}  // namespace thicket::hybrid::cli
