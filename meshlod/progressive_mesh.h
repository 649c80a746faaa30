// thicket::meshlod: a mesh's decimation computed once, any level extracted per frame.
//
// H. Hoppe, "Progressive Meshes", SIGGRAPH 1996: the collapse sequence of decimate()'s optimal
// placement, run to the end once, stored backwards as a base mesh plus vertex splits. Vertices
// and faces are numbered in the order the splits create them, so every level's vertices and
// faces are prefixes of the arrays below, and extracting a level copies those prefixes and
// replays its splits: time and memory proportional to the output, nothing proportional to the
// input. Level k = the base mesh plus the first k splits; level split_count() = the input
// (after repair_mesh).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "meshlod/decimate.h"
#include "meshlod/mesh.h"
#include "meshlod/repair.h"

namespace thicket::meshlod {

struct ProgressiveSettings {
  // Constraints of every collapse; target_faces is ignored (the sequence runs as far as the
  // constraints allow) and placement must be Placement::optimal.
  DecimationSettings decimation;
  // Each level's error is measured with measure_error (CGAL, symmetric Hausdorff) at checkpoint
  // levels, the coarsest (base) and then every level with ~1/2, 1/4, 1/8, ... of the input's
  // faces; a level between two checkpoints is given the error of the coarser one, so a level
  // chosen by error is never worse than its recorded error at the checkpoints (between them the
  // error is interpolated conservatively, assuming error does not fall as faces are removed).
  // Costs ~0.1-0.5 s per checkpoint for a 50k-face mesh. false: errors come from the quadrics
  // (sqrt of the largest collapse cost so far over the input's area per vertex: an RMS-like
  // estimate, cheap but not a bound).
  bool measure_errors = true;
};

struct ProgressiveMesh {
  // Vertices in creation order; vertex i's position (and attributes) when it is created: for
  // i < base_vertex_count its position in the base mesh. Each attribute array is empty iff the
  // input had no such attribute.
  std::vector<float> positions;  // 3 per vertex
  std::vector<float> colors;     // empty, or 3 per vertex
  std::vector<float> normals;    // empty, or 3 per vertex
  std::vector<float> texcoords;  // empty, or 2 per vertex
  // Faces in creation order, with the corners they have when created.
  std::vector<uint32_t> indices;  // 3 per face
  size_t base_vertex_count = 0, base_face_count = 0;

  // Split k creates vertex base_vertex_count + k and faces [face_end[k-1], face_end[k]) (face_end
  // of split -1 = base_face_count), moves vertex split_vertex[k] to split_position[3k..3k+2]
  // (its attributes to split_color, split_normal, split_texcoord), and points corners
  // changed_corners[change_begin[k]..change_begin[k+1]) (3 * face + corner) at the new vertex.
  std::vector<uint32_t> split_vertex;
  std::vector<float> split_position;  // 3 per split
  std::vector<float> split_color;     // empty, or 3 per split
  std::vector<float> split_normal;    // empty, or 3 per split
  std::vector<float> split_texcoord;  // empty, or 2 per split
  std::vector<uint32_t> face_end;     // 1 per split, increasing
  std::vector<uint32_t> change_begin{0};  // split_count() + 1
  std::vector<uint32_t> changed_corners;

  // level_error[k]: the error of level k in the input's units (see ProgressiveSettings), never
  // increasing with k; level_error[split_count()] = 0.
  std::vector<double> level_error;
  double diagonal = 0;            // the input's bounding-box diagonal
  RepairReport repair;            // what repair_mesh did to the input first
  uint64_t source_fingerprint = 0;  // progressive_fingerprint(input, settings)

  size_t split_count() const { return split_vertex.size(); }
  size_t level_count() const { return split_count() + 1; }
  size_t face_count(size_t level) const {
    return level == 0 ? base_face_count : face_end[level - 1];
  }
  size_t vertex_count(size_t level) const { return base_vertex_count + level; }
};

// Repairs `mesh` (repair_mesh, default settings), runs the optimal-placement collapse loop to the
// end and records it. Deterministic. Throws std::invalid_argument as decimate() does, or if
// settings.decimation.placement is not Placement::optimal.
ProgressiveMesh build_progressive_mesh(const Mesh& mesh, const ProgressiveSettings& settings = {});

// The finest level with at most target_faces faces (the base level if even it has more).
size_t level_for_faces(const ProgressiveMesh& pm, size_t target_faces);
// The coarsest level whose level_error is <= max_error (input units); split_count() (the input)
// if max_error < every recorded non-zero error. Throws std::invalid_argument if max_error < 0
// or NaN.
size_t level_for_error(const ProgressiveMesh& pm, double max_error);

// level_for_error of the same mesh built with measure_errors = true, without measuring every
// checkpoint: `pm` may be built with measure_errors = false (its level_error is not read), and
// the checkpoints are measured from fine to coarse until the first whose error exceeds
// max_error. For a one-off request (thicket simplify --error) that measures the checkpoints finer
// than the answer plus one, instead of all of them (each ~0.1-0.5 s on a 50k-face mesh).
// `error` is the chosen level's error as build_progressive_mesh would record it (input units; 0
// for the input itself). Throws std::invalid_argument if max_error < 0 or NaN.
struct LevelForError {
  size_t level = 0;
  double error = 0;
};
LevelForError level_for_error_measured(const ProgressiveMesh& pm, double max_error);

// Level `level` (<= split_count()) as a plain mesh: vertex_count(level) vertices and
// face_count(level) faces, each attribute (colours, normals, texcoords) iff the input had it. At
// level_for_faces(pm, n) it equals decimate(mesh, {target_faces = n}) with the same settings, up to
// the order of vertices. O(output) time. Throws std::out_of_range for a level past the end.
Mesh extract_level(const ProgressiveMesh& pm, size_t level);
// extract_level(pm, level_for_faces(pm, target_faces)).
Mesh extract_for_faces(const ProgressiveMesh& pm, size_t target_faces);

// Hash (FNV-1a 64) of the mesh's arrays and of every setting that changes the result: a cache
// whose fingerprint differs from this was built from another mesh or other settings.
uint64_t progressive_fingerprint(const Mesh& mesh, const ProgressiveSettings& settings);

// Cache file: versioned little-endian binary ("THKPM" magic, format version, sizes, FNV-1a
// checksum of the payload). save writes `path`.tmp and renames it over `path`, so a reader never
// sees a half-written file. Throws std::runtime_error naming the path on any I/O failure.
// Format versions: 2 added RepairReport::reoriented_faces; 3 (current) normals and texture
// coordinates. A file of another version is refused by load_progressive_mesh as stale, and
// load_or_build_progressive_mesh then rebuilds it and overwrites it with the current version.
void save_progressive_mesh(const ProgressiveMesh& pm, const std::string& path);
// Throws std::runtime_error naming the path and the problem (missing, not a thicket cache, other
// format version, truncated, checksum mismatch, inconsistent contents); never returns a
// ProgressiveMesh whose extraction could read out of bounds.
ProgressiveMesh load_progressive_mesh(const std::string& path);

// The cache file beside an asset: asset_path + ".thkpm".
std::string progressive_cache_path(const std::string& asset_path);

// Loads the cache at cache_path if it is valid and its fingerprint matches (mesh, settings);
// otherwise builds the progressive mesh and saves it there (a failure to save is not an error:
// the mesh is still returned). *loaded (optional) says which happened.
ProgressiveMesh load_or_build_progressive_mesh(const Mesh& mesh,
                                               const ProgressiveSettings& settings,
                                               const std::string& cache_path,
                                               bool* loaded = nullptr);

}  // namespace thicket::meshlod
