// The library's main entry point: one imported object, simplified for one camera. The pipeline
// calls it per object and frame; `thicket simplify` and library users call it directly.
#pragma once

#include <vector>

#include "hybrid/frame/planner.h"
#include "hybrid/frame/prepared_object.h"
#include "hybrid/io/simplified_part.h"
#include "render/camera.h"
#include "stochastic/aggregate.h"
#include "stochastic/simplify.h"

namespace thicket::hybrid {

// An aggregate part from simplify()'s output: its triangles, colours, and each triangle's group,
// taken from the elements of `view` that were read.
// `prefix`: simplified read one prefix of `view` (not patch by patch).
SimplifiedPart aggregate_part(stochastic::SimplifiedAggregate simplified,
                              const stochastic::AggregateView& view, bool prefix = true);

struct SimplifiedObject {
  ObjectPlan plan;                   // what was decided, and why
  std::vector<SimplifiedPart> parts; // empty when the plan skipped the object
  // The aggregate's occluder set (SimplificationSettings::occluders, stochastic/occluders.h):
  // geometry only shadow and sky rays see, in place of the kept elements for a share of them
  // (SimplifiedPart::occluder_slots). Not the object's geometry: exports leave it out. Empty
  // without an aggregate, with the setting off, or where the kept set leaves no room for it.
  std::vector<SimplifiedPart> occluders;
  double new_level_seconds = 0;      // time spent recording the progressive mesh (once per object)
};

// Plans the object for the camera (plan_object) and produces what the plan says: the mesh part
// at its level (extracted from the object's progressive mesh, which the first decimated frame
// records and caches in its cache folder), the aggregate's first (lambda + t) N elements
// scaled and recoloured, and its occluder set from the far end of the order.
//
// Throws InputError when the object's element file turns out corrupted in the chunks this plan
// reads (each chunk is verified the first time it is read), std::invalid_argument for settings
// out of their stated ranges (scene.h), std::bad_alloc when memory runs out. Not thread-safe for
// one `object`: the first decimated plan records object.progressive (and may write its cache
// file in object.progressive_cache_folder, atomically), and the element file's verification state
// changes as chunks are read. Different objects may be simplified on different threads at once;
// the result depends only on the object, the plan and the settings, never on the thread.
SimplifiedObject simplify_object(PreparedObject& object, const render::PinholeCamera& camera,
                                 const SimplificationSettings& settings, int samples_per_pixel,
                                 const ShadowQuery* shadows = nullptr,
                                 const render::ThinLensCamera* lens = nullptr);

// Whether frames of `settings` take an aggregate's measured silhouette factor: `coverage` for
// aggregates with triangle elements (leaves, cards, with or without curves), and for curves
// alone with coverage_curves as well.
bool uses_coverage(const SimplificationSettings& settings, bool triangle_elements);

// The stochastic step's settings as frames use them for an aggregate with (or without) triangle
// elements: `settings`' band and corrections (uses_coverage), at lambda and Eq 23's alpha (the
// occluder share left to the caller).
stochastic::SimplifySettings frame_simplify_settings(const SimplificationSettings& settings,
                                                     bool triangle_elements, double lambda = 1.0,
                                                     double alpha = 1.0);

// Records the object's progressive mesh, or loads it from its cache file, unless it has one or
// no mesh; returns the seconds it took (0 when there was nothing to do). simplify_object calls it
// on the first decimated plan; thicket prepare calls it for every mesh, so that renders sharing
// its cache folder only read. Not thread-safe for one object.
double record_progressive_mesh(PreparedObject& object);

// What simplify_object does after planning: the geometry `plan` (from plan_object for this
// object, possibly adjusted, e.g. a lambda rounded up to a level instances share) asks for.
SimplifiedObject simplify_as_planned(PreparedObject& object, ObjectPlan plan,
                                     const SimplificationSettings& settings);

}  // namespace thicket::hybrid
