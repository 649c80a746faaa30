#include "meshlod/simplify.h"

#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

#include "meshlod/collapse_engine.h"
#include "meshlod/progressive_mesh.h"

namespace thicket::meshlod {

SimplifyResult simplify(const Mesh& mesh, const SimplifyRequest& request) {
  const auto start = std::chrono::steady_clock::now();
  const bool by_faces = request.target_faces > 0, by_error = request.target_error != 0;
  if (by_faces == by_error)
    throw std::invalid_argument(
        "thicket::meshlod::simplify: give exactly one of target_faces (--faces) and target_error "
        "(--error)");
  if (by_error && !(request.target_error > 0 && std::isfinite(request.target_error)))
    throw std::invalid_argument("thicket::meshlod::simplify: target_error = " +
                                std::to_string(request.target_error) + " must be finite and > 0");
  SimplifyResult r;
  r.faces_before = mesh.face_count();
  DecimationSettings d = request.decimation;
  d.placement = Placement::optimal;
  if (by_faces) {
    d.target_faces = request.target_faces;
    // decimate() passes a mesh already within the budget through untouched, unrepaired; simplify
    // always returns a repaired mesh.
    RepairedMesh repaired = repair_mesh(mesh);
    r.repair = repaired.report;
    // decimate() would repair the repaired mesh again (to no effect): the collapses directly,
    // with the distance hold measuring only the end of the run (a one-off request keeps no
    // other level).
    detail::validate_decimation_settings(d);
    DecimationResult dr;
    if (d.target_faces >= repaired.mesh.face_count())
      dr.mesh = std::move(repaired.mesh);
    else
      detail::decimate_repaired(repaired.mesh, d, dr, true);
    r.mesh = std::move(dr.mesh);
    if (!dr.stopped_because.empty())
      r.notes.push_back("stopped above the " + std::to_string(request.target_faces) +
                        " faces asked: " + dr.stopped_because);
    if (dr.inherited_overlaps > 0)
      r.notes.push_back("the input intersects itself: " + std::to_string(dr.inherited_overlaps) +
                        " collapses were taken next to faces that already crossed (those "
                        "crossings may remain; the local test made no new one)");
  } else {
    // The level build_progressive_mesh's measured errors would choose, measuring only the
    // checkpoints down to it (level_for_error_measured), not every one: a one-off request does
    // not keep the sequence, so its other levels' errors would be measured for nothing.
    ProgressiveSettings ps;
    ps.decimation = d;
    ps.measure_errors = false;
    const ProgressiveMesh pm = build_progressive_mesh(mesh, ps);
    r.repair = pm.repair;
    const LevelForError level = level_for_error_measured(pm, request.target_error * pm.diagonal);
    r.mesh = extract_level(pm, level.level);
    r.error_bound = pm.diagonal > 0 ? level.error / pm.diagonal : 0.0;
  }
  r.faces_after = r.mesh.face_count();
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace thicket::meshlod
