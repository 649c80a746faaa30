// thicket::meshlod internal: the optimal-placement collapse loop (collapse.cpp), in plain data.
// Not part of the public API; used by decimate.cpp and progressive_mesh.cpp.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "meshlod/decimate.h"
#include "meshlod/mesh.h"

namespace thicket::meshlod::detail {

constexpr uint32_t kNone = 0xffffffffu;

// One edge collapse, in the order it happened. Ids are vertex and face indices of the mesh given
// to run_collapses.
struct Collapse {
  uint32_t removed = kNone, kept = kNone;
  float removed_position[3] = {0, 0, 0}, kept_position[3] = {0, 0, 0};  // before the collapse
  float removed_color[3] = {0, 0, 0}, kept_color[3] = {0, 0, 0};        // before (if colours)
  uint32_t faces[2] = {kNone, kNone};  // deleted by this collapse (faces[1] = kNone on a border)
  double cost = 0;                     // quadric error of the collapse
};

struct CollapseRun {
  std::vector<Collapse> collapses;
  // Corners (3 * face + k) that changed from `removed` to `kept` in collapse i are
  // changed_corners[change_begin[i] .. change_begin[i + 1]).
  std::vector<uint32_t> change_begin{0};
  std::vector<uint32_t> changed_corners;
  // After the run: every vertex's and face's last state. A deleted face keeps the corners it had
  // when it was deleted; a removed vertex keeps its position from before its collapse.
  std::vector<float> positions, colors;
  std::vector<uint32_t> corners;
  std::vector<uint8_t> face_alive, vertex_alive;
  size_t faces_alive = 0;
};

// Runs quadric collapses with optimal placement on `mesh`, which must be a repair_mesh output
// (OpenMesh imports every face), until at most target_faces faces remain or no legal collapse is
// left. Records every collapse iff `record`. Settings as validated by decimate().
CollapseRun run_collapses(const Mesh& mesh, const DecimationSettings& settings, size_t target_faces,
                          bool record);

// decimate() for Placement::optimal: repair, run_collapses, export. Fills every field of `result`
// except seconds.
void decimate_optimal(const Mesh& mesh, const DecimationSettings& settings,
                      DecimationResult& result);

// The separating-axis overlap test behind DecimationSettings::prevent_local_intersections:
// true if triangles a and b (9 coordinates each) share any point, touching included.
bool triangles_overlap(const double* a, const double* b);

// Throws std::invalid_argument naming the setting if `settings` is invalid (decimate.cpp).
void validate_decimation_settings(const DecimationSettings& settings);

}  // namespace thicket::meshlod::detail
