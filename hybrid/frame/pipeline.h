// One frame, end to end: plan every object, simplify what needs it, render the result.
#pragma once

#include <vector>

#include "hybrid/frame/frame_plan.h"
#include "hybrid/frame/planner.h"
#include "hybrid/frame/prepared_object.h"
#include "hybrid/frame/scene.h"
#include "render/image.h"
#include "render/renderer.h"

namespace thicket::hybrid {

struct FrameResult {
  render::Image image;
  render::RenderStats render_stats;
  std::vector<ObjectPlan> plans;
  double simplify_seconds = 0;   // planning, stochastic simplification, cached mesh levels
  double plan_seconds = 0;       // of which planning (plan_frame)
  double new_level_seconds = 0;  // recording progressive meshes (once per asset, then cached)
  size_t triangles = 0;         // triangles handed to the renderer
  size_t curve_segments = 0;    // curve segments handed to the renderer (hair, grass)
  size_t stochastic_objects = 0;  // objects that went through stochastic::simplify
  size_t decimated_objects = 0;   // objects rendered from a decimated level
  size_t scene_bytes = 0;       // geometry buffers + Embree's peak: the frame's own memory
  double detail_scale = 1.0;    // < 1 when a memory budget reduced the detail
  // Scene instances (SceneDescription::instances): how many were traced, and how many distinct
  // simplified copies they shared (one per object and level). `triangles` counts each copy once.
  size_t instances = 0, instance_copies = 0;
  size_t instance_copy_elements = 0;  // aggregate elements kept in those copies, each copy once
};

// Renders the scene as plan_frame plans it for scene.camera (the same arguments, the same
// throws), simplifying each object and each shared instance copy as planned. Plans follow the
// objects' order in FrameResult::plans, then the instances' (ids from objects.size() on);
// `objects` must then be prepare_scene(scene)'s, one per scene object. Progressive meshes are
// recorded into `objects` when first needed: one frame at a time per `objects`.
// `device`: an Embree device kept across the frames of an animation (render/device.h), or null.
FrameResult render_frame(std::vector<PreparedObject>& objects, const SceneDescription& scene,
                         bool simplify, size_t max_bytes = 0, render::Device* device = nullptr);

}  // namespace thicket::hybrid
