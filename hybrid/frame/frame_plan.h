// What one frame needs of every object and instance of a scene: the one planning path. `thicket
// render`, `thicket simplify SCENE`, `thicket bench` and library users all plan a frame here, so
// that what is exported is what is rendered.
#pragma once

#include <cstddef>
#include <vector>

#include "hybrid/frame/planner.h"
#include "hybrid/frame/prepared_object.h"
#include "hybrid/frame/scene.h"
#include "render/ray_visibility.h"
#include "render/thin_lens_camera.h"

namespace thicket::hybrid {

// Instances of one object whose plans agree share one simplified copy (one per object and
// level; SimplificationSettings::instance_levels).
struct InstanceGroup {
  size_t object = 0;            // the scene object the copy is made of
  ObjectPlan plan;              // the copy's plan: the member largest on screen, at the shared level
  std::vector<size_t> members;  // indices into FramePlan::instances and scene.instances
  // Parallel to members: the share of camera paths that see this copy at that member's place
  // (everything, or one side of a LevelChange::kBlended pair).
  std::vector<render::PathShare> member_paths;
};

// How an instance whose lambda lies between two shared levels is drawn.
//  kBlended:   placed with both copies, the one above seen by a share w of the camera paths and
//              the one below by 1 - w (render::PathShare), w linear in lambda between the levels,
//              so the kept elements are lambda N on average and a change of level moves a share
//              of the paths (1 / render::kPathSlots at a time), never every element at once.
//              What the renderer draws (no popping in animation).
//  kRoundedUp: one copy per instance, for a static export: the copy the blend draws first (the
//              level above; the level below where the blend gives that every path).
// Instances of aggregates grown in patches (one lambda per patch) are always rounded up: their
// patches change levels one by one, each its own share of the elements.
enum class LevelChange { kBlended, kRoundedUp };

struct FramePlan {
  LevelChange level_change = LevelChange::kBlended;
  int samples_per_pixel = 1;  // k_max of Eq 23
  // The lens and shutter the frame is planned and rendered with; blurring() is null for a
  // still pinhole camera (no lens radius, no open shutter over anything that moves).
  render::ThinLensCamera lens;
  bool blurs = false;
  const render::ThinLensCamera* blurring() const { return blurs ? &lens : nullptr; }
  ShadowQuery shadows;      // the sun, and how far a shadow can reach (the scene's extent)
  double detail_scale = 1;  // < 1 when the memory budget reduced every lambda and mesh budget
  // Per scene object: its settings (its own `simplification` section or the scene's, with
  // `enabled` false when the frame is not simplified and the budget's detail_scale), whether it
  // is a prototype (rendered only through instances), and its plan (prototypes: skipped, with
  // the reason).
  std::vector<SimplificationSettings> settings;
  std::vector<bool> prototype;
  std::vector<ObjectPlan> objects;
  // Per scene instance (ids from objects.size() on), and the copies they share.
  std::vector<ObjectPlan> instances;
  std::vector<InstanceGroup> groups;
};

// Plans the frame of `scene` as seen by scene.camera: merged object settings, thin lens and
// motion blur (lambda_blur), shadows (off-screen objects are kept only when their shadow can
// fall into the view), instance levels, and a memory budget: max_bytes > 0 shrinks every lambda
// and mesh budget until estimate_frame_bytes fits. With simplify = false every object is planned
// whole (the reference). Does no geometry work. Throws InputError when even the coarsest plan
// does not fit max_bytes, std::invalid_argument when a scene with instances does not come with
// one prepared object per scene object.
FramePlan plan_frame(const std::vector<PreparedObject>& objects, const SceneDescription& scene,
                     bool simplify, size_t max_bytes = 0,
                     LevelChange level_change = LevelChange::kBlended);

// The memory a frame planned this way will take: geometry buffers and Embree's BVH, from the
// triangles each plan keeps (kBytesPerTriangle, measured on the demo scene with margin).
inline constexpr double kBytesPerTriangle = 160.0;
size_t estimate_frame_bytes(const std::vector<PreparedObject>& objects,
                            const std::vector<ObjectPlan>& plans);

}  // namespace thicket::hybrid
