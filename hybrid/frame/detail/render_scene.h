// internal (not installed): the conversion of simplified geometry to the renderer's scene,
// where data crosses from hybrid's SimplifiedPart (plain arrays) into render's meshes, quads
// and curve sets, once.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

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

// Curve elements as the renderer's flat curves: linear and Bezier control points moved as
// stochastic holds them, (x, y, z, radius); a uniform cubic B-spline segment converted exactly to
// the Bezier segment with control points (P0 + 4 P1 + P2) / 6, (2 P1 + P2) / 3, (P1 + 2 P2) / 3,
// (P1 + 4 P2 + P3) / 6 (radius included), consecutive segments of a curve sharing their joint.
render::CurveSet render_curves(stochastic::CurveBasis basis, std::vector<float>&& points,
                               std::vector<uint32_t>&& indices);

}  // namespace thicket::hybrid
