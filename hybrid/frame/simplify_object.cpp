#include "hybrid/frame/simplify_object.h"

#include <chrono>
#include <memory>

#include "hybrid/frame/placement.h"
#include "hybrid/input_error.h"
#include "meshlod/progressive_mesh.h"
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
      if (!o.progressive) {
        // Once per object: record the collapse sequence (quadric errors only: the per-level
        // CGAL measurement is for tools that choose levels by error, not by face budget).
        const auto start = std::chrono::steady_clock::now();
        meshlod::ProgressiveSettings recording;
        recording.measure_errors = false;
        o.progressive = std::make_shared<const meshlod::ProgressiveMesh>(
            o.progressive_cache.empty()
                ? meshlod::build_progressive_mesh(o.mesh, recording)
                : meshlod::load_or_build_progressive_mesh(o.mesh, recording, o.progressive_cache));
        out.new_level_seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      }
      level = meshlod::extract_for_faces(*o.progressive, m.face_budget);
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

  if (out.plan.aggregate) {
    AggregatePlan& a = *out.plan.aggregate;
    stochastic::SimplifySettings s;
    s.lambda = a.lambda;
    s.transition = settings.transition;
    s.area_correction = settings.area;
    s.depth_correction = settings.depth;
    s.contrast_correction = settings.contrast;
    s.alpha = a.alpha;
    // From an element file only the prefix this lambda needs is mapped in and read.
    stochastic::AggregateView view;
    try {
      view = o.element_file ? o.element_file->prefix_for(s.lambda, s.transition)
                            : stochastic::view_of(o.aggregate);
    } catch (const stochastic::ElementFileError& e) {
      throw InputError(e.what());  // a corrupted chunk is the file's fault, found when read
    }
    const bool per_patch = !a.patches.empty();
    stochastic::SimplifiedAggregate simplified =
        per_patch ? stochastic::simplify_patches(view, o.patch_offsets, a.patches, o.statistics, s,
                                                 a.patch_blend ? &o.patch_blend : nullptr)
                  : stochastic::simplify(view, o.statistics, s);
    const ObjectPlacement placement{o.position, o.scale};
    if (o.element_file && !placement.is_identity()) {
      // An element file is stored in its own space: what the frame read is placed now.
      placement.place_points(simplified.positions);
      placement.place_curve_points(simplified.curve_points);
    }
    a.elements_read = simplified.elements_read;
    a.elements_rendered = simplified.elements_rendered;
    SimplifiedPart part = aggregate_part(std::move(simplified), view, !per_patch);
    out.parts.push_back(std::move(part));
  }
  return out;
}

}  // namespace thicket::hybrid
