// internal: the optimal-placement collapse loop (collapse_engine.cpp), in plain data.
// Not part of the public API; used by decimate.cpp and progressive_mesh.cpp.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "meshlod/attribute_transfer.h"
#include "meshlod/decimate.h"
#include "meshlod/mesh.h"

namespace thicket::meshlod::detail {

constexpr uint32_t kNone = 0xffffffffu;

// One edge collapse, in the order it happened. Ids are vertex and face indices of the mesh given
// to run_collapses.
struct Collapse {
  uint32_t removed = kNone, kept = kNone;
  float removed_position[3] = {0, 0, 0}, kept_position[3] = {0, 0, 0};  // before the collapse
  uint32_t faces[2] = {kNone, kNone};  // deleted by this collapse (faces[1] = kNone on a border)
  double cost = 0;                     // quadric error of the collapse
};

struct CollapseRun {
  AttributeLayout layout;
  std::vector<Collapse> collapses;
  // The attributes of collapse i's removed and kept vertices before it, layout.stride each at
  // layout.stride * i (empty without attributes).
  std::vector<float> removed_attributes, kept_attributes;
  // Corners (3 * face + k) that changed from `removed` to `kept` in collapse i are
  // changed_corners[change_begin[i] .. change_begin[i + 1]).
  std::vector<uint32_t> change_begin{0};
  std::vector<uint32_t> changed_corners;
  // After the run: every vertex's and face's last state. A deleted face keeps the corners it had
  // when it was deleted; a removed vertex keeps its position and attributes from before its
  // collapse.
  std::vector<float> positions, attributes;
  std::vector<uint32_t> corners;
  std::vector<uint8_t> face_alive, vertex_alive;
  size_t faces_alive = 0;
  size_t seam_vertices = 0;  // vertices locked by DecimationSettings::lock_seams
  // As in DecimationResult (for the target given to run_collapses).
  std::string stopped_because;
  size_t fallback_collapses = 0, inherited_overlaps = 0, deferred_collapses = 0, held_collapses = 0;
};

// Runs quadric collapses with optimal placement on `mesh`, which must be a repair_mesh output
// (OpenMesh imports every face), until at most target_faces faces remain or no legal collapse is
// left. Records every collapse iff `record`. Settings as validated by decimate(). `one_off`: the
// distance hold measures only the end of the run (collapse_engine.cpp, kMeasureWindow).
CollapseRun run_collapses(const Mesh& mesh, const DecimationSettings& settings, size_t target_faces,
                          bool record, bool one_off = false);

// decimate() for Placement::optimal: repair, run_collapses, export. Fills every field of `result`
// except seconds.
void decimate_optimal(const Mesh& mesh, const DecimationSettings& settings,
                      DecimationResult& result);

// decimate_optimal without the repair, for a repair_mesh output (simplify() repairs first, with
// its own non-manifold limit; repairing that again would change nothing and cost a tenth of the
// decimation time). Settings as validated by decimate(); target_faces below the face count.
// `one_off` as for run_collapses: simplify() passes true, decimate() false.
void decimate_repaired(const Mesh& mesh, const DecimationSettings& settings,
                       DecimationResult& result, bool one_off);

// The separating-axis overlap test (triangle_geometry.cpp) behind DecimationSettings::prevent_local_intersections:
// true if triangles a and b (9 coordinates each) share any point, touching included.
bool triangles_overlap(const double* a, const double* b);

// For each vertex of `mesh` (repair.cpp): 1 if the mesh has vertex attributes and another vertex
// has the same position (equal coordinates), the copies an attribute seam makes (see Mesh); all 0
// for a mesh of positions only (coincident vertices there are an unwelded crack, decimated like
// any boundary). Seam vertices are those of them on the boundary.
std::vector<uint8_t> coincident_vertices(const Mesh& mesh);

// Throws std::invalid_argument naming the setting if `settings` is invalid (decimate.cpp).
void validate_decimation_settings(const DecimationSettings& settings);

}  // namespace thicket::meshlod::detail
