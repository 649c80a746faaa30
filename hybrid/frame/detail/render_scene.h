// internal (not installed): the conversion of simplified geometry to the renderer's scene,
// where data crosses from hybrid's SimplifiedPart (plain arrays) into render's meshes, quads
// and curve sets, once.
#pragma once

#include <cstddef>

#include "hybrid/frame/planner.h"
#include "hybrid/frame/prepared_object.h"
#include "hybrid/io/simplified_part.h"
#include "render/instance.h"
#include "render/mesh.h"

namespace thicket::hybrid {

// Moves `part` into `scene` (the frame's top level) or `prototype` (an instance's copy): an
// aggregate part whose triangles pair up into leaf quads as Embree quads (the same image with
// half the primitives), anything else as triangles, and its curves as a flat curve set (uniform
// B-spline segments converted exactly to Bezier ones). Tags the geometry with the object's id
// and its plan's lambda (the EXR lambda channel). Returns the triangles the part stands for and
// adds its curve segments to `curve_segments`. `part` is left empty.
size_t add_part(render::Scene& scene, SimplifiedPart& part, const PreparedObject& object,
                const ObjectPlan& plan, size_t& curve_segments);
size_t add_part(render::Prototype& prototype, SimplifiedPart& part, const PreparedObject& object,
                const ObjectPlan& plan, size_t& curve_segments);

}  // namespace thicket::hybrid
