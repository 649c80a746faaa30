#include "hybrid/pipeline.h"

#include <algorithm>
#include <chrono>
#include <cmath>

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

FrameResult render_frame(std::vector<PreparedObject>& objects, const SceneDescription& scene,
                         bool simplify) {
  FrameResult frame;
  const auto start = std::chrono::steady_clock::now();
  SimplificationSettings settings = scene.simplification;
  settings.enabled = settings.enabled && simplify;
  const int spp = scene.render.samples_per_axis * scene.render.samples_per_axis;
  render::Scene render_scene;
  ShadowQuery shadows;
  shadows.sun_direction = scene.lighting.sun_direction;
  shadows.reach = scene_extent(objects);
  for (PreparedObject& o : objects) {
    SimplificationSettings own = o.simplification ? *o.simplification : settings;
    own.enabled = own.enabled && simplify;
    SimplifiedObject simplified = simplify_object(o, scene.camera, own, spp, &shadows);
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
      render_scene.meshes.push_back(std::move(mesh));
    }
    frame.plans.push_back(std::move(simplified.plan));
  }
  for (const auto& m : render_scene.meshes) frame.triangles += m.triangle_count();
  frame.simplify_seconds = seconds_since(start) - frame.new_level_seconds;
  frame.image = render::render(render_scene, scene.camera, scene.lighting, scene.render,
                               &frame.render_stats);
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
          {"scene_bytes", f.scene_bytes}};
}

}  // namespace thicket::hybrid
