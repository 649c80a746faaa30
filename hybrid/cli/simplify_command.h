#pragma once
#include "hybrid/cli/command.h"
namespace thicket::hybrid::cli {
// thicket simplify MESH -o OUT.(ply|obj|off) [--faces N | --error E] [--lambda L]
// thicket simplify SCENE.json --frame F -o DIR [--no-simplify]
Command add_simplify_command(CLI::App& parent);
}  // namespace thicket::hybrid::cli
