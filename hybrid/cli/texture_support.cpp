#include "hybrid/cli/texture_support.h"

namespace thicket::hybrid::cli {

// thicket-engine links OpenImageIO: every texture is read where the renderer needs it.
void require_texture_support(const std::vector<PreparedObject>& /*objects*/) {}

}  // namespace thicket::hybrid::cli
