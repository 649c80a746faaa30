// thicket::meshlod: geometric error between a reference mesh and its simplification (CGAL).
#pragma once

#include <cstddef>

#include "meshlod/mesh.h"

namespace thicket::meshlod {

struct MeshError {
  // Symmetric Hausdorff distance (max of both directions), relative to the reference's bbox
  // diagonal.
  double hausdorff = 0;
  // RMS of point-to-surface distances (both directions pooled), relative to the diagonal.
  double rms = 0;
  // The reference's bounding-box diagonal (absolute units).
  double diagonal = 0;
};

// Samples points on each mesh and measures each point's distance to the other mesh's surface
// (CGAL AABB tree). Samples are every vertex plus a regular grid inside every triangle
// (CGAL::Polygon_mesh_processing::sample_triangle_soup, grid sampling), with a grid spacing chosen
// from the reference's area so that each mesh gets about 100k face samples: no random numbers, so
// the result is deterministic and independent of the thread count. Both meshes are read as
// triangle soups (non-manifold input is fine); zero-area triangles are ignored as targets.
// Distance to a surface is 1-Lipschitz, so the sampled Hausdorff distance underestimates the true
// one by at most the distance from any surface point to its nearest sample: about one grid spacing
// (sqrt(reference area / 1e5), ~0.3 % of the diagonal for a sphere); in practice far less.
// Cost: one AABB query per sample, ~0.1-0.5 s for two 50k-face meshes (TBB-parallel).
// Throws std::invalid_argument if a mesh is malformed (see validate_mesh), has no triangle of
// non-zero area, or the reference's bounding box has zero diagonal.
MeshError measure_error(const Mesh& reference, const Mesh& simplified);

struct MeshCheck {
  // Every triangle could be added to a CGAL::Surface_mesh (no third face on an edge, consistent
  // orientation, no complex vertex) and CGAL::is_valid_polygon_mesh accepts the result.
  bool manifold = false;
  size_t faces_not_added = 0;  // triangles Surface_mesh refused (degenerate or non-manifold)
  // CGAL::Polygon_mesh_processing::does_self_intersect on the faces that were added: two
  // triangles meet other than at a shared edge or vertex (exact predicates).
  bool self_intersects = false;
};

// Manifoldness and self-intersection of `mesh` with CGAL, for tests and benchmarks of decimation
// output. Vertices no triangle references are ignored. Throws std::invalid_argument if the mesh is malformed (validate_mesh).
MeshCheck check_mesh(const Mesh& mesh);

}  // namespace thicket::meshlod
