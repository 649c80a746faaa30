// Where thicket keeps what it computes once per asset and reuses across runs (progressive
// meshes, .thkpm). One folder for every asset, never beside the assets: an asset folder may be
// read-only, shared or under version control. Files are named by the fingerprint of what they
// were computed from (the mesh's arrays and the recording settings), so generated meshes are
// cached by what their generator parameters produce, two assets never collide, and two
// processes preparing the same asset at once write the same bytes under the same name (each
// writes a temporary file and renames it into place).
#pragma once

#include <string>

#include "meshlod/mesh.h"
#include "meshlod/progressive_mesh.h"

namespace thicket::hybrid {

// $THICKET_CACHE_DIR if set (empty: no cache), else $XDG_CACHE_HOME/thicket, else
// $HOME/.cache/thicket, else "" (no cache).
std::string default_cache_folder();

// Creates the folder if needed and checks that files can be made in it. Returns the folder, or
// "" when it cannot be used; that is said once per folder (hybrid/diagnostics.h), with the
// reason and what it costs, never silently turned into a rebuild on every run.
std::string usable_cache_folder(const std::string& folder);

// The cache file of the progressive mesh of `mesh` recorded with `settings`, in `folder`.
std::string progressive_cache_file(const std::string& folder, const meshlod::Mesh& mesh,
                                   const meshlod::ProgressiveSettings& settings);

}  // namespace thicket::hybrid
