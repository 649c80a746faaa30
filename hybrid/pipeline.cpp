#include "hybrid/pipeline.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "hybrid/input_error.h"
#include "hybrid/simplify_object.h"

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
      const PreparedObject& o = objects[i];
      // An element file is not read for an estimate: its mean triangles per element stands in.
      triangles += o.element_file
                       ? double(p.aggregate->elements_read) * double(o.element_file->triangle_count()) /
                             double(std::max<size_t>(o.element_file->element_count(), 1))
                       : double(o.aggregate.triangle_offsets[p.aggregate->elements_read]);
    }
  }
  return static_cast<size_t>(triangles * kBytesPerTriangle);
}

FrameResult render_frame(std::vector<PreparedObject>& objects, const SceneDescription& scene,
                         bool simplify, size_t max_bytes) {
  FrameResult frame;
  const auto start = std::chrono::steady_clock::now();
  SimplificationSettings settings = scene.simplification;
  settings.enabled = settings.enabled && simplify;
  const int spp = scene.render.samples_per_axis * scene.render.samples_per_axis;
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
  const render::ThinLensCamera* blurring = scene.lens.blurs() ? &lens : nullptr;
  auto settings_of = [&](const PreparedObject& o, double detail_scale) {
    SimplificationSettings own = o.simplification ? *o.simplification : settings;
    own.enabled = own.enabled && simplify;
    own.detail_scale = detail_scale;
    return own;
  };
  if (max_bytes > 0) {
    // Plans are cheap (no geometry work): shrink the detail until the estimate fits.
    auto estimate = [&](double detail_scale) {
      std::vector<ObjectPlan> plans;
      for (const PreparedObject& o : objects) {
        plans.push_back(
            plan_object(o, scene.camera, settings_of(o, detail_scale), spp, &shadows, blurring));
      }
      return estimate_frame_bytes(objects, plans);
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
  for (PreparedObject& o : objects) {
    const SimplificationSettings own = settings_of(o, frame.detail_scale);
    SimplifiedObject simplified = simplify_object(o, scene.camera, own, spp, &shadows, blurring);
    frame.new_level_seconds += simplified.new_level_seconds;
    if (simplified.plan.mesh && simplified.plan.mesh->decimated) ++frame.decimated_objects;
    if (simplified.plan.aggregate) ++frame.stochastic_objects;
    for (SimplifiedPart& part : simplified.parts) {
      render::TriangleMesh mesh;
      mesh.positions = std::move(part.positions);
      mesh.indices = std::move(part.indices);
      mesh.face_colors = std::move(part.face_colors);
      mesh.vertex_colors = std::move(part.vertex_colors);
      mesh.color = o.color;
      mesh.object_id = o.id;
      // The EXR lambda channel (a heat map like the paper's Figure 14): the fraction kept.
      if (part.kind == SimplifiedPart::Kind::kAggregate && simplified.plan.aggregate) {
        mesh.lambda = static_cast<float>(simplified.plan.aggregate->lambda);
      }
      render_scene.meshes.push_back(std::move(mesh));
    }
    frame.plans.push_back(std::move(simplified.plan));
  }
  for (const auto& m : render_scene.meshes) frame.triangles += m.triangle_count();
  frame.simplify_seconds = seconds_since(start) - frame.new_level_seconds;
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
          {"detail_scale", f.detail_scale}};
}

}  // namespace thicket::hybrid
