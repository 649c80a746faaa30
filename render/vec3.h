// The one vector type of render/'s plain-data API: three floats, world space.
#pragma once

#include <array>

namespace thicket::render {

using Vec3f = std::array<float, 3>;

}  // namespace thicket::render
