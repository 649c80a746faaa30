#include "hybrid/frame/simplify_object.h"

#include "hybrid/diagnostics.h"
#include "hybrid/io/cache_folder.h"

#include <chrono>
#include <cmath>
#include <map>
#include <memory>

#include "hybrid/assets/vertex_normals.h"
#include "hybrid/diagnostics.h"
#include "hybrid/frame/placement.h"
#include "hybrid/input_error.h"
#include "hybrid/io/cache_folder.h"
#include "meshlod/progressive_mesh.h"
#include "render/ray_visibility.h"
#include "stochastic/occluders.h"
#include "stochastic/patches.h"
#include "stochastic/simplify.h"

namespace thicket::hybrid {

SimplifiedPart aggregate_part(stochastic::SimplifiedAggregate simplified,
                              const stochastic::AggregateView& view, bool prefix) {
  SimplifiedPart part;
  part.kind = SimplifiedPart::Kind::kAggregate;
  part.positions = std::move(simplified.positions);
  part.indices = std::move(simplified.indices);
  part.face_colors = std::move(simplified.face_colors);
  part.texcoords = std::move(simplified.texcoords);
  part.face_offsets = std::move(simplified.face_offsets);
  part.curve_basis = simplified.curve_basis;
  part.curve_points = std::move(simplified.curve_points);
  part.curve_indices = std::move(simplified.curve_indices);
  part.curve_colors = std::move(simplified.curve_segment_colors);
  // Each triangle's group. Every element read has a positive scale (s(x) > 0 for x < lambda + t),
  // so the output is the read prefix's triangles in order; if simplify ever dropped one, or read
  // patch by patch rather than one prefix, the mapping would be lost, and the groups are left
  // out rather than guessed.
  if (simplified.elements_rendered == simplified.elements_read && prefix) {
    part.face_groups.reserve(part.indices.size() / 3);
    for (size_t e = 0; e < simplified.elements_read; ++e) {
      part.face_groups.insert(part.face_groups.end(),
                              view.triangle_offsets[e + 1] - view.triangle_offsets[e],
                              view.groups[e]);
    }
  }
  return part;
}

namespace {

// The aggregate's elements for these settings: from an element file only the prefix the kept
// set needs (far_end false) or the far end its occluders need (true) is mapped in and read.
stochastic::AggregateView elements_for(PreparedObject& o, const stochastic::SimplifySettings& s,
                                       bool far_end) {
  if (!o.element_file) return stochastic::view_of(o.aggregate);
  try {
    // Patches lie one after another, each in its own priority order (a cached import's element
    // file, prepared_cache.h): every patch reads its own prefix, so the view spans them all.
    if (!o.patch_offsets.empty()) return o.element_file->prefix(o.element_count());
    return far_end ? o.element_file->occluders_for(s.lambda, s.transition, s.occluder_share)
                   : o.element_file->prefix_for(s.lambda, s.transition);
  } catch (const stochastic::ElementFileError& e) {
    throw InputError(e.what());  // a corrupted chunk is the file's fault, found when read
  }
}

int slots_of(double weight) {
  return static_cast<int>(std::lround(weight * render::kSecondarySlots));
}

// An element file's part as read (in its own space): placed where the object stands.
void place(const PreparedObject& o, stochastic::SimplifiedAggregate& simplified) {
  const ObjectPlacement placement{o.position, o.scale};
  if (!o.element_file || placement.is_identity()) return;
  placement.place_points(simplified.positions);
  placement.place_curve_points(simplified.curve_points);
}

SimplifiedPart occluder_part(stochastic::SimplifiedAggregate occluding,
                             const stochastic::AggregateView& view, int slots, AggregatePlan& a) {
  a.occluder_elements += occluding.elements_rendered;
  SimplifiedPart part = aggregate_part(std::move(occluding), view, false);
  part.kind = SimplifiedPart::Kind::kOccluders;
  part.occluder_slots = slots;
  return part;
}

// One lambda for the whole object: its kept prefix and, with settings.occluders, the occluder
// set shadow and sky rays see instead (stochastic/occluders.h), from the far end of the order,
// with the share of secondary rays that see it in whole render::kSecondarySlots.
void simplify_whole(PreparedObject& o, const stochastic::SimplifySettings& s,
                    const stochastic::AggregateView& view, bool occluders, AggregatePlan& a,
                    SimplifiedObject& out) {
  stochastic::SimplifiedAggregate simplified = stochastic::simplify(view, o.statistics, s);
  place(o, simplified);
  a.elements_read = simplified.elements_read;
  a.elements_rendered = simplified.elements_rendered;
  SimplifiedPart kept = aggregate_part(std::move(simplified), view);
  const int slots =
      occluders
          ? slots_of(stochastic::occluder_level(s.lambda, s.transition, 0.0, s.occluder_share).weight)
          : 0;
  if (slots > 0) {
    const stochastic::AggregateView far_end = elements_for(o, s, true);
    stochastic::SimplifiedAggregate occluding;
    stochastic::simplify_occluders_into(far_end, o.statistics, s, occluding);
    place(o, occluding);
    out.occluders.push_back(occluder_part(std::move(occluding), far_end, slots, a));
    a.occluder_weight = double(slots) / render::kSecondarySlots;
    kept.occluder_slots = slots;
  }
  out.parts.push_back(std::move(kept));
}

// Patch by patch (section 3.1): each patch's share of occluder rays follows its own lambda,
// so patches are simplified in groups of equal share, a kept part and an occluder part each.
void simplify_by_patch(PreparedObject& o, const stochastic::SimplifySettings& s,
                       const stochastic::AggregateView& view, bool occluders, AggregatePlan& a,
                       SimplifiedObject& out) {
  const stochastic::PatchBlend* blend = a.patch_blend ? &o.patch_blend : nullptr;
  std::map<int, std::vector<uint32_t>> by_slots;  // ordered: the same parts on any machine
  for (uint32_t p = 0; p < a.patches.size(); ++p) {
    const double w = occluders ? stochastic::patch_occluder_weight(blend, a.patches, p, s.transition)
                               : 0.0;
    by_slots[slots_of(w)].push_back(p);
  }
  double weighted = 0;
  for (const auto& [slots, patches] : by_slots) {
    // One group is every patch: simplified in patch order, as without occluders.
    const std::vector<uint32_t>* selected = by_slots.size() == 1 ? nullptr : &patches;
    stochastic::SimplifiedAggregate simplified = stochastic::simplify_patches(
        view, o.patch_offsets, a.patches, o.statistics, s, blend, selected);
    place(o, simplified);
    a.elements_read += simplified.elements_read;
    a.elements_rendered += simplified.elements_rendered;
    const size_t kept_elements = simplified.elements_rendered;
    SimplifiedPart kept = aggregate_part(std::move(simplified), view, false);
    if (slots > 0) {
      stochastic::SimplifiedAggregate occluding = stochastic::simplify_patch_occluders(
          view, o.patch_offsets, a.patches, o.statistics, s, blend, selected);
      place(o, occluding);
      out.occluders.push_back(occluder_part(std::move(occluding), view, slots, a));
      kept.occluder_slots = slots;
      weighted += double(slots) * double(kept_elements);
    }
    out.parts.push_back(std::move(kept));
  }
  // The element-weighted mean share, for the stats.
  if (a.elements_rendered > 0) {
    a.occluder_weight = weighted / double(a.elements_rendered) / render::kSecondarySlots;
  }
}

// The aggregate's kept elements (and occluders) as `a` plans them.
void simplify_aggregate(PreparedObject& o, AggregatePlan& a, const SimplificationSettings& settings,
                        SimplifiedObject& out) {
  stochastic::SimplifySettings s =
      frame_simplify_settings(settings, o.has_triangle_elements(), a.lambda, a.alpha);
  // The asset's measured share of secondary rays for its kept elements (occluder calibration),
  // or the model's sqrt(lambda) when it has none.
  s.occluder_share = stochastic::calibrated_share(o.statistics.kept_shares, a.lambda);
  auto simplify = [&] {
    const stochastic::AggregateView view = elements_for(o, s, false);
    a.elements_read = a.elements_rendered = a.occluder_elements = 0;
    a.occluder_weight = 0;
    const bool occluders = settings.occluders && o.has_triangle_elements();
    if (a.patches.empty()) {
      simplify_whole(o, s, view, occluders, a, out);
    } else {
      simplify_by_patch(o, s, view, occluders, a, out);
    }
  };
  if (!o.element_file) return simplify();
  // The views point into the element file's mapping, read here and nowhere else (the parts
  // hold copies): a file truncated while this runs is an error naming it, not a SIGBUS. This
  // runs on one thread (objects are simplified in parallel, each by one task), as the guard
  // requires.
  try {
    o.element_file->read_guarded(simplify);
  } catch (const stochastic::ElementFileError& e) {
    throw InputError(e.what());
  }
}

}  // namespace

bool uses_coverage(const SimplificationSettings& settings, bool triangle_elements) {
  return settings.coverage && (triangle_elements || settings.coverage_curves);
}

stochastic::SimplifySettings frame_simplify_settings(const SimplificationSettings& settings,
                                                     bool triangle_elements, double lambda,
                                                     double alpha) {
  stochastic::SimplifySettings s;
  s.lambda = lambda;
  s.transition = settings.transition;
  s.area_correction = settings.area;
  s.depth_correction = settings.depth;
  s.coverage_correction = uses_coverage(settings, triangle_elements);
  s.contrast_correction = settings.contrast;
  s.alpha = alpha;
  return s;
}

double record_progressive_mesh(PreparedObject& o) {
  if (o.progressive || !o.has_mesh()) return 0;
  // Once per object: record the collapse sequence (quadric errors only: the per-level CGAL
  // measurement is for tools that choose levels by error, not by face budget).
  const auto start = std::chrono::steady_clock::now();
  meshlod::ProgressiveSettings recording;
  recording.measure_errors = false;
  const ProgressStep step("recording the progressive mesh of " + o.name + " (" +
                          std::to_string(o.mesh.face_count()) + " faces)");
  o.progressive = std::make_shared<const meshlod::ProgressiveMesh>(
      o.progressive_cache_folder.empty()
          ? meshlod::build_progressive_mesh(o.mesh, recording)
          : meshlod::load_or_build_progressive_mesh(
                o.mesh, recording,
                progressive_cache_file(o.progressive_cache_folder, o.mesh, recording)));
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

SimplifiedObject simplify_object(PreparedObject& o, const render::PinholeCamera& camera,
                                 const SimplificationSettings& settings, int samples_per_pixel,
                                 const ShadowQuery* shadows, const render::ThinLensCamera* lens) {
  return simplify_as_planned(o, plan_object(o, camera, settings, samples_per_pixel, shadows, lens),
                             settings);
}

SimplifiedObject simplify_as_planned(PreparedObject& o, ObjectPlan plan,
                                     const SimplificationSettings& settings) {
  SimplifiedObject out;
  out.plan = std::move(plan);
  if (out.plan.skipped) return out;  // nothing of it is simplified, copied or traced

  if (out.plan.mesh) {
    MeshPlan& m = *out.plan.mesh;
    const meshlod::Mesh* mesh = &o.mesh;
    meshlod::Mesh level;
    if (m.decimated) {
      out.new_level_seconds = record_progressive_mesh(o);
      level = meshlod::extract_for_faces(*o.progressive, m.face_budget);
      // Normals computed at import are computed again on the level (vertex_normals.h).
      if (o.normals_computed && !level.vertex_normals.empty()) recompute_vertex_normals(level);
      mesh = &level;
    }
    SimplifiedPart part;  // element detail
    // One spare float: renderers that read vertices 16 bytes at a time (Embree) can then share
    // the buffer instead of copying it.
    part.positions.reserve(mesh->positions.size() + 1);
    part.positions = mesh->positions;
    part.indices = mesh->indices;
    part.vertex_colors = mesh->vertex_colors;
    part.vertex_normals = mesh->vertex_normals;
    part.texcoords = mesh->texcoords;
    m.faces_rendered = mesh->face_count();
    out.parts.push_back(std::move(part));
  }

  if (out.plan.aggregate) simplify_aggregate(o, *out.plan.aggregate, settings, out);
  return out;
}

}  // namespace thicket::hybrid
