// One frame, end to end: plan every object, simplify what needs it, render the result.
#pragma once

#include <vector>

#include <nlohmann/json.hpp>

#include "hybrid/planner.h"
#include "hybrid/prepared_object.h"
#include "hybrid/scene.h"
#include "render/image.h"
#include "render/renderer.h"

namespace thicket::hybrid {

struct FrameResult {
  render::Image image;
  render::RenderStats render_stats;
  std::vector<ObjectPlan> plans;
  double simplify_seconds = 0;   // planning, stochastic simplification, cached mesh levels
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
};

// Renders the scene as planned for its camera. Instances are planned one by one (plans follow
// the objects' in FrameResult::plans, with ids from objects.size() on) and share simplified
// copies by level; `objects` must then be prepare_scene(scene)'s, one per scene object. With simplify = false every object is rendered
// whole (the reference). Progressive meshes are recorded into `objects` when first needed.
// max_bytes > 0 is a memory budget for the frame's geometry and BVH: when the plan would need
// more, every lambda and mesh budget is scaled down (FrameResult::detail_scale) until it fits;
// when even the coarsest plan does not fit, throws InputError saying how much it needs.
FrameResult render_frame(std::vector<PreparedObject>& objects, const SceneDescription& scene,
                         bool simplify, size_t max_bytes = 0);

// The memory a frame planned this way will take: geometry buffers and Embree's BVH, from the
// triangles each plan keeps (kBytesPerTriangle, measured on the demo scene with margin).
inline constexpr double kBytesPerTriangle = 160.0;
size_t estimate_frame_bytes(const std::vector<PreparedObject>& objects,
                            const std::vector<ObjectPlan>& plans);

// The stats file's content: settings, per-object decisions and the renderer's numbers.
nlohmann::json to_json(const FrameResult& frame);

}  // namespace thicket::hybrid
