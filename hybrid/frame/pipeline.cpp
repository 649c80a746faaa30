#include "hybrid/frame/pipeline.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <unordered_map>
#include <utility>

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "hybrid/frame/detail/render_scene.h"
#include "hybrid/frame/simplify_object.h"
#include "hybrid/input_error.h"
#include "render/texture.h"

namespace thicket::hybrid {
namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void count(FrameResult& frame, const SimplifiedObject& simplified) {
  frame.new_level_seconds += simplified.new_level_seconds;
  if (simplified.plan.mesh && simplified.plan.mesh->decimated) ++frame.decimated_objects;
  if (simplified.plan.aggregate) ++frame.stochastic_objects;
}

// The object's occluder set beside its parts (SimplifiedObject::occluders): geometry for
// shadow and sky rays only, not counted among the frame's triangles and curve segments.
template <class Target>
void add_occluders(Target& target, SimplifiedObject& simplified, const PreparedObject& o) {
  size_t segments = 0;
  for (SimplifiedPart& part : simplified.occluders) add_part(target, part, o, simplified.plan, segments);
}

// The scene objects as planned: simplified in parallel (each touches only its own
// PreparedObject: its element file, its progressive mesh) and added to the scene in order, so
// the frame is the same on any thread count.
void add_objects(FrameResult& frame, render::Scene& render_scene,
                 std::vector<PreparedObject>& objects, const FramePlan& plan, int threads) {
  std::vector<SimplifiedObject> simplified_objects(objects.size());
  // On the render settings' thread count, as the renderer is (0: all cores).
  tbb::task_arena arena(threads > 0 ? threads : tbb::task_arena::automatic);
  arena.execute([&] {
    tbb::parallel_for(size_t{0}, objects.size(), [&](size_t i) {
      if (plan.prototype[i]) return;
      simplified_objects[i] = simplify_as_planned(objects[i], plan.objects[i], plan.settings[i]);
    });
  });
  for (size_t i = 0; i < objects.size(); ++i) {
    PreparedObject& o = objects[i];
    if (plan.prototype[i]) {
      frame.plans.push_back(plan.objects[i]);
      continue;
    }
    SimplifiedObject& simplified = simplified_objects[i];
    count(frame, simplified);
    if (o.motion && plan.blurs && !simplified.parts.empty()) {
      // A moving object: its geometry as the prototype of one instance that moves from where
      // the geometry is to where the motion takes it over the frame.
      render::Prototype moving;
      for (SimplifiedPart& part : simplified.parts) {
        frame.triangles += add_part(moving, part, o, simplified.plan, frame.curve_segments);
      }
      add_occluders(moving, simplified, o);
      render::Instance instance;
      instance.prototype = static_cast<uint32_t>(render_scene.prototypes.size());
      instance.transform_end = *o.motion;
      instance.object_id = o.id;
      render_scene.prototypes.push_back(std::move(moving));
      render_scene.instances.push_back(instance);
    } else {
      for (SimplifiedPart& part : simplified.parts) {
        frame.triangles += add_part(render_scene, part, o, simplified.plan, frame.curve_segments);
      }
      add_occluders(render_scene, simplified, o);
    }
    frame.plans.push_back(std::move(simplified.plan));
    simplified = {};  // its geometry now belongs to the render scene
  }
}

// The scene's instances: one simplified copy per group, traced through each member.
void add_instances(FrameResult& frame, render::Scene& render_scene,
                   std::vector<PreparedObject>& objects, const SceneDescription& scene,
                   FramePlan& plan) {
  // The instances' plans move into the frame's: a copy held a second plan per instance while
  // the BVH was built (570 MB more peak at a million instances, bench/forest.md).
  std::vector<ObjectPlan> plans = std::move(plan.instances);
  plan.instances.clear();
  // What each member shows: the shared copies' counts, weighted by the share of the paths that
  // see each (one copy, or the two a blended member is placed with).
  struct Shown {
    double alpha = 0, elements_read = 0, elements_rendered = 0, occluder_elements = 0,
           occluder_weight = 0, faces_rendered = 0;
    std::vector<AggregatePlan::SharedLevel> levels;
  };
  std::vector<Shown> shown(plans.size());
  // Every copy simplified into its prototype in parallel, one task per scene object (its
  // copies in group order: a task touches only its own PreparedObject, as add_objects'), then
  // added to the scene in group order, so the frame is the same on any thread count. A forest
  // has a thousand copies: simplified one after another they took longer than the trace.
  struct Copy {
    SimplifiedObject simplified;  // its plan and counts; the geometry moved into `prototype`
    render::Prototype prototype;
    size_t triangles = 0, curve_segments = 0;
  };
  std::vector<Copy> copies(plan.groups.size());
  std::vector<std::vector<size_t>> groups_of(objects.size());
  for (size_t g = 0; g < plan.groups.size(); ++g) groups_of.at(plan.groups[g].object).push_back(g);
  tbb::task_arena arena(scene.render.threads > 0 ? scene.render.threads
                                                 : tbb::task_arena::automatic);
  arena.execute([&] {
    tbb::parallel_for(size_t{0}, objects.size(), [&](size_t i) {
      for (size_t g : groups_of[i]) {
        const InstanceGroup& group = plan.groups[g];
        Copy& c = copies[g];
        c.simplified = simplify_as_planned(objects[i], group.plan, plan.settings[i]);
        for (SimplifiedPart& part : c.simplified.parts) {
          c.triangles += add_part(c.prototype, part, objects[i], c.simplified.plan, c.curve_segments);
        }
        add_occluders(c.prototype, c.simplified, objects[i]);
        c.simplified.parts.clear();
        c.simplified.occluders.clear();
      }
    });
  });
  for (size_t g = 0; g < plan.groups.size(); ++g) {
    const InstanceGroup& group = plan.groups[g];
    Copy& c = copies[g];
    const SimplifiedObject& simplified = c.simplified;
    count(frame, simplified);
    if (simplified.plan.aggregate) {
      frame.instance_copy_elements += simplified.plan.aggregate->elements_rendered;
    }
    frame.triangles += c.triangles;
    frame.curve_segments += c.curve_segments;
    const auto prototype_index = static_cast<uint32_t>(render_scene.prototypes.size());
    render_scene.prototypes.push_back(std::move(c.prototype));
    for (size_t m = 0; m < group.members.size(); ++m) {
      const size_t k = group.members[m];
      const render::PathShare paths = group.member_paths.at(m);
      const double w = double(paths.end) - double(paths.begin);
      Shown& s = shown[k];
      if (simplified.plan.aggregate) {
        // What the shared copy holds (the representative's lambda, alpha and counts).
        const AggregatePlan& shared = *simplified.plan.aggregate;
        s.alpha += w * shared.alpha;
        s.elements_read += w * double(shared.elements_read);
        s.elements_rendered += w * double(shared.elements_rendered);
        s.occluder_elements += w * double(shared.occluder_elements);
        s.occluder_weight += w * shared.occluder_weight;
        // In plan order: a blended member joins the copy above first (frame_plan.cpp).
        s.levels.push_back({shared.lambda, w, shared.elements_rendered});
      }
      if (simplified.plan.mesh) s.faces_rendered += w * double(simplified.plan.mesh->faces_rendered);
      render::Instance instance;
      instance.prototype = prototype_index;
      instance.transform = scene.instances[k].transform;
      instance.transform_end = scene.instances[k].transform_end();
      instance.object_id = plans[k].id;
      instance.paths = paths;
      render_scene.instances.push_back(instance);
    }
  }
  for (size_t k = 0; k < plans.size(); ++k) {
    ObjectPlan& member = plans[k];
    if (member.skipped) continue;
    const Shown& s = shown[k];
    const auto count_of = [](double x) { return static_cast<size_t>(std::llround(x)); };
    if (member.aggregate) {
      member.aggregate->alpha = s.alpha;
      member.aggregate->elements_read = count_of(s.elements_read);
      member.aggregate->elements_rendered = count_of(s.elements_rendered);
      member.aggregate->occluder_elements = count_of(s.occluder_elements);
      member.aggregate->occluder_weight = s.occluder_weight;
      member.aggregate->shared_levels = s.levels;
      std::stable_sort(member.aggregate->shared_levels.begin(),
                       member.aggregate->shared_levels.end(),
                       [](const auto& a, const auto& b) { return a.lambda > b.lambda; });
    }
    if (member.mesh) member.mesh->faces_rendered = count_of(s.faces_rendered);
  }
  // The scene's instances and their shared copies (moving objects are traced as instances
  // too, but are objects of the scene).
  frame.instances = 0;
  frame.instances = plans.size();
  for (const ObjectPlan& p : plans) frame.instances -= p.skipped ? 1 : 0;
  frame.instance_copies = plan.groups.size();
  frame.plans.reserve(frame.plans.size() + plans.size());
  for (ObjectPlan& p : plans) frame.plans.push_back(std::move(p));
}

// Each aggregate's covered pixels and kept elements per pixel, from the image's object ids.
void measure_elements_per_pixel(FrameResult& frame) {
  std::unordered_map<uint32_t, size_t> pixels;
  for (uint32_t id : frame.image.object_id) {
    if (id != render::kNoObject) ++pixels[id];
  }
  for (ObjectPlan& plan : frame.plans) {
    if (!plan.aggregate || plan.skipped) continue;
    const auto it = pixels.find(plan.id);
    AggregatePlan& a = *plan.aggregate;
    a.covered_pixels = it == pixels.end() ? 0 : it->second;
    a.elements_per_pixel =
        a.covered_pixels > 0 ? double(a.elements_rendered) / double(a.covered_pixels) : 0.0;
  }
}

}  // namespace

namespace {

// One plan at the budget `target` (0: none), simplified and rendered.
FrameResult render_planned(std::vector<PreparedObject>& objects, const SceneDescription& scene,
                           bool simplify, size_t target, render::Device* device) {
  FrameResult frame;
  const auto start = std::chrono::steady_clock::now();
  FramePlan plan = plan_frame(objects, scene, simplify, target);
  frame.plan_seconds = seconds_since(start);
  frame.detail_scale = plan.detail_scale;
  render::Scene render_scene;
  add_objects(frame, render_scene, objects, plan, scene.render.threads);
  if (!scene.instances.empty()) add_instances(frame, render_scene, objects, scene, plan);
  // Levels recorded on two threads at once overlap in time: never below zero.
  frame.simplify_seconds = std::max(0.0, seconds_since(start) - frame.new_level_seconds);
  try {
    frame.image = plan.blurs ? render::render(render_scene, plan.lens, scene.lighting,
                                              scene.render, &frame.render_stats, device)
                             : render::render(render_scene, scene.camera, scene.lighting,
                                              scene.render, &frame.render_stats, device);
  } catch (const render::TextureError& e) {
    // A texture the scene names whose pixels cannot be read (the file itself was found at
    // import) is the user's to fix.
    throw InputError(scene.source + ": " + e.what());
  }
  frame.scene_bytes = frame.render_stats.geometry_bytes + frame.render_stats.embree_peak_bytes;
  measure_elements_per_pixel(frame);
  return frame;
}

}  // namespace

FrameResult render_frame(std::vector<PreparedObject>& objects, const SceneDescription& scene,
                         bool simplify, size_t max_bytes, render::Device* device) {
  // The plan's estimate of a frame's memory (frame_plan.h) is per primitive; what it leaves out
  // (Embree's fixed and per-geometry allocations, which weigh most in small frames) made frames
  // come out 17 % over a 2 MB budget and 74 % over 64 KB. A frame measured over the budget is
  // planned again for the budget scaled by what the measurement says, at most twice more.
  size_t target = max_bytes;
  FrameResult frame = render_planned(objects, scene, simplify, target, device);
  for (int retry = 0; retry < 2 && max_bytes > 0 && frame.scene_bytes > max_bytes; ++retry) {
    target = static_cast<size_t>(0.95 * double(target) * double(max_bytes) /
                                 double(frame.scene_bytes));
    try {
      frame = render_planned(objects, scene, simplify, target, device);
    } catch (const InputError&) {
      break;  // no plan fits the lowered target: the frame measured last is the coarsest
    }
  }
  if (max_bytes > 0 && frame.scene_bytes > max_bytes) {
    throw InputError(scene.source + ": the frame takes " + std::to_string(frame.scene_bytes) +
                     " bytes at the coarsest detail planned, more than the memory budget of " +
                     std::to_string(max_bytes));
  }
  return frame;
}

}  // namespace thicket::hybrid
