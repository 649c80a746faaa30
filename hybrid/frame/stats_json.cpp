#include "hybrid/frame/stats_json.h"

#include <cmath>

namespace thicket::hybrid {

nlohmann::json to_json(const ObjectPlan& p) {
  nlohmann::json j = {{"id", p.id}, {"name", p.name}, {"on_screen", p.on_screen},
                      {"skipped", p.skipped}};
  if (!p.decision.empty()) j["decision"] = p.decision;
  if (p.aggregate) {
    const AggregatePlan& a = *p.aggregate;
    j["aggregate"] = {{"decision", a.decision},
                      {"B", a.B},
                      {"B0", a.B0},
                      {"b", a.b},
                      {"footprint", a.footprint},
                      {"lambda", a.lambda},
                      {"alpha", a.alpha},
                      {"blur", a.blur},
                      {"lambda_blur", a.lambda_blur},
                      {"k1", a.k1},
                      {"k_max", a.k_max},
                      {"elements", a.elements},
                      {"elements_read", a.elements_read},
                      {"elements_rendered", a.elements_rendered},
                      {"occluder_elements", a.occluder_elements},
                      {"occluder_weight", a.occluder_weight},
                      {"visibility_corrected", a.visibility_corrected},
                      {"covered_pixels", a.covered_pixels},
                      {"elements_per_pixel", a.elements_per_pixel}};
    // Infinite for an element file without the elements' length (the paper's linear model).
    if (std::isfinite(a.length_ratio)) j["aggregate"]["length_ratio"] = a.length_ratio;
    if (!a.shared_levels.empty()) {
      nlohmann::json levels = nlohmann::json::array();
      for (const AggregatePlan::SharedLevel& l : a.shared_levels) {
        levels.push_back(
            {{"lambda", l.lambda}, {"paths", l.paths}, {"elements_rendered", l.elements_rendered}});
      }
      j["aggregate"]["shared_levels"] = levels;
    }
    if (!a.patches.empty()) {
      j["aggregate"]["patches"] = a.patches.size();
      j["aggregate"]["patch_lambda_min"] = a.patch_lambda_min;
      j["aggregate"]["patch_lambda_max"] = a.patch_lambda_max;
      j["aggregate"]["patch_blend"] = a.patch_blend;
    }
  }
  if (p.mesh) {
    const MeshPlan& m = *p.mesh;
    j["mesh"] = {{"decision", m.decision},
                 {"screen_area", std::isfinite(m.screen_area) ? m.screen_area : -1.0},
                 {"faces", m.faces},
                 {"face_budget", m.face_budget},
                 {"faces_rendered", m.faces_rendered}};
  }
  return j;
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
          {"bvh_quality", render::bvh_quality_name(r.bvh_quality)},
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
