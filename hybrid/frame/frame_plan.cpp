#include "hybrid/frame/frame_plan.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <tuple>

#include "hybrid/input_error.h"
#include "stochastic/contrast.h"
#include "stochastic/patches.h"
#include "stochastic/transition.h"

namespace thicket::hybrid {
namespace {

// The diagonal of the box around every object: no shadow reaches farther than that.
float scene_extent(const std::vector<PreparedObject>& objects) {
  Box all = Box::empty();
  for (const PreparedObject& o : objects) {
    if (o.has_mesh()) all.extend(o.mesh_bounds);
    if (o.has_aggregate()) all.extend(o.aggregate_bounds());
  }
  double d2 = 0;
  for (int a = 0; a < 3; ++a) {
    d2 += all.hi[a] > all.lo[a] ? double(all.hi[a] - all.lo[a]) * (all.hi[a] - all.lo[a]) : 0.0;
  }
  return static_cast<float>(std::sqrt(d2));
}

// The shared levels are 2^(-j / levels), j = 0, 1, ...: level_index is the j of the level at or
// above lambda, level_value the level itself (the same double for every instance, so that
// instances on one level share its copy).
double level_index(double lambda, int levels) { return std::floor(-std::log2(lambda) * levels); }
double level_value(double j, int levels) { return std::min(1.0, std::exp2(-j / levels)); }

// Lambda rounded up to the next of `levels` steps per halving, so an instance never gets fewer
// elements than its own plan asks for (at most 2^(1/levels) times more).
double lambda_level(double lambda, int levels) {
  if (lambda >= 1.0 || levels <= 0) return lambda;
  // >= lambda: the index <= -log2(lambda) levels
  return level_value(level_index(lambda, levels), levels);
}

// An aggregate plan moved to the shared level `level` (lambda, and what follows from it).
void move_to_level(AggregatePlan& a, double level, const SimplificationSettings& own) {
  a.lambda = level;
  a.alpha = stochastic::contrast_alpha(a.lambda, a.k1, std::max(a.footprint, 1e-300), a.k_max);
  a.elements_read = stochastic::TransitionBand(a.lambda, own.transition).elements_read(a.elements);
  a.simplified = a.lambda < 1.0;
}

// Rounds an instance's aggregate plan up to the level instances share (the object's lambda, or
// each patch's), and returns the levels that identify its copy.
std::vector<double> round_to_shared_level(AggregatePlan& a, const PreparedObject& o,
                                          const SimplificationSettings& own) {
  std::vector<double> levels;
  if (a.patches.empty()) {
    const double level = lambda_level(a.lambda, own.instance_levels);
    if (level != a.lambda) {
      move_to_level(a, level, own);
      a.decision += "; lambda rounded up to the level instances share";
    }
    levels.push_back(a.lambda);
    return levels;
  }
  // Each patch rounded up to its level; alpha keeps each patch's own (Eq 23 at its b).
  double kept = 0;
  for (size_t p = 0; p < a.patches.size(); ++p) {
    const size_t n = o.patch_offsets[p + 1] - o.patch_offsets[p];
    stochastic::PatchLevel& patch = a.patches[p];
    patch.lambda = lambda_level(patch.lambda, own.instance_levels);
    levels.push_back(patch.lambda);
    kept += patch.lambda * static_cast<double>(n);
  }
  a.elements_read = stochastic::patch_elements_read(o.patch_offsets, a.patches, own.transition,
                                                    a.patch_blend ? &o.patch_blend : nullptr);
  a.lambda = kept / static_cast<double>(std::max<size_t>(a.elements, 1));
  return levels;
}

// The share of an instance's camera paths that see the shared level above its lambda, in whole
// path slots, when the instance is drawn as a blend of the levels around it (LevelChange::
// kBlended): w = (lambda - lo) / (hi - lo), linear so that the kept elements are lambda N on
// average; 0 when it is not blended (the level above alone).
struct LevelBlend {
  double lo = 0;  // the shared level below lambda (hi = the plan's lambda once rounded up)
  int slots_hi = render::kPathSlots;  // of render::kPathSlots
};

LevelBlend level_blend(const AggregatePlan& a, const SimplificationSettings& own,
                       LevelChange change) {
  LevelBlend blend;
  if (!a.patches.empty() || own.instance_levels <= 0 || !(a.lambda < 1.0)) return blend;
  const double j = level_index(a.lambda, own.instance_levels);
  const double hi = level_value(j, own.instance_levels);
  const double lo = level_value(j + 1, own.instance_levels);
  // Below one element there is no level to blend with.
  if (lo * static_cast<double>(a.elements) < 1.0 || !(hi > a.lambda)) return blend;
  const double w = (a.lambda - lo) / (hi - lo);
  blend.lo = lo;
  blend.slots_hi = static_cast<int>(std::lround(w * render::kPathSlots));
  // A static export has one copy an instance: the one the blend draws first (the level above),
  // or the level below where every path sees that.
  if (change == LevelChange::kRoundedUp && blend.slots_hi > 0) blend.slots_hi = render::kPathSlots;
  return blend;
}

// Every instance planned by its own placement, size on screen and blur, and grouped with the
// instances whose plans agree (the same mesh level and lambda levels) into shared copies; an
// instance between two levels joins both copies' groups, each for its share of the paths.
void plan_instances(FramePlan& frame, const std::vector<PreparedObject>& objects,
                    const SceneDescription& scene) {
  frame.instances.clear();
  frame.groups.clear();
  std::map<std::tuple<size_t, std::vector<double>, size_t, size_t>, size_t> group_of;
  // Adds instance k to the group of copies planned as `plan` (identified by `levels`), seen by
  // the share `paths` of its camera paths.
  auto join = [&](size_t k, const ObjectPlan& plan, const std::vector<double>& levels,
                  render::PathShare paths) {
    const InstanceDescription& instance = scene.instances[k];
    const SimplificationSettings& own = frame.settings.at(instance.object);
    const size_t faces = plan.mesh ? plan.mesh->face_budget : 0;
    const size_t unique = own.instance_levels > 0 ? 0 : k + 1;  // no sharing: a group each
    const auto key = std::make_tuple(instance.object, levels, faces, unique);
    auto [it, inserted] = group_of.emplace(key, frame.groups.size());
    if (inserted) frame.groups.push_back({instance.object, plan, {}, {}});
    InstanceGroup& group = frame.groups[it->second];
    group.members.push_back(k);
    group.member_paths.push_back(paths);
    // The representative is the member largest on screen: alpha (Eq 23) follows its b.
    if (plan.aggregate && group.plan.aggregate && plan.aggregate->b > group.plan.aggregate->b) {
      group.plan = plan;
    }
  };
  for (size_t k = 0; k < scene.instances.size(); ++k) {
    const InstanceDescription& instance = scene.instances[k];
    const PreparedObject& o = objects.at(instance.object);
    const SimplificationSettings& own = frame.settings.at(instance.object);
    const std::optional<render::Transform3x4> end = instance.transform_end();
    ObjectPlan plan = plan_object(o, scene.camera, own, frame.samples_per_pixel, &frame.shadows,
                                  frame.blurring(), &instance.transform, end ? &*end : nullptr);
    plan.id = static_cast<uint32_t>(objects.size() + k);
    plan.name = instance.name.empty() ? "instance" + std::to_string(k) : instance.name;
    if (plan.skipped) {
      frame.instances.push_back(plan);
      continue;
    }
    const LevelBlend blend = plan.aggregate ? level_blend(*plan.aggregate, own, frame.level_change)
                                            : LevelBlend{};
    std::vector<double> levels;
    if (blend.slots_hi == 0) {
      // Close enough to the level below that every path sees it.
      move_to_level(*plan.aggregate, blend.lo, own);
      plan.aggregate->decision += "; lambda rounded down to the level instances share";
      levels.push_back(blend.lo);
    } else if (plan.aggregate) {
      levels = round_to_shared_level(*plan.aggregate, o, own);
    }
    if (blend.slots_hi == 0 || blend.slots_hi == render::kPathSlots) {
      frame.instances.push_back(plan);
      join(k, plan, levels, {});
      continue;
    }
    // Between two levels: the copy above for a share w of the paths, the copy below for the rest.
    const float w = static_cast<float>(blend.slots_hi) / render::kPathSlots;
    ObjectPlan below = plan;
    move_to_level(*below.aggregate, blend.lo, own);
    join(k, plan, levels, {0.f, w});
    join(k, below, {blend.lo}, {w, 1.f});
    // The instance's own record: what it shows on average.
    AggregatePlan& a = *plan.aggregate;
    const double hi = a.lambda;
    a.lambda = w * hi + (1.0 - w) * blend.lo;
    char text[160];
    std::snprintf(text, sizeof text,
                  "; blended between the shared levels %.4g (%.3g of the paths) and %.4g", hi,
                  double(w), blend.lo);
    a.decision += text;
    frame.instances.push_back(plan);
  }
}

// Plans every object and instance at the frame's current detail_scale.
void plan_at_detail_scale(FramePlan& frame, const std::vector<PreparedObject>& objects,
                          const SceneDescription& scene, bool simplify) {
  frame.settings.clear();
  frame.objects.clear();
  for (size_t i = 0; i < objects.size(); ++i) {
    const PreparedObject& o = objects[i];
    SimplificationSettings own = o.simplification ? *o.simplification : scene.simplification;
    own.enabled = own.enabled && simplify;
    own.detail_scale = frame.detail_scale;
    // Occluders are for shadow and sky rays: a frame that traces neither makes none.
    own.occluders = own.occluders && (scene.render.shadows || scene.render.sky_samples > 0);
    own.visibility_correction =
        own.visibility_correction && (scene.render.shadows || scene.render.sky_samples > 0);
    frame.settings.push_back(own);
    if (frame.prototype[i]) {
      // Nothing of a prototype is simplified or traced at its own place.
      ObjectPlan plan;
      plan.id = o.id;
      plan.name = o.name;
      plan.on_screen = false;
      plan.skipped = true;
      plan.decision = "prototype: rendered only through its instances";
      frame.objects.push_back(std::move(plan));
      continue;
    }
    frame.objects.push_back(plan_object(o, scene.camera, own, frame.samples_per_pixel,
                                        &frame.shadows, frame.blurring()));
  }
  if (!scene.instances.empty()) plan_instances(frame, objects, scene);
}

// What the frame as planned takes: each object's plan, and each shared copy once.
size_t planned_bytes(const FramePlan& frame, const std::vector<PreparedObject>& objects) {
  size_t bytes = estimate_frame_bytes(objects, frame.objects);
  std::vector<ObjectPlan> copies(objects.size());
  for (ObjectPlan& p : copies) p.skipped = true;
  for (const InstanceGroup& g : frame.groups) {
    copies[g.object] = g.plan;
    bytes += estimate_frame_bytes(objects, copies);
    copies[g.object].skipped = true;
  }
  return bytes;
}

std::string format_size(size_t bytes) {
  char text[32];
  std::snprintf(text, sizeof text, bytes < (1u << 20) ? "%.1f KB" : "%.1f MB",
                double(bytes) / (bytes < (1u << 20) ? 1024.0 : 1024.0 * 1024.0));
  return text;
}

}  // namespace

size_t estimate_frame_bytes(const std::vector<PreparedObject>& objects,
                            const std::vector<ObjectPlan>& plans) {
  double triangles = 0;
  for (size_t i = 0; i < plans.size(); ++i) {
    const ObjectPlan& p = plans[i];
    if (p.skipped) continue;
    if (p.mesh) triangles += static_cast<double>(p.mesh->decimated ? p.mesh->face_budget : p.mesh->faces);
    if (p.aggregate) {
      // Not read for an estimate: the mean primitives (triangles and curve segments, each
      // about a triangle's memory in Embree) per element stand in for the elements planned.
      // elements_read bounds what is kept (blended patches read a few % past it): the
      // estimate errs high.
      const PreparedObject& o = objects[i];
      const double elements = double(std::max<size_t>(o.element_count(), 1));
      const double primitives =
          o.element_file ? double(o.element_file->triangle_count() +
                                  o.element_file->curve_segment_count())
                         : double(o.aggregate.triangle_count() + o.aggregate.curve_segment_count());
      // The occluder set for shadow and sky rays (planned: an upper bound) costs alike.
      triangles += double(p.aggregate->elements_read + p.aggregate->occluder_elements) *
                   primitives / elements;
    }
  }
  return static_cast<size_t>(triangles * kBytesPerTriangle);
}

FramePlan plan_frame(const std::vector<PreparedObject>& objects, const SceneDescription& scene,
                     bool simplify, size_t max_bytes, LevelChange level_change) {
  if (!scene.instances.empty() && objects.size() != scene.objects.size()) {
    throw std::invalid_argument("plan_frame: a scene with instances needs one prepared object "
                                "per scene object, in order");
  }
  FramePlan frame;
  frame.level_change = level_change;
  frame.samples_per_pixel = scene.render.samples_per_axis * scene.render.samples_per_axis;
  frame.shadows.sun_direction = scene.lighting.sun_direction;
  frame.shadows.reach = scene_extent(objects);
  frame.lens.pinhole = scene.camera;
  frame.lens.lens_radius = scene.lens.lens_radius;
  frame.lens.focus_distance = scene.lens.focus_distance;
  frame.lens.shutter_open = scene.lens.shutter_open;
  frame.lens.shutter_close = scene.lens.shutter_close;
  frame.lens.velocity = {scene.lens.velocity[0], scene.lens.velocity[1], scene.lens.velocity[2]};
  // Blur to plan for and to render: a lens, or an open shutter over a moving camera or object.
  frame.blurs = scene.lens.blurs() || scene.motion_blurs();
  frame.prototype.assign(objects.size(), false);
  for (const InstanceDescription& i : scene.instances) frame.prototype.at(i.object) = true;
  plan_at_detail_scale(frame, objects, scene, simplify);
  if (max_bytes == 0) return frame;
  // Plans are cheap (no geometry work): shrink the detail until the estimate fits.
  size_t needed = planned_bytes(frame, objects);
  while (needed > max_bytes && frame.detail_scale > 1e-12) {
    // Detail and memory are about proportional: aim a little under the budget.
    frame.detail_scale *= std::clamp(0.9 * double(max_bytes) / double(needed), 1e-3, 0.9);
    plan_at_detail_scale(frame, objects, scene, simplify);
    needed = planned_bytes(frame, objects);
  }
  if (needed > max_bytes) {
    throw InputError(scene.source + ": the frame needs at least " + format_size(needed) +
                     " at its coarsest, more than the memory budget of " + format_size(max_bytes));
  }
  return frame;
}

}  // namespace thicket::hybrid
