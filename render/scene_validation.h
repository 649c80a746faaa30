// internal: the checks render() makes on its arguments before building anything. Not part of the
// public API.
#pragma once

#include "render/lighting.h"
#include "render/mesh.h"
#include "render/renderer.h"
#include "render/thin_lens_camera.h"

namespace thicket::render::detail {

// Throws std::invalid_argument ("render: ..." naming the geometry and the field) if the scene,
// camera, lighting or settings are invalid.
void validate(const Scene& scene, const ThinLensCamera& lens, const Lighting& lighting,
              const RenderSettings& settings);

}  // namespace thicket::render::detail
