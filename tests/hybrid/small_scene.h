// The demo scene scaled down for fast pipeline tests: a 4,000-leaf plant, a coarse rock and
// terrain, a 48 x 36 image.
#pragma once

#include "bench/demo.h"

namespace thicket::test {

inline hybrid::SceneDescription small_demo_scene(double distance) {
  hybrid::SceneDescription s = bench::demo_scene(distance);
  s.camera.width = 48;
  s.camera.height = 36;
  s.render.samples_per_axis = 2;
  s.objects[0].get<hybrid::SagebrushSettings>()->leaves = 4000;
  s.objects[1].get<hybrid::RockSettings>()->segments = 64;
  s.objects[1].get<hybrid::RockSettings>()->rings = 32;
  s.objects[2].get<hybrid::TerrainSettings>()->resolution = 48;
  return s;
}

}  // namespace thicket::test
