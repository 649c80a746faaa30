#pragma once
#include "hybrid/cli/command.h"
namespace thicket::hybrid::cli {
// thicket assemble -o FRAME TILE... : joins the EXR tiles of `thicket render --tile/--region`
// into their frame (.exr with every channel, .png, or any format render -o writes).
Command add_assemble_command(CLI::App& parent);
}  // namespace thicket::hybrid::cli
