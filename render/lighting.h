// The lighting model of first light: one distant sun plus a uniform sky, both seen through
// visibility rays. Radiometric units are arbitrary but consistent (radiance = irradiance / sr).
#pragma once

#include "render/vec3.h"

namespace thicket::render {

struct Lighting {
  Vec3f sun_direction{0.3f, 1.f, 0.2f};    // towards the sun; normalised internally
  Vec3f sun_irradiance{3.f, 3.f, 3.f};     // irradiance on a surface facing the sun
  Vec3f sky_radiance{0.3f, 0.35f, 0.45f};  // uniform sky radiance; also the background seen by
                                           // camera rays that miss
};

}  // namespace thicket::render
