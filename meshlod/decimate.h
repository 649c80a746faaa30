// thicket::meshlod: quadric-error decimation of connected meshes (OpenMesh).
//
// Edge collapses ordered by the quadric error metric of
//   M. Garland, P. Heckbert, "Surface Simplification Using Quadric Error Metrics", SIGGRAPH 1997:
// face-plane quadrics plus the paper's boundary planes (so open meshes do not erode from their
// edges). Two placements of the vertex a collapse keeps:
// - Placement::optimal (default): the point minimising the summed quadric (the paper's 3x3 solve),
//   or the best point on the edge when that system is ill-conditioned. Own collapse loop on
//   OpenMesh's TriMesh (collapse_engine.cpp), using OpenMesh's halfedge collapse and its legality test.
// - Placement::input_vertex: OpenMesh's DecimaterT (decimate.cpp) with area-weighted quadrics; a
//   collapse moves a vertex onto a neighbour, so every output vertex is an input vertex (see
//   DecimationResult::source_vertex).
// Vertex attributes (Mesh: colours, normals, texture coordinates) do not change the collapse
// order. With optimal placement a kept vertex that moves gets the input's attributes at the input
// surface point nearest its new position (barycentric on that input triangle; normals
// renormalised), and a collapse that would fold a face over in texture space (its uv triangle's
// orientation flips or its uv area vanishes) is refused, like a normal flip. With input_vertex
// placement attributes are copied (and there is no texture-space test: DecimaterT's modules see
// positions only). Attribute seams: see Mesh and DecimationSettings::lock_seams.
// Cost of attributes: see bench/meshlod.md.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "meshlod/mesh.h"

namespace thicket::meshlod {

enum class Placement {
  optimal,       // quadric-optimal position; attributes interpolated there (see Mesh)
  input_vertex,  // OpenMesh DecimaterT: kept vertices stay where they were
};

struct DecimationSettings {
  // Stop when the mesh has at most this many faces. 0 = collapse as far as the constraints allow.
  // A target >= the input's face count returns the input untouched (no import, no collapse).
  size_t target_faces = 0;
  // Normal-flip protection: a collapse is refused if it turns a remaining face's normal by more
  // than this many degrees from its current normal (OpenMesh ModNormalFlippingT; the same test in
  // collapse_engine.cpp for Placement::optimal, which also refuses any collapse creating a zero-area
  // face) or from the input surface it stands for (cumulative, so faces cannot drift over in
  // steps; for Placement::optimal: from its own input normal and from each of its corners' summed
  // input normals, the area-weighted normals of the input faces around the vertices collapsed
  // into it; for DecimaterT: from its own input normal). On a
  // heightfield whose input normals tilt at most T from up, T + this < 90 guarantees no face of
  // the output points down. In (0, 180]; 180 disables both checks.
  double max_normal_deviation_degrees = 45.0;
  // Triangle-quality limit (OpenMesh ModAspectRatioT, or its rule in collapse_engine.cpp for
  // Placement::optimal; aspect = longest edge / its height, 1.15 for
  // an equilateral triangle, 2 for a grid's right triangle): a collapse that makes the worst
  // triangle around it worse than this and worse than before is refused (Placement::input_vertex)
  // or deferred (Placement::optimal, see aspect_penalty). 0 = no limit; otherwise >= 1.2.
  // Default 20: on the test terrain at 10 % of the faces, where unlimited collapses leave a worst
  // aspect of 47.5 (optimal placement; 85 with DecimaterT), the limit gives 18.8 (deferring or
  // refusing; 19 with DecimaterT), with the same Hausdorff and RMS error; slivers hurt shading
  // and ray-tracing BVHs.
  double max_aspect_ratio = 20.0;
  // Placement::optimal only: what max_aspect_ratio does to a collapse beyond it. Finite: the
  // collapse is deferred, not refused: it goes back into the queue at this many times its
  // quadric cost, so it is taken only when nothing queued is cheaper than that, and then only
  // the aspect-ratio limit is waived (normals, topology, zero area and the intersection test
  // still apply). A collapse of no error (inside a flat piece
  // of a CAD surface) stays free; one along a crease waits until the collapses within the limit
  // cost twice as much. So an output can have triangles beyond the limit where they are much
  // cheaper in error than the alternatives: refusing them held CGAL's blade.off (flat pieces) at
  // 4,000-16,000x CGAL Garland-Heckbert's Hausdorff distance at 10 % and 2 % of the faces;
  // deferred, 1.02x (bench/meshlod.md). On a smooth surface the limit still binds (the
  // terrain above). 1.5 let the terrain's worst triangle reach 29.4. INFINITY: refused, as
  // DecimaterT's ModAspectRatioT does; then an input without worse triangles gives an output
  // without them. >= 1.
  double aspect_penalty = 2.0;
  // Keep boundary vertices fixed (terrain tile edges, cracks between tiles). Without it the
  // boundary is decimated too, held near its place by the boundary planes but not exactly.
  bool lock_boundary = false;
  // Keep attribute seams closed (see Mesh): in a mesh with vertex attributes, a boundary vertex
  // whose position equals another vertex's (equal coordinates) is locked, so both sides of a UV seam or a split hard edge keep
  // their input vertices and stay watertight. The seam's edges then stay as fine as in the input,
  // which can stop decimation above target_faces when seams are a large part of the mesh. false:
  // each side is decimated on its own like any open boundary, held near its place by the boundary
  // planes only, so the sides drift apart and the seam opens into a crack of up to about the
  // decimation error. Either way no attribute is interpolated across a seam.
  // (A mesh of positions only has no seams: its coincident vertices are an unwelded crack and are
  // decimated like any boundary.)
  bool lock_seams = true;
  // Placement::optimal only: the weight of a boundary edge's constraint plane (through the edge,
  // perpendicular to its face; Garland & Heckbert section 6.1) against a face plane's 1 (or, with
  // area_weighted_quadrics, against the face's area: the plane then weighs this times the edge's
  // squared length). Large enough that an open boundary moves along itself and holes keep their
  // outline; CGAL's Garland-Heckbert policies use the same 100 (their discontinuity multiplier).
  // With 1 the boundary of an open mesh erodes inward (tests/meshlod/boundary_test.cpp). > 0.
  double boundary_weight = 100.0;
  Placement placement = Placement::optimal;
  // Placement::optimal only. false: every face plane (and boundary plane) counts once, as in
  // Garland & Heckbert's paper and CGAL's GarlandHeckbert_plane_policies. true: planes weighted by
  // their face's area, which favours large faces (RMS ~10 % lower) but lets small, sharply curved
  // details go first (Hausdorff higher). Measured on armadillo at 50 / 10 / 1 % (bench/meshlod.md):
  // Hausdorff 6.5e-4 / 3.0e-3 / 2.0e-2 unweighted, 8.5e-4 / 3.5e-3 / 2.1e-2 area-weighted.
  bool area_weighted_quadrics = false;
  // Placement::optimal only: refuse a collapse whose new faces would cut through another face
  // of the mesh (separating-axis test; neighbours sharing a corner are shrunk by 1e-4 towards
  // their centroids first, so only real crossings count). Tested: the faces of the two rings
  // around the collapsed edge and, when at most 4,096 faces are left or the new faces reach out
  // of those faces' box, every face whose bounding box meets a new face's, wherever it is on the
  // surface: another strand of a knot, the other wall of a thin part, another component
  // (collapse_engine.cpp, face_tree.h). So below 4,096 faces an input without self-intersections
  // gives outputs, and progressive-mesh levels, without them (up to the test's double-precision
  // arithmetic); above, a face of another part of the surface inside the two rings' box is not
  // seen (testing every collapse so cost 18-25 % of the decimation time). CGAL's exact
  // Polygon_mesh_processing::does_self_intersect finds no new intersection in bench/meshlod.md's
  // 29 meshes at 10 / 2 / 0.5 %, where the two rings alone left one (knot1.off at 0.5 %) and no
  // test at all several (joint.off, rotor.off, femur.off at 10 %). A crossing with a face that
  // already crossed a face around the collapse before it does not count
  // (DecimationResult::inherited_overlaps): it continues an intersection the input had, and
  // counting it froze the neighbourhood of every intersection in the input. Cost: see
  // bench/meshlod.md ("The intersection test"). (The name is from when only the two rings were
  // tested.)
  bool prevent_local_intersections = true;
  // Placement::optimal only: the distance hold. Each collapse the other rules allow is measured
  // against the input surface, both ways: the largest distance from a few points of its new
  // faces (the kept vertex and the thirds of the fan's faces) to the input faces under them,
  // and from the input vertices merged into the collapsed edge to the new faces. A collapse
  // farther, either way, than this many times the largest such distance of the collapses taken
  // so far goes back into the queue once, at twice its quadric cost, and is taken when it comes
  // off again. The quadric cost measures the kept vertex against the planes merged into it,
  // not the new faces against the surface: a fan can cut across a curved region with its
  // corners on the surface. Near the end of a decimation, where costs are close together, one
  // such collapse set the Hausdorff distance alone (CGAL's turbine.off at 10 % of the faces:
  // 1.34x CGAL Garland-Heckbert's, with every other face within CGAL's error; bull.off at 2 %:
  // 1.34x); held back, collapses that keep the surface closer come first (1.00x and 1.03x;
  // over 29 meshes of CGAL's data set the worst ratio at 10 % and 2 % went from 1.34x to 1.09x,
  // bench/meshlod.md). Collapses whose ends stand for fewer than 4 input vertices together are
  // not measured. Costs 25-38 % of the decimation time (CGAL's meshes over 40,000 faces, 10 %).
  // simplify() (a one-off target) measures only the collapses from 2x the target faces on, and
  // holds from 1.5x (`thicket simplify --faces`: 18-23 % less CPU time over 50,000 faces, the
  // worst ratios over the 29 meshes still within 1.2x).
  // 0 = off; otherwise >= 1.
  double distance_hold = 1.25;
};

struct DecimationResult {
  Mesh mesh;  // each attribute (colours, normals, texcoords) is filled iff the input had it
  size_t faces_before = 0, faces_after = 0;
  double seconds = 0;  // wall-clock time of the whole call (import, decimation, export)
  // Input triangles OpenMesh could not import: degenerate (a repeated index), duplicate (optimal
  // placement only: see repair_mesh) or at a non-manifold ("complex") vertex or edge. They are
  // absent from the output; faces_before counts them.
  size_t faces_rejected_on_import = 0;
  // Placement::input_vertex, or a pass-through (empty otherwise): for each output vertex, the index
  // of the input vertex it is (collapses keep input vertices, so positions and attributes are
  // copied exactly). Use it to carry any other per-vertex attribute.
  std::vector<uint32_t> source_vertex;
  // Input vertices locked as seam vertices (DecimationSettings::lock_seams); 0 for a
  // pass-through.
  size_t seam_vertices = 0;
  // Placement::optimal, faces_after > target_faces: why the collapses ran out, in words (which
  // constraint or the topology: boundary loops of three edges, locked vertices); empty when the
  // target was reached.
  std::string stopped_because;
  // Placement::optimal: collapses taken at a fallback position (an end or the midpoint of the
  // edge) because the quadric-optimal one was vetoed, and collapses whose new faces cross a face
  // the intersection test let pass because that face already crossed a face around the collapse
  // before it (an intersection the input had).
  size_t fallback_collapses = 0, inherited_overlaps = 0;
  // Placement::optimal: collapses taken beyond max_aspect_ratio after their deferral
  // (DecimationSettings::aspect_penalty), which made slivers.
  size_t deferred_collapses = 0;
  // Placement::optimal: collapses taken after the distance hold sent them back once
  // (DecimationSettings::distance_hold).
  size_t held_collapses = 0;
};

// Decimates `mesh` to at most settings.target_faces faces, unless the constraints (normal flips,
// aspect ratio, locked boundary) or the topology run out of legal collapses first: then
// faces_after > target_faces, that is the best this mesh allows under these settings, and
// (optimal placement) stopped_because says which. With optimal placement a collapse whose
// quadric-optimal position is vetoed is retried at the edge's ends and midpoint, in order of
// their cost, before the edge is given up (until its neighbourhood changes). On a
// closed manifold every collapse removes 2 faces, so faces_after is target_faces or one less.
// Placement::input_vertex: output vertices are the input vertices still referenced by a face, in
// input order. Placement::optimal: the input is first cleaned by repair_mesh (without its
// non-manifold limit: what OpenMesh cannot hold is dropped and counted in
// faces_rejected_on_import, as on the DecimaterT path); output faces keep the input's order and
// winding; the output is the same mesh
// extract_level(build_progressive_mesh(mesh, settings), faces_after) gives, up to vertex order.
// Deterministic. Distinct calls may run concurrently.
// Throws std::invalid_argument for malformed input (see validate_mesh) or invalid settings.
DecimationResult decimate(const Mesh& mesh, const DecimationSettings& settings);

}  // namespace thicket::meshlod
