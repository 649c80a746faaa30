// thicket::meshlod: what `thicket simplify MESH -o OUT [--faces N | --error E]` runs.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "meshlod/decimate.h"
#include "meshlod/mesh.h"
#include "meshlod/repair.h"

namespace thicket::meshlod {

struct SimplifyRequest {
  // Exactly one of the two targets must be set (> 0).
  // --faces N: at most N faces (decimate() with optimal placement; faces_after may stay above N
  // when the constraints run out of legal collapses).
  size_t target_faces = 0;
  // --error E: the coarsest level whose measured symmetric Hausdorff error is at most E times the
  // input's bounding-box diagonal (like meshopt_simplify's target_error: 0.01 = 1 % of the
  // extent). Builds the progressive mesh (progressive_mesh.h) and picks the level by error.
  double target_error = 0;
  // Collapse constraints; target_faces and placement inside are ignored.
  DecimationSettings decimation;
};

struct SimplifyResult {
  Mesh mesh;
  RepairReport repair;  // what was removed from the input before decimating
  size_t faces_before = 0, faces_after = 0;
  // --error only: the recorded error of the chosen level, relative to the diagonal (<= the
  // request); 0 for --faces (measure it with measure_error).
  double error_bound = 0;
  double seconds = 0;  // wall-clock time of the call
  // What the caller should tell the user, one sentence each: why --faces stopped above the count
  // asked (DecimationResult::stopped_because), and that the input intersected itself where
  // collapses were taken (DecimationResult::inherited_overlaps). Empty when there is nothing to
  // say.
  std::vector<std::string> notes;
};

// Throws std::invalid_argument for malformed or unrepairable input (repair_mesh), invalid settings,
// or a request with neither or both targets set, or a negative/NaN target_error.
SimplifyResult simplify(const Mesh& mesh, const SimplifyRequest& request);

}  // namespace thicket::meshlod
