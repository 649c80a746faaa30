#include "hybrid/pipeline.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <optional>
#include <stdexcept>
#include <tuple>

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "hybrid/input_error.h"
#include "hybrid/simplify_object.h"
#include "stochastic/contrast.h"
#include "stochastic/transition.h"

namespace thicket::hybrid {
namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The diagonal of the box around every object: no shadow reaches farther than that.
float scene_extent(const std::vector<PreparedObject>& objects) {
  float lo[3] = {1e30f, 1e30f, 1e30f}, hi[3] = {-1e30f, -1e30f, -1e30f};
  for (const PreparedObject& o : objects) {
    for (int a = 0; a < 3; ++a) {
      if (o.has_mesh()) lo[a] = std::min(lo[a], o.mesh_min[a]), hi[a] = std::max(hi[a], o.mesh_max[a]);
      if (o.has_aggregate()) {
        lo[a] = std::min(lo[a], o.statistics.bounds_min[a]);
        hi[a] = std::max(hi[a], o.statistics.bounds_max[a]);
      }
    }
  }
  double d2 = 0;
  for (int a = 0; a < 3; ++a) d2 += hi[a] > lo[a] ? double(hi[a] - lo[a]) * (hi[a] - lo[a]) : 0.0;
  return static_cast<float>(std::sqrt(d2));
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
      triangles += double(p.aggregate->elements_read) * primitives / elements;
    }
  }
  return static_cast<size_t>(triangles * kBytesPerTriangle);
}

namespace {

render::TriangleMesh to_render_mesh(SimplifiedPart& part, const PreparedObject& o,
                                    const ObjectPlan& plan) {
  render::TriangleMesh mesh;
  mesh.positions = std::move(part.positions);
  mesh.indices = std::move(part.indices);
  mesh.face_colors = std::move(part.face_colors);
  mesh.vertex_colors = std::move(part.vertex_colors);
  mesh.color = o.color;
  mesh.object_id = o.id;
  // The EXR lambda channel (a heat map like the paper's Figure 14): the fraction kept.
  if (part.kind == SimplifiedPart::Kind::kAggregate && plan.aggregate) {
    mesh.lambda = static_cast<float>(plan.aggregate->lambda);
  }
  return mesh;
}

// Leaves are quads split in two (hybrid/classify.h keeps each element's triangles together):
// when every consecutive pair of an aggregate part's triangles is (a b c)(a c d) of one colour,
// the part goes to Embree as the quads (b c d a), whose split (v0 v1 v3)(v2 v3 v1) is the same
// two triangles: the same image with half the primitives, about half the BVH memory and build
// time. Anything else stays triangles.
std::optional<render::QuadMesh> as_quads(const render::TriangleMesh& mesh) {
  const std::vector<uint32_t>& t = mesh.indices;
  const size_t triangles = t.size() / 3;
  if (triangles == 0 || triangles % 2 != 0 || !mesh.vertex_colors.empty() ||
      !mesh.positions_end.empty()) {
    return std::nullopt;
  }
  const std::vector<float>& colors = mesh.face_colors;
  for (size_t q = 0; q < triangles / 2; ++q) {
    const uint32_t* a = &t[6 * q];
    if (a[3] != a[0] || a[4] != a[2]) return std::nullopt;
    if (!colors.empty() && !std::equal(&colors[6 * q], &colors[6 * q + 3], &colors[6 * q + 3])) {
      return std::nullopt;
    }
  }
  render::QuadMesh quads;
  quads.indices.resize(4 * (triangles / 2));
  if (!colors.empty()) quads.face_colors.resize(3 * (triangles / 2));
  for (size_t q = 0; q < triangles / 2; ++q) {
    const uint32_t* a = &t[6 * q];
    uint32_t* out = &quads.indices[4 * q];
    out[0] = a[1], out[1] = a[2], out[2] = a[5], out[3] = a[0];
    if (!colors.empty()) std::copy_n(&colors[6 * q], 3, &quads.face_colors[3 * q]);
  }
  quads.color = mesh.color;
  quads.object_id = mesh.object_id;
  quads.lambda = mesh.lambda;
  return quads;
}

// Curve elements as Embree flat curves (ribbons facing the ray: the curves' area statistic,
// 2 r ds, is what a ribbon shows). Embree draws linear and Bezier curves as they are; a uniform
// cubic B-spline segment is the Bezier segment with control points (P0 + 4 P1 + P2) / 6,
// (2 P1 + P2) / 3, (P1 + 2 P2) / 3, (P1 + 4 P2 + P3) / 6 (radius included), so it is converted
// exactly, segment by segment.
render::CurveSet to_curve_set(SimplifiedPart& part, const PreparedObject& o,
                              const ObjectPlan& plan) {
  render::CurveSet curves;
  curves.shape = render::CurveShape::kFlat;
  curves.color = o.color;
  curves.object_id = o.id;
  if (plan.aggregate) curves.lambda = static_cast<float>(plan.aggregate->lambda);
  curves.segment_colors = std::move(part.curve_colors);
  const std::vector<float>& points = part.curve_points;
  auto emit = [&](const double p[4]) {
    curves.positions.insert(curves.positions.end(),
                            {float(p[0]), float(p[1]), float(p[2])});
    curves.widths.push_back(float(2 * p[3]));
  };
  if (part.curve_basis == stochastic::CurveBasis::bspline) {
    curves.basis = render::CurveBasis::kBezier;
    for (uint32_t first : part.curve_indices) {
      const float* P = &points[4 * size_t{first}];
      curves.indices.push_back(static_cast<uint32_t>(curves.widths.size()));
      for (int k = 0; k < 4; ++k) {
        static constexpr double kWeights[4][4] = {
            {1 / 6., 4 / 6., 1 / 6., 0}, {0, 2 / 3., 1 / 3., 0}, {0, 1 / 3., 2 / 3., 0},
            {0, 1 / 6., 4 / 6., 1 / 6.}};
        double q[4] = {0, 0, 0, 0};
        for (int j = 0; j < 4; ++j) {
          for (int c = 0; c < 4; ++c) q[c] += kWeights[k][j] * P[4 * j + c];
        }
        emit(q);
      }
    }
    return curves;
  }
  curves.basis = part.curve_basis == stochastic::CurveBasis::linear ? render::CurveBasis::kLinear
                                                                    : render::CurveBasis::kBezier;
  curves.positions.resize(points.size() / 4 * 3);
  curves.widths.resize(points.size() / 4);
  for (size_t k = 0; k < points.size() / 4; ++k) {
    std::copy_n(&points[4 * k], 3, &curves.positions[3 * k]);
    curves.widths[k] = 2 * points[4 * k + 3];
  }
  curves.indices = std::move(part.curve_indices);
  return curves;
}

// Adds the part to `scene` (the frame's top level, or an instance's prototype): an aggregate
// part as quads where it can be (as_quads), anything else as triangles, and its curves as a
// curve set. Returns the triangles it stands for.
template <typename Target>
size_t add_part(Target& scene, SimplifiedPart& part, const PreparedObject& o,
                const ObjectPlan& plan, size_t& curve_segments) {
  if (!part.curve_indices.empty()) {
    scene.curves.push_back(to_curve_set(part, o, plan));
    curve_segments += scene.curves.back().segment_count();
  }
  if (part.indices.empty()) return 0;
  const bool aggregate = part.kind == SimplifiedPart::Kind::kAggregate;
  render::TriangleMesh mesh = to_render_mesh(part, o, plan);
  const size_t triangles = mesh.triangle_count();
  std::optional<render::QuadMesh> quads;
  if (aggregate) quads = as_quads(mesh);
  if (quads) {
    quads->positions = std::move(mesh.positions);
    scene.quads.push_back(std::move(*quads));
  } else {
    scene.meshes.push_back(std::move(mesh));
  }
  return triangles;
}

// Instances of one object whose plans agree share one simplified copy. Agreeing means the same
// mesh level (already powers of two) and the same lambda level: lambda rounded up to the next
// of `levels` steps per halving, so an instance never gets fewer elements than its own plan
// asks for (at most 2^(1/levels) times more). levels = 0 gives every instance its own copy.
struct InstanceGroup {
  size_t object = 0;
  ObjectPlan plan;              // the representative's plan, at the shared level
  std::vector<size_t> members;  // indices into the frame's instance plans
};

double lambda_level(double lambda, int levels) {
  if (lambda >= 1.0 || levels <= 0) return lambda;
  const double steps = std::floor(-std::log2(lambda) * levels);
  return std::min(1.0, std::exp2(-steps / levels));  // >= lambda: steps <= -log2(lambda) levels
}

struct InstancePlans {
  std::vector<ObjectPlan> plans;  // one per scene instance, in order
  std::vector<InstanceGroup> groups;
};

InstancePlans plan_instances(const std::vector<PreparedObject>& objects,
                             const SceneDescription& scene,
                             const std::function<SimplificationSettings(const PreparedObject&)>& settings_of,
                             int spp, const ShadowQuery& shadows,
                             const render::ThinLensCamera* lens) {
  InstancePlans out;
  std::map<std::tuple<size_t, std::vector<double>, size_t, size_t>, size_t> group_of;
  for (size_t k = 0; k < scene.instances.size(); ++k) {
    const InstanceDescription& instance = scene.instances[k];
    const PreparedObject& o = objects.at(instance.object);
    const SimplificationSettings own = settings_of(o);
    const std::optional<render::Transform3x4> end = instance.transform_end();
    ObjectPlan plan = plan_object(o, scene.camera, own, spp, &shadows, lens, &instance.transform,
                                  end ? &*end : nullptr);
    plan.id = static_cast<uint32_t>(objects.size() + k);
    plan.name = instance.name.empty() ? "instance" + std::to_string(k) : instance.name;
    std::vector<double> levels;  // the shared levels: the object's lambda, or each patch's
    if (plan.aggregate && !plan.skipped) {
      AggregatePlan& a = *plan.aggregate;
      if (a.patches.empty()) {
        const double level = lambda_level(a.lambda, own.instance_levels);
        if (level != a.lambda) {
          a.lambda = level;
          a.alpha = stochastic::contrast_alpha(a.lambda, a.k1, std::max(a.b, 1e-300), a.k_max);
          a.elements_read =
              stochastic::TransitionBand(a.lambda, own.transition).elements_read(a.elements);
          a.simplified = a.lambda < 1.0;
          a.decision += "; lambda rounded up to the level instances share";
        }
        levels.push_back(a.lambda);
      } else {
        // Each patch rounded up to its level; alpha keeps each patch's own (Eq 23 at its b).
        double kept = 0;
        for (size_t p = 0; p < a.patches.size(); ++p) {
          const size_t n = o.patch_offsets[p + 1] - o.patch_offsets[p];
          stochastic::PatchLevel& patch = a.patches[p];
          patch.lambda = lambda_level(patch.lambda, own.instance_levels);
          levels.push_back(patch.lambda);
          kept += patch.lambda * static_cast<double>(n);
        }
        a.elements_read = stochastic::patch_elements_read(
            o.patch_offsets, a.patches, own.transition, a.patch_blend ? &o.patch_blend : nullptr);
        a.lambda = kept / static_cast<double>(std::max<size_t>(a.elements, 1));
      }
    }
    out.plans.push_back(plan);
    if (plan.skipped) continue;
    const size_t faces = plan.mesh ? plan.mesh->face_budget : 0;
    // Without sharing levels every instance is its own group.
    const size_t unique = own.instance_levels > 0 ? 0 : k + 1;
    const auto key = std::make_tuple(instance.object, levels, faces, unique);
    auto [it, inserted] = group_of.emplace(key, out.groups.size());
    if (inserted) out.groups.push_back({instance.object, plan, {}});
    InstanceGroup& group = out.groups[it->second];
    group.members.push_back(k);
    // The representative is the member largest on screen: alpha (Eq 23) follows its b.
    if (plan.aggregate && group.plan.aggregate && plan.aggregate->b > group.plan.aggregate->b) {
      group.plan = plan;
    }
  }
  return out;
}

}  // namespace

FrameResult render_frame(std::vector<PreparedObject>& objects, const SceneDescription& scene,
                         bool simplify, size_t max_bytes) {
  FrameResult frame;
  const auto start = std::chrono::steady_clock::now();
  SimplificationSettings settings = scene.simplification;
  settings.enabled = settings.enabled && simplify;
  const int spp = scene.render.samples_per_axis * scene.render.samples_per_axis;
  if (!scene.instances.empty() && objects.size() != scene.objects.size()) {
    throw std::invalid_argument("render_frame: a scene with instances needs one prepared object "
                                "per scene object, in order");
  }
  render::Scene render_scene;
  ShadowQuery shadows;
  shadows.sun_direction = scene.lighting.sun_direction;
  shadows.reach = scene_extent(objects);
  render::ThinLensCamera lens;
  lens.pinhole = scene.camera;
  lens.lens_radius = scene.lens.lens_radius;
  lens.focus_distance = scene.lens.focus_distance;
  lens.shutter_open = scene.lens.shutter_open;
  lens.shutter_close = scene.lens.shutter_close;
  lens.velocity = {scene.lens.velocity[0], scene.lens.velocity[1], scene.lens.velocity[2]};
  // Blur to plan for and to render: a lens, or an open shutter over a moving camera or object.
  const render::ThinLensCamera* blurring =
      scene.lens.blurs() || scene.motion_blurs() ? &lens : nullptr;
  auto settings_at = [&](const PreparedObject& o, double detail_scale) {
    SimplificationSettings own = o.simplification ? *o.simplification : settings;
    own.enabled = own.enabled && simplify;
    own.detail_scale = detail_scale;
    return own;
  };
  std::vector<bool> prototype(objects.size(), false);
  for (const InstanceDescription& i : scene.instances) prototype.at(i.object) = true;
  if (max_bytes > 0) {
    // Plans are cheap (no geometry work): shrink the detail until the estimate fits.
    auto estimate = [&](double detail_scale) {
      std::vector<ObjectPlan> plans;
      for (const PreparedObject& o : objects) {
        plans.push_back(
            plan_object(o, scene.camera, settings_at(o, detail_scale), spp, &shadows, blurring));
        if (prototype[&o - objects.data()]) plans.back().skipped = true;
      }
      size_t bytes = estimate_frame_bytes(objects, plans);
      if (!scene.instances.empty()) {
        // Each shared copy once, planned for the object it copies.
        const InstancePlans instanced = plan_instances(
            objects, scene, [&](const PreparedObject& o) { return settings_at(o, detail_scale); },
            spp, shadows, blurring);
        std::vector<ObjectPlan> copies(objects.size());
        for (ObjectPlan& p : copies) p.skipped = true;
        for (const InstanceGroup& g : instanced.groups) {
          copies[g.object] = g.plan;
          bytes += estimate_frame_bytes(objects, copies);
          copies[g.object].skipped = true;
        }
      }
      return bytes;
    };
    size_t needed = estimate(1.0);
    while (needed > max_bytes && frame.detail_scale > 1e-12) {
      // Detail and memory are about proportional: aim a little under the budget.
      frame.detail_scale *= std::clamp(0.9 * double(max_bytes) / double(needed), 1e-3, 0.9);
      needed = estimate(frame.detail_scale);
    }
    if (needed > max_bytes) {
      auto size = [](size_t bytes) {
        char text[32];
        std::snprintf(text, sizeof text, bytes < (1u << 20) ? "%.1f KB" : "%.1f MB",
                      double(bytes) / (bytes < (1u << 20) ? 1024.0 : 1024.0 * 1024.0));
        return std::string(text);
      };
      throw InputError(scene.source + ": the frame needs at least " + size(needed) +
                       " at its coarsest, more than the memory budget of " + size(max_bytes));
    }
  }
  auto count = [&](const SimplifiedObject& simplified) {
    frame.new_level_seconds += simplified.new_level_seconds;
    if (simplified.plan.mesh && simplified.plan.mesh->decimated) ++frame.decimated_objects;
    if (simplified.plan.aggregate) ++frame.stochastic_objects;
  };
  // Objects are simplified in parallel (each touches only its own PreparedObject: its element
  // file, its progressive mesh) and added to the scene in order, so the frame is the same on
  // any thread count.
  std::vector<SimplifiedObject> simplified_objects(objects.size());
  // On the render settings' thread count, as the renderer is (0: all cores).
  tbb::task_arena arena(scene.render.threads > 0 ? scene.render.threads
                                                 : tbb::task_arena::automatic);
  arena.execute([&] {
    tbb::parallel_for(size_t{0}, objects.size(), [&](size_t i) {
      if (prototype[i]) return;
      PreparedObject& o = objects[i];
      simplified_objects[i] = simplify_object(o, scene.camera, settings_at(o, frame.detail_scale),
                                              spp, &shadows, blurring);
    });
  });
  for (size_t i = 0; i < objects.size(); ++i) {
    PreparedObject& o = objects[i];
    if (prototype[i]) {
      // Nothing of a prototype is simplified or traced at its own place.
      ObjectPlan plan;
      plan.id = o.id;
      plan.name = o.name;
      plan.on_screen = false;
      plan.skipped = true;
      plan.decision = "prototype: rendered only through its instances";
      frame.plans.push_back(std::move(plan));
      continue;
    }
    SimplifiedObject& simplified = simplified_objects[i];
    count(simplified);
    if (o.motion && blurring && !simplified.parts.empty()) {
      // A moving object: its geometry as the prototype of one instance that moves from where
      // the geometry is to where the motion takes it over the frame.
      render::Prototype moving;
      for (SimplifiedPart& part : simplified.parts) {
        frame.triangles += add_part(moving, part, o, simplified.plan, frame.curve_segments);
      }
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
    }
    frame.plans.push_back(std::move(simplified.plan));
    simplified = {};  // its geometry now belongs to the render scene
  }
  if (!scene.instances.empty()) {
    InstancePlans instanced = plan_instances(
        objects, scene, [&](const PreparedObject& o) { return settings_at(o, frame.detail_scale); },
        spp, shadows, blurring);
    for (InstanceGroup& group : instanced.groups) {
      PreparedObject& o = objects[group.object];
      SimplifiedObject simplified =
          simplify_as_planned(o, group.plan, settings_at(o, frame.detail_scale));
      count(simplified);
      render::Prototype copy;
      for (SimplifiedPart& part : simplified.parts) {
        frame.triangles += add_part(copy, part, o, simplified.plan, frame.curve_segments);
      }
      const auto prototype_index = static_cast<uint32_t>(render_scene.prototypes.size());
      render_scene.prototypes.push_back(std::move(copy));
      for (size_t k : group.members) {
        ObjectPlan& plan = instanced.plans[k];
        if (plan.aggregate && simplified.plan.aggregate) {
          // What the shared copy holds (the representative's lambda, alpha and counts).
          const AggregatePlan& shared = *simplified.plan.aggregate;
          plan.aggregate->alpha = shared.alpha;
          plan.aggregate->elements_read = shared.elements_read;
          plan.aggregate->elements_rendered = shared.elements_rendered;
        }
        if (plan.mesh && simplified.plan.mesh) {
          plan.mesh->faces_rendered = simplified.plan.mesh->faces_rendered;
        }
        render::Instance instance;
        instance.prototype = prototype_index;
        instance.transform = scene.instances[k].transform;
        instance.transform_end = scene.instances[k].transform_end();
        instance.object_id = plan.id;
        render_scene.instances.push_back(instance);
      }
    }
    // The scene's instances and their shared copies (moving objects are traced as instances
    // too, but are objects of the scene).
    frame.instances = 0;
    for (const InstanceGroup& group : instanced.groups) frame.instances += group.members.size();
    frame.instance_copies = instanced.groups.size();
    for (ObjectPlan& plan : instanced.plans) frame.plans.push_back(std::move(plan));
  }
  // Levels recorded on two threads at once overlap in time: never below zero.
  frame.simplify_seconds = std::max(0.0, seconds_since(start) - frame.new_level_seconds);
  frame.image = blurring ? render::render(render_scene, lens, scene.lighting, scene.render,
                                          &frame.render_stats)
                         : render::render(render_scene, scene.camera, scene.lighting,
                                          scene.render, &frame.render_stats);
  frame.scene_bytes = frame.render_stats.geometry_bytes + frame.render_stats.embree_peak_bytes;
  return frame;
}

nlohmann::json to_json(const FrameResult& f) {
  nlohmann::json objects = nlohmann::json::array();
  for (const auto& p : f.plans) objects.push_back(to_json(p));
  const render::RenderStats& r = f.render_stats;
  return {{"objects", objects},
          {"triangles", f.triangles},
          {"stochastic_objects", f.stochastic_objects},
          {"decimated_objects", f.decimated_objects},
          {"simplify_seconds", f.simplify_seconds},
          {"new_level_seconds", f.new_level_seconds},
          {"build_seconds", r.build_seconds},
          {"trace_seconds", r.trace_seconds},
          {"rays", r.rays},
          {"rays_per_second", r.rays_per_second},
          {"geometry_bytes", r.geometry_bytes},
          {"embree_peak_bytes", r.embree_peak_bytes},
          {"scene_bytes", f.scene_bytes},
          {"detail_scale", f.detail_scale},
          {"curve_segments", f.curve_segments},
          {"instances", f.instances},
          {"instance_copies", f.instance_copies}};
}

}  // namespace thicket::hybrid
