// Whether the program running a render reads textures: thicket-engine does (OpenImageIO);
// thicket-render (hybrid/lean/render_main.cpp), which renders the parts of frames without
// OpenImageIO's libraries, does not, and hands a textured scene's run to thicket-engine.
#pragma once

#include <vector>

#include "hybrid/frame/prepared_object.h"

namespace thicket::hybrid::cli {

// Called by `thicket render` once the scene's objects are prepared, before any frame is
// rendered or any output written: returns in thicket-engine; in thicket-render, executes
// thicket-engine with the same arguments when some object is textured.
void require_texture_support(const std::vector<PreparedObject>& objects);

}  // namespace thicket::hybrid::cli
