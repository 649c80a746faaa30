#pragma once
#include "hybrid/cli/command.h"
namespace thicket::hybrid::cli {
// thicket slurm SCENE -o OUT_PATTERN --frames A:B [--tiles N] [--cache-dir DIR] [--partition P]
// --print: the Slurm batch scripts of a shot (a prepare job, a job array of one task per frame
// and tile, an assemble job array of one task per frame) and the sbatch lines that chain them.
Command add_slurm_command(CLI::App& parent);
}  // namespace thicket::hybrid::cli
