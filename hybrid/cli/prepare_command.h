#pragma once
#include <string>

#include "hybrid/cli/command.h"
#include "hybrid/frame/prepared_object.h"
namespace thicket::hybrid::cli {
// thicket prepare SCENE [--cache-dir DIR] [--set KEY.PATH=VALUE ...]: the per-asset work of a
// render done once, into the cache folder, so that render tasks sharing it (the frames and tiles
// of a shot) only read it.
Command add_prepare_command(CLI::App& parent);

// How thicket render imports a scene, which thicket prepare shares: progressive meshes are cached
// under the fingerprint of the mesh as imported, so any difference would be a cache miss.
PrepareOptions rendering_prepare_options(const std::string& cache_folder);
}  // namespace thicket::hybrid::cli
