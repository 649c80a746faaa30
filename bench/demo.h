// The built-in demo: the 320,000-leaf plant beside a 200,000-face terrain, seen from near to far,
// rendered simplified and unsimplified.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "hybrid/frame/scene.h"

namespace thicket::bench {

// The demo scene with the camera at `distance` from the plant (scene units; the plant is 1 tall).
hybrid::SceneDescription demo_scene(double distance);

// Distances the demo visits, near (no simplification) to far.
std::vector<double> demo_distances();

// Renders every distance simplified and unsimplified into out_dir (PNG images, side-by-side
// comparisons, demo.json, demo-table.md, stats JSON), printing the table to `log`.
// Returns 0 on success.
int run_demo(const std::string& out_dir, std::ostream& log);

}  // namespace thicket::bench
