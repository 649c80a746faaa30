#pragma once
#include "hybrid/cli/command.h"
namespace thicket::hybrid::cli {
// thicket pack [IN] -o FILE [--order random|stratified] [--seed S] [--chunk C]
//              [--generator sagebrush --leaves N]
// Packs an aggregate asset into a priority-ordered element file (stochastic/element_file.h):
// IN is an OBJ or OFF element soup (its aggregate detail is packed), or --generator makes one.
Command add_pack_command(CLI::App& parent);
}  // namespace thicket::hybrid::cli
