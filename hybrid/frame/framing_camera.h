// The camera of a scene that has none: it frames everything the scene renders, so a mesh opened
// without a scene-file camera shows its shape instead of one flat colour from (0, 0, 5).
#pragma once

#include <vector>

#include "hybrid/frame/box.h"
#include "hybrid/frame/prepared_object.h"
#include "hybrid/frame/scene.h"

namespace thicket::hybrid {

// The world bounds of what the scene renders: every object that no instance names, and every
// instance (its prototype's bounds moved by its transform). Box::empty() for nothing.
Box rendered_bounds(const std::vector<PreparedObject>& objects, const SceneDescription& scene);

// A camera looking at the centre of `bounds` from the front, a little above and to the right (a
// three-quarter view, so boxes show three faces), at the nearest distance where all eight
// corners of the box project inside the image with 5 % to spare; keeps `camera`'s size and field
// of view.
render::PinholeCamera framing_camera(const Box& bounds, render::PinholeCamera camera);

}  // namespace thicket::hybrid
