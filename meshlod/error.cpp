// Sampled symmetric Hausdorff and RMS distance between two triangle meshes, and manifoldness and
// self-intersection checks, with CGAL: samples on a grid in every triangle (sample_triangle
// below) and an AABB tree of the other mesh's triangles for the point-to-surface distances. This
// is the only translation unit of thicket that includes CGAL: its headers cost ~25 s and 1.5 GB
// to compile.
#include "meshlod/error.h"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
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
// The most samples one mesh may take, edges included: the spacing is widened to keep under it.
// Thin triangles (a polygon's fan, a flat region decimated to long slivers) have edges much
// longer than their area suggests, and their edges are sampled at the spacing too.
constexpr double kMaxSamples = 3 * kFaceSamples;

using Vector = K::Vector_3;

// Points on triangle (a, b, c) about `spacing` apart, its corners left out (the caller has the
// vertices): along its three edges, and in rows parallel to its longest edge, `spacing` apart
// across its height, each sampled along its length. About area / spacing^2 + (perimeter +
// height) / spacing points, however thin the triangle: CGAL's grid sampling
// (PMP::sample_triangle_soup) takes (longest edge / spacing)^2 / 2 whatever the area, 60,000
// points for each of a 100-gon's fan triangles where its area asks for 1,000 for all of them.
void sample_triangle(const Point& a, const Point& b, const Point& c, double spacing,
                     std::vector<Point>& out) {
  auto along = [&](const Point& p, const Point& q) {  // (p, q) open, at most spacing apart
    const double n = std::ceil(std::sqrt(CGAL::squared_distance(p, q)) / spacing);
    for (double j = 1; j < n; ++j) out.push_back(p + (q - p) * (j / n));
  };
  along(a, b);
  along(b, c);
  along(c, a);
  // p0 p1: the longest edge, p2 the corner opposite it.
  const Point* p[3] = {&a, &b, &c};
  const double l2[3] = {CGAL::squared_distance(b, c), CGAL::squared_distance(c, a),
                        CGAL::squared_distance(a, b)};  // l2[k]: the edge opposite p[k]
  const int apex = int(std::max_element(l2, l2 + 3) - l2);
  const Point& p0 = *p[(apex + 1) % 3];
  const Point& p1 = *p[(apex + 2) % 3];
  const Point& p2 = *p[apex];
  const double base = std::sqrt(l2[apex]);
  if (!(base > 0)) return;
  const double height = std::sqrt(CGAL::cross_product(p1 - p0, p2 - p0).squared_length()) / base;
  const double rows = std::ceil(height / spacing);
  const Vector to_apex0 = p2 - p0, to_apex1 = p2 - p1;
  for (double k = 1; k < rows; ++k) {
    const double t = k / rows;
    along(p0 + to_apex0 * t, p1 + to_apex1 * t);  // its ends lie on the edges, sampled above
  }
}

// The samples sample_triangle gives at this spacing, about (an upper bound but for rounding).
double sample_estimate(double area, double edges, double spacing) {
  return area / (spacing * spacing) + edges / spacing;
}

// A triangle whose longest edge squared is more than this times twice its area is thin (an
// equilateral triangle has 1.15, a right isosceles one 2): its box is mostly empty space.
constexpr double kThin = 8;
// Thin triangles are cut into pieces about this many sample spacings long. Measured with
// simplify --error 0.01 on a 1,000-gon (user time): as a fan of slivers 11.0 s uncut, 5.5 s in
// pieces of 1 or 4 spacings, 8.3 s of 16; triangulated in layers (polygon_triangulation.h),
// 1.3 s uncut, 6.1 s in pieces of 1 spacing, 2.4 s of 4 (the finer pieces crowd the tree).
constexpr double kPieceSpacings = 4;

// The triangles of `in` for an AABB tree, the same surface, with thin ones cut across into
// pieces at most about `length` long: slices parallel to the shortest edge, from the corner
// opposite it, a triangle and then trapezoids of two triangles each.
//
// Why: an AABB tree of thin triangles has boxes that overlap everywhere (a 1,000-gon's fan: every
// box holds the centre), so a distance query visits every triangle, and a measurement of 10^5
// samples takes seconds. Cut to pieces of about the samples' spacing, a query visits the few
// pieces near it. Cutting along the length is what helps: halving a thin triangle at its longest
// edge keeps its pieces thin and multiplies them by four for each halving of their length.
// Pieces are kPieceSpacings times `shortest` (the spacing of the samples that query the tree)
// long, or longer where their count would exceed `budget`.
std::vector<Triangle> tree_triangles(const std::vector<Triangle>& in, double shortest,
                                     size_t budget) {
  struct Thin {
    size_t index;
    int apex;  // the corner opposite the shortest edge
    double longest;
  };
  std::vector<Thin> thin;
  double thin_length = 0;
  for (size_t i = 0; i < in.size(); ++i) {
    const Triangle& t = in[i];
    double l2[3];
    for (int k = 0; k < 3; ++k) l2[k] = CGAL::squared_distance(t[(k + 1) % 3], t[(k + 2) % 3]);
    const double longest2 = *std::max_element(l2, l2 + 3);
    const double twice_area =
        std::sqrt(CGAL::cross_product(t[1] - t[0], t[2] - t[0]).squared_length());
    if (longest2 > kThin * twice_area && longest2 > shortest * shortest) {
      thin.push_back({i, int(std::min_element(l2, l2 + 3) - l2), std::sqrt(longest2)});
      thin_length += thin.back().longest;
    }
  }
  if (thin.empty()) return in;
  // Slices of length L / k for k = ceil(L / length) give 2 k - 1 pieces for a thin triangle.
  const double room = std::max(1.0, double(budget) - double(in.size()));
  const double length = std::max(kPieceSpacings * shortest, 2 * thin_length / room);
  std::vector<Triangle> out;
  out.reserve(in.size() + size_t(2 * thin_length / length) + thin.size());
  size_t next = 0;
  for (size_t i = 0; i < in.size(); ++i) {
    if (next == thin.size() || thin[next].index != i) {
      out.push_back(in[i]);
      continue;
    }
    const Triangle& t = in[i];
    const Point& p0 = t[thin[next].apex];
    const Vector e1 = t[(thin[next].apex + 1) % 3] - p0, e2 = t[(thin[next].apex + 2) % 3] - p0;
    const double k = std::ceil(thin[next].longest / length);
    ++next;
    Point u = p0, v = p0;  // the slice's near side, on the edges p0 p1 and p0 p2
    for (double j = 1; j <= k; ++j) {
      const Point u1 = p0 + e1 * (j / k), v1 = p0 + e2 * (j / k);
      if (j > 1) out.emplace_back(u, u1, v);
      out.emplace_back(u1, v1, j > 1 ? v : p0);
      u = u1, v = v1;
    }
  }
  return out;
}

// One mesh as CGAL sees it: a triangle soup in double precision.
struct Soup {
  std::vector<Point> points;                 // all input vertices (indices stay valid)
  std::vector<std::array<size_t, 3>> faces;  // all input triangles
  std::vector<Triangle> triangles;           // the non-degenerate ones, for the AABB tree
  std::vector<Point> used_vertices;          // vertices some triangle references
  double area = 0;
  double edges = 0;  // the sum of every triangle's perimeter and height (sample_triangle's rows)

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
      double longest = 0;
      for (int k = 0; k < 3; ++k) {
        const double l = std::sqrt(CGAL::squared_distance(tri[k], tri[(k + 1) % 3]));
        edges += l;
        longest = std::max(longest, l);
      }
      // Exactly zero area only: CGAL's point-triangle distance needs a plane; slivers are fine.
      const double a2 = CGAL::cross_product(tri[1] - tri[0], tri[2] - tri[0]).squared_length();
      if (a2 > 0.0) {
        triangles.push_back(tri);
        area += 0.5 * std::sqrt(a2);
        edges += std::sqrt(a2) / longest;  // the height: rows end on the edges
      }
    }
    if (triangles.empty())
      throw std::invalid_argument(std::string("thicket::meshlod::measure_error: ") + what +
                                  " has no triangle of non-zero area");
    for (size_t v = 0; v < points.size(); ++v)
      if (used[v]) used_vertices.push_back(points[v]);
  }

  // The smallest spacing at which sample_triangle gives at most `budget` samples for the whole
  // mesh: area / s^2 + edges / s = budget, solved for s.
  double spacing_for(double budget) const {
    return (edges + std::sqrt(edges * edges + 4 * budget * area)) / (2 * budget);
  }

  // Vertices (unreferenced ones are not on the surface, so they are skipped) plus a grid inside
  // every triangle (degenerate ones give their edges).
  std::vector<Point> samples(double spacing) const {
    std::vector<Point> out = used_vertices;
    out.reserve(used_vertices.size() + size_t(sample_estimate(area, edges, spacing)) +
                3 * faces.size());
    for (const std::array<size_t, 3>& f : faces)
      sample_triangle(points[f[0]], points[f[1]], points[f[2]], spacing, out);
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
  // widened for a mesh of much larger area, or of long thin triangles, so that its sample count
  // stays bounded (kMaxSamples).
  const double spacing = std::max(std::sqrt(ref.area / kFaceSamples), ref.spacing_for(kMaxSamples));
  const double simp_spacing =
      std::max({spacing, std::sqrt(simp.area / kFaceSamples), simp.spacing_for(kMaxSamples)});

  // Thin triangles cut into pieces of a few spacings of the samples that query them, at most as
  // many pieces as samples plus the input's triangles.
  const size_t budget = size_t(kMaxSamples);
  const std::vector<Triangle> ref_pieces =
      tree_triangles(ref.triangles, simp_spacing, ref.triangles.size() + budget);
  const std::vector<Triangle> simp_pieces =
      tree_triangles(simp.triangles, spacing, simp.triangles.size() + budget);
  Tree ref_tree(ref_pieces.begin(), ref_pieces.end());
  Tree simp_tree(simp_pieces.begin(), simp_pieces.end());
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
