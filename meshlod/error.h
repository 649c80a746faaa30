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

}  // namespace thicket::meshlod
