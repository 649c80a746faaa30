// Everything render() traces, as plain data. The renderer never owns or copies these arrays where
// it can avoid it: Embree reads the vectors in place for the duration of one render() call.
//
// (The file keeps its first name, mesh.h, so existing includes keep working; each kind of
// geometry has its own header.)
#pragma once

#include <vector>

#include "render/curve_set.h"
#include "render/instance.h"
#include "render/quad_mesh.h"
#include "render/triangle_mesh.h"
#include "render/vec3.h"

namespace thicket::render {

// Embree geometry ids follow the order of the arrays: meshes first (mesh i keeps id i), then
// quads, curves and instances. Empty geometry keeps its id free, so ids never shift.
struct Scene {
  std::vector<TriangleMesh> meshes;
  std::vector<QuadMesh> quads;
  std::vector<CurveSet> curves;
  std::vector<Prototype> prototypes;  // only ever traced through instances
  std::vector<Instance> instances;
};

}  // namespace thicket::render
