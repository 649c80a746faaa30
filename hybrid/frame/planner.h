// The per-frame planner: for each object, what this frame needs of it, and why.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "hybrid/frame/box.h"
#include "hybrid/frame/prepared_object.h"
#include "stochastic/patches.h"
#include "render/camera.h"
#include "render/instance.h"
#include "render/thin_lens_camera.h"

namespace thicket::hybrid {

// Where an axis-aligned box lands on screen.
struct ScreenFootprint {
  bool in_front = true;   // all corners in front of the camera
  bool on_screen = true;  // the projected rectangle overlaps the image
  // The projected rectangle in pixels; 1e30 when the box straddles the eye plane; for a box
  // wholly behind the camera, the size it would have at the same distance in front.
  double width = 0, height = 0;
  double size() const { return width > height ? width : height; }  // B, in pixels
  double area() const { return width * height; }
};
ScreenFootprint screen_footprint(const render::PinholeCamera& camera, const Box& box);

struct AggregatePlan {
  double B = 0;       // bounding-box size on screen, pixels
  double B0 = 0;      // size where an element is about a pixel: max extent / element size
  double b = 0;       // B / B0
  // The elements' pixels relative to b = 1 (stochastic::footprint_size of b and length_ratio,
  // the elements' length over their size): Eq 2 and Eq 23 take it in place of b.
  double footprint = 0;
  double length_ratio = 0;
  double lambda = 1;  // Eq 1-2
  double alpha = 1;   // Eq 23
  double k1 = 1, k_max = 1;
  double blur = 0;         // motion and defocus blur over the element's screen size
  double lambda_blur = 1;  // section 3.1, from `blur` (1 without a blurring camera)
  size_t elements = 0, elements_read = 0, elements_rendered = 0;
  // The occluder set shadow and sky rays see (SimplificationSettings::occluders): its elements
  // (read from the far end of the priority order; planned: those it will read, a bound for the
  // memory estimate; simplified: those rendered) and the share of secondary rays that see it
  // instead of the kept elements (stochastic::occluder_level, in whole render::kSecondarySlots;
  // element-weighted over patches).
  size_t occluder_elements = 0;
  double occluder_weight = 0;
  // SimplificationSettings::visibility_correction applies: the kept triangle elements' escaping
  // secondary rays carry the asset's escape weights at this plan's lambda (escape_calibration.h).
  bool visibility_corrected = false;
  // Measured on the rendered frame (render_frame; 0 until then): the pixels that show the
  // aggregate (render::Image::object_id is its plan's id), and the kept elements per such pixel,
  // elements_rendered / covered_pixels (0 when no pixel shows it).
  size_t covered_pixels = 0;
  double elements_per_pixel = 0;
  // Instances (render_frame): the shared copies the instance is drawn with, the level at or
  // above its lambda first, each with the share of the camera paths that see it (one copy seen
  // by every path, or two, hybrid/frame/frame_plan.h LevelChange). A static export writes the
  // first.
  struct SharedLevel {
    double lambda = 1;
    double paths = 1;
    size_t elements_rendered = 0;
  };
  std::vector<SharedLevel> shared_levels;
  // Objects grown in patches (PreparedObject::patch_offsets) with SimplificationSettings::
  // patches: each patch's lambda and alpha (empty patches keep {1, 1}); lambda above is then the
  // element-weighted mean and elements_read the sum over patches.
  std::vector<stochastic::PatchLevel> patches;
  double patch_lambda_min = 1, patch_lambda_max = 1;
  // The patches' lambda is blended across their borders (PreparedObject::patch_blend); each
  // patch then reads up to its largest neighbour's lambda.
  bool patch_blend = false;
  bool simplified = false;
  std::string decision;
};

struct MeshPlan {
  double screen_area = 0;  // pixels
  size_t faces = 0, face_budget = 0, faces_rendered = 0;
  bool decimated = false;
  std::string decision;
};

struct ObjectPlan {
  uint32_t id = 0;
  std::string name;
  bool on_screen = true;
  bool skipped = false;  // off screen and casting no shadow into the view: nothing is rendered
  std::string decision;  // for the object as a whole, when it is not rendered
  std::optional<AggregatePlan> aggregate;
  std::optional<MeshPlan> mesh;
};

// Where shadows fall: toward -sun_direction, at most `reach` scene units (the scene's extent).
struct ShadowQuery {
  render::Vec3f sun_direction{0, 1, 0};
  float reach = 0;
};

// Decides lambda, alpha and the mesh budget; does no geometry work. An object off screen is
// kept, planned by its own size, when its shadow can fall into the view (its bounding box swept
// toward the ground along the sun's direction, over `reach`, overlaps the view); otherwise it is
// skipped. Without a ShadowQuery, off-screen objects are always kept.
// With a thin-lens camera (`lens`, whose pinhole is `camera`), its motion blur and circle of
// confusion at the aggregate's centre give lambda_blur, which multiplies lambda (Eq 1).
// With an instance's `transform`, the object is planned where the instance places it: its boxes
// moved by the transform (the box around the moved corners) and its element size scaled by
// the transform's length scale (the cube root of its determinant).
// Object motion enters the motion blur: each box centre moves from where it is at frame time 0
// to where `transform_end` (an instance's placement at frame time 1) or, for an object planned
// in place, PreparedObject::motion puts it, so a spinning object's patches far from the axis
// blur more (and keep fewer elements) than those near it.
ObjectPlan plan_object(const PreparedObject& object, const render::PinholeCamera& camera,
                       const SimplificationSettings& settings, int samples_per_pixel,
                       const ShadowQuery* shadows = nullptr,
                       const render::ThinLensCamera* lens = nullptr,
                       const render::Transform3x4* transform = nullptr,
                       const render::Transform3x4* transform_end = nullptr);

}  // namespace thicket::hybrid
