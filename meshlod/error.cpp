// Sampled symmetric Hausdorff and RMS distance between two triangle meshes, and manifoldness and
// self-intersection checks, with CGAL:
// Polygon_mesh_processing::sample_triangle_soup (grid sampling) for the samples and an AABB tree
// of the other mesh's triangles for the point-to-surface distances. This is the only translation
// unit of thicket that includes CGAL: its headers cost ~25 s and 1.5 GB to compile.
#include "meshlod/error.h"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Polygon_mesh_processing/distance.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/helpers.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace thicket::meshlod {
namespace {

using K = CGAL::Simple_cartesian<double>;
using Point = K::Point_3;
using Triangle = K::Triangle_3;
using Primitive = CGAL::AABB_triangle_primitive<K, std::vector<Triangle>::const_iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;

// Face samples per mesh the grid spacing aims at. 1e5 keeps the sampling error of a 50k-face
// mesh around a few 1e-3 of its diagonal (bound) while one measurement stays well under a second.
constexpr double kFaceSamples = 1e5;

// One mesh as CGAL sees it: a triangle soup in double precision.
struct Soup {
  std::vector<Point> points;                 // all input vertices (indices stay valid)
  std::vector<std::array<size_t, 3>> faces;  // all input triangles
  std::vector<Triangle> triangles;           // the non-degenerate ones, for the AABB tree
  std::vector<Point> used_vertices;          // vertices some triangle references
  double area = 0;

  Soup(const Mesh& mesh, const char* what) {
    validate_mesh(mesh, what);
    points.reserve(mesh.vertex_count());
    for (size_t v = 0; v < mesh.vertex_count(); ++v)
      points.emplace_back(mesh.positions[3 * v], mesh.positions[3 * v + 1],
                          mesh.positions[3 * v + 2]);
    std::vector<char> used(points.size(), 0);
    faces.reserve(mesh.face_count());
    for (size_t f = 0; f < mesh.face_count(); ++f) {
      const std::array<size_t, 3> t = {mesh.indices[3 * f], mesh.indices[3 * f + 1],
                                       mesh.indices[3 * f + 2]};
      faces.push_back(t);
      for (size_t v : t) used[v] = 1;
      const Triangle tri(points[t[0]], points[t[1]], points[t[2]]);
      // Exactly zero area only: CGAL's point-triangle distance needs a plane; slivers are fine.
      const double a2 = CGAL::cross_product(tri[1] - tri[0], tri[2] - tri[0]).squared_length();
      if (a2 > 0.0) {
        triangles.push_back(tri);
        area += 0.5 * std::sqrt(a2);
      }
    }
    if (triangles.empty())
      throw std::invalid_argument(std::string("thicket::meshlod::measure_error: ") + what +
                                  " has no triangle of non-zero area");
    for (size_t v = 0; v < points.size(); ++v)
      if (used[v]) used_vertices.push_back(points[v]);
  }

  // Vertices (unreferenced ones are not on the surface, so they are skipped) plus a grid inside
  // every triangle.
  std::vector<Point> samples(double grid_spacing) const {
    std::vector<Point> out = used_vertices;
    namespace PMP = CGAL::Polygon_mesh_processing;
    PMP::sample_triangle_soup(points, faces, std::back_inserter(out),
                              CGAL::parameters::use_grid_sampling(true)
                                  .grid_spacing(grid_spacing)
                                  .do_sample_vertices(false));
    return out;
  }
};

// Squared distance from every sample to the tree's surface, in sample order.
std::vector<double> squared_distances(const std::vector<Point>& samples, const Tree& tree) {
  std::vector<double> d2(samples.size());
  tbb::parallel_for(tbb::blocked_range<size_t>(0, samples.size(), 1024),
                    [&](const tbb::blocked_range<size_t>& r) {
                      for (size_t i = r.begin(); i != r.end(); ++i)
                        d2[i] = tree.squared_distance(samples[i]);
                    });
  return d2;
}

}  // namespace

MeshError measure_error(const Mesh& reference, const Mesh& simplified) {
  const Soup ref(reference, "reference");
  const Soup simp(simplified, "simplified");

  const CGAL::Bbox_3 box = CGAL::bbox_3(ref.used_vertices.begin(), ref.used_vertices.end());
  MeshError e;
  e.diagonal = std::sqrt((box.xmax() - box.xmin()) * (box.xmax() - box.xmin()) +
                         (box.ymax() - box.ymin()) * (box.ymax() - box.ymin()) +
                         (box.zmax() - box.zmin()) * (box.zmax() - box.zmin()));
  if (!(e.diagonal > 0.0))
    throw std::invalid_argument(
        "thicket::meshlod::measure_error: the reference's bounding box has zero diagonal");

  // One spacing from the reference's area for both meshes, so the two directions sample alike;
  // widened for a mesh of much larger area so its sample count stays bounded.
  const double spacing = std::sqrt(ref.area / kFaceSamples);
  const double simp_spacing = std::max(spacing, std::sqrt(simp.area / kFaceSamples));

  Tree ref_tree(ref.triangles.begin(), ref.triangles.end());
  Tree simp_tree(simp.triangles.begin(), simp.triangles.end());
  // Build both trees (and their distance-query search trees) up front rather than lazily on the
  // first query: the parallel queries are then read-only.
  for (Tree* tree : {&ref_tree, &simp_tree}) {
    tree->build();
    tree->accelerate_distance_queries();
  }

  const std::vector<double> forward = squared_distances(ref.samples(spacing), simp_tree);
  const std::vector<double> backward = squared_distances(simp.samples(simp_spacing), ref_tree);

  // Sequential reductions in sample order: the same bits on any thread count.
  double max_d2 = 0, sum_d2 = 0;
  for (const auto* d2s : {&forward, &backward})
    for (double d2 : *d2s) {
      max_d2 = std::max(max_d2, d2);
      sum_d2 += d2;
    }
  const double n = static_cast<double>(forward.size() + backward.size());
  e.hausdorff = std::sqrt(max_d2) / e.diagonal;
  e.rms = std::sqrt(sum_d2 / n) / e.diagonal;
  return e;
}

MeshCheck check_mesh(const Mesh& mesh) {
  validate_mesh(mesh, "check_mesh: mesh");
  using SurfaceMesh = CGAL::Surface_mesh<Point>;
  using VI = SurfaceMesh::Vertex_index;
  SurfaceMesh sm;
  sm.reserve(SurfaceMesh::size_type(mesh.vertex_count()), SurfaceMesh::size_type(3 * mesh.face_count()),
             SurfaceMesh::size_type(mesh.face_count()));
  // Only referenced vertices: an unused vertex (meshopt_simplify keeps the whole vertex buffer)
  // is not part of the surface, though is_valid_polygon_mesh would reject it.
  std::vector<uint32_t> remap(mesh.vertex_count(), std::numeric_limits<uint32_t>::max());
  for (const uint32_t v : mesh.indices) remap[v] = 0;
  for (size_t v = 0; v < mesh.vertex_count(); ++v)
    if (remap[v] == 0)
      remap[v] = uint32_t(sm.add_vertex(
          Point(mesh.positions[3 * v], mesh.positions[3 * v + 1], mesh.positions[3 * v + 2])));
  MeshCheck c;
  for (size_t f = 0; f < mesh.face_count(); ++f) {
    const uint32_t* t = &mesh.indices[3 * f];
    if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0] ||
        sm.add_face(VI(remap[t[0]]), VI(remap[t[1]]), VI(remap[t[2]])) ==
            SurfaceMesh::null_face())
      ++c.faces_not_added;
  }
  c.manifold = c.faces_not_added == 0 && CGAL::is_valid_polygon_mesh(sm);
  c.self_intersects = CGAL::Polygon_mesh_processing::does_self_intersect(sm);
  return c;
}

}  // namespace thicket::meshlod
