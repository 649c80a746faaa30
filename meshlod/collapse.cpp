// Edge collapses with quadric-optimal placement, and mesh repair, on OpenMesh's TriMesh:
//   M. Garland, P. Heckbert, "Surface Simplification Using Quadric Error Metrics", SIGGRAPH 1997:
//   face-plane quadrics (unweighted as in the paper, or area-weighted), boundary constraint
//   planes (section 6.1), and the optimal
//   position of section 4 (solve A v = -b; when A is ill-conditioned, the best point on the edge).
//   H. Hoppe, "Progressive Meshes", SIGGRAPH 1996: the collapse sequence is recorded so that
//   progressive_mesh.cpp can turn it into vertex splits.
// Vertex attributes (colours, normals, texture coordinates) do not enter the cost: the kept
// vertex gets them by barycentric interpolation at the closest point to its new position on the
// faces around the collapsed edge (the surface just before the collapse), and a collapse that
// would fold a face over in texture space is refused like one that flips its normal.
// OpenMesh provides the halfedge structure, the collapse and its topological legality test
// (is_collapse_ok, plus the extra tests of its DecimaterT); the loop, the priority queue and the
// geometric vetoes (normal flips, input normals, aspect ratio) are here because OpenMesh's
// DecimaterT evaluates a collapse at one of the edge's endpoints only.
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <queue>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "meshlod/collapse_engine.h"
#include "meshlod/repair.h"

namespace thicket::meshlod {
namespace {

// Double precision: quadrics are sums of squares, and float loses them on large meshes.
struct Traits : OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
  using Normal = OpenMesh::Vec3d;
};
using OmMesh = OpenMesh::TriMesh_ArrayKernelT<Traits>;
using Vec3 = OpenMesh::Vec3d;
using VH = OmMesh::VertexHandle;
using FH = OmMesh::FaceHandle;
using HH = OmMesh::HalfedgeHandle;
using EH = OmMesh::EdgeHandle;

constexpr double kPi = 3.14159265358979323846;

// A Garland-Heckbert quadric: Q(p) = p^T A p + 2 b.p + c, A symmetric.
struct Quadric {
  double a00 = 0, a01 = 0, a02 = 0, a11 = 0, a12 = 0, a22 = 0, b0 = 0, b1 = 0, b2 = 0, c = 0;

  // w * (squared distance to the plane n.p + d = 0), n of unit length.
  static Quadric plane(const Vec3& n, double d, double w) {
    Quadric q;
    q.a00 = w * n[0] * n[0];
    q.a01 = w * n[0] * n[1];
    q.a02 = w * n[0] * n[2];
    q.a11 = w * n[1] * n[1];
    q.a12 = w * n[1] * n[2];
    q.a22 = w * n[2] * n[2];
    q.b0 = w * d * n[0];
    q.b1 = w * d * n[1];
    q.b2 = w * d * n[2];
    q.c = w * d * d;
    return q;
  }
  Quadric& operator+=(const Quadric& o) {
    a00 += o.a00, a01 += o.a01, a02 += o.a02, a11 += o.a11, a12 += o.a12, a22 += o.a22;
    b0 += o.b0, b1 += o.b1, b2 += o.b2, c += o.c;
    return *this;
  }
  Vec3 a_times(const Vec3& v) const {
    return Vec3(a00 * v[0] + a01 * v[1] + a02 * v[2], a01 * v[0] + a11 * v[1] + a12 * v[2],
                a02 * v[0] + a12 * v[1] + a22 * v[2]);
  }
  double operator()(const Vec3& p) const {
    return (p | a_times(p)) + 2.0 * (b0 * p[0] + b1 * p[1] + b2 * p[2]) + c;
  }
  // The minimiser of Q, solving A x = -b by the adjugate. False when A is close to singular
  // (a flat or cylindrical neighbourhood, where the minimiser is a plane or a line and the solve
  // would pick an arbitrary, possibly far, point on it): det(A) <= kSingular * trace(A)^3.
  // det / trace^3 = l1 l2 l3 / (l1 + l2 + l3)^3 for eigenvalues l1 >= l2 >= l3 >= 0; a smooth
  // surface with normals spread by an angle t over the neighbourhood gives ~t^4, so 1e-12 still
  // solves spreads of ~1e-3 rad and falls back on exactly flat ones (rounding gives ~1e-16).
  bool minimiser(Vec3& x) const {
    constexpr double kSingular = 1e-12;
    const double c00 = a11 * a22 - a12 * a12, c01 = a02 * a12 - a01 * a22,
                 c02 = a01 * a12 - a02 * a11;
    const double det = a00 * c00 + a01 * c01 + a02 * c02;
    const double trace = a00 + a11 + a22;
    if (!(trace > 0) || !(det > kSingular * trace * trace * trace)) return false;
    const double c11 = a00 * a22 - a02 * a02, c12 = a01 * a02 - a00 * a12,
                 c22 = a00 * a11 - a01 * a01;
    x = Vec3(-(c00 * b0 + c01 * b1 + c02 * b2) / det, -(c01 * b0 + c11 * b1 + c12 * b2) / det,
             -(c02 * b0 + c12 * b1 + c22 * b2) / det);
    return std::isfinite(x[0]) && std::isfinite(x[1]) && std::isfinite(x[2]);
  }
};

// Longest edge squared over twice the area: longest edge / its height, the aspect ratio of
// OpenMesh's ModAspectRatioT. Infinite for a zero-area triangle.
double aspect(const Vec3& p0, const Vec3& p1, const Vec3& p2, double twice_area) {
  const double longest2 = std::max({(p1 - p0).sqrnorm(), (p2 - p1).sqrnorm(), (p0 - p2).sqrnorm()});
  return twice_area > 0 ? longest2 / twice_area : std::numeric_limits<double>::infinity();
}

// The point of triangle (a, b, c) closest to p, as barycentric weights w; returns the squared
// distance. C. Ericson, "Real-Time Collision Detection" (2005), section 5.1.5: Voronoi regions of
// the corners, then the edges, then the interior. The triangle must have non-zero area.
double closest_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c,
                           double w[3]) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab | ap, d2 = ac | ap;
  auto set = [&](double w0, double w1, double w2) {
    w[0] = w0, w[1] = w1, w[2] = w2;
    return (p - (w0 * a + w1 * b + w2 * c)).sqrnorm();
  };
  if (d1 <= 0 && d2 <= 0) return set(1, 0, 0);
  const Vec3 bp = p - b;
  const double d3 = ab | bp, d4 = ac | bp;
  if (d3 >= 0 && d4 <= d3) return set(0, 1, 0);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double t = d1 / (d1 - d3);
    return set(1 - t, t, 0);
  }
  const Vec3 cp = p - c;
  const double d5 = ab | cp, d6 = ac | cp;
  if (d6 >= 0 && d5 <= d6) return set(0, 0, 1);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const double t = d2 / (d2 - d6);
    return set(1 - t, 0, t);
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) {
    const double t = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return set(0, 1 - t, t);
  }
  const double denom = 1.0 / (va + vb + vc);
  const double v = vb * denom, t = vc * denom;
  return set(1 - v - t, v, t);
}

// Twice the signed area of a triangle in texture space.
double uv_area(const float* a, const float* b, const float* c) {
  return (double(b[0]) - a[0]) * (double(c[1]) - a[1]) -
         (double(c[0]) - a[0]) * (double(b[1]) - a[1]);
}

// Largest attribute stride (colour 3 + normal 3 + texcoord 2).
constexpr int kMaxStride = 8;

// Separating-axis test: true if the triangles a and b (3 points each) overlap, touching included.
// Axes: both normals, the nine edge-edge cross products and, for (nearly) coplanar pairs, the six
// in-plane edge normals; an axis of zero length separates nothing and is skipped.
bool triangles_overlap(const Vec3* a, const Vec3* b) {
  const Vec3 ea[3] = {a[1] - a[0], a[2] - a[1], a[0] - a[2]};
  const Vec3 eb[3] = {b[1] - b[0], b[2] - b[1], b[0] - b[2]};
  const Vec3 na = ea[0] % ea[1], nb = eb[0] % eb[1];
  auto separates = [&](const Vec3& axis) {
    if (axis.sqrnorm() == 0) return false;
    double amin = axis | a[0], amax = amin, bmin = axis | b[0], bmax = bmin;
    for (int k = 1; k < 3; ++k) {
      const double pa = axis | a[k], pb = axis | b[k];
      amin = std::min(amin, pa), amax = std::max(amax, pa);
      bmin = std::min(bmin, pb), bmax = std::max(bmax, pb);
    }
    return amax < bmin || bmax < amin;
  };
  if (separates(na) || separates(nb)) return false;
  for (const Vec3& u : ea)
    for (const Vec3& v : eb)
      if (separates(u % v)) return false;
  for (const Vec3& u : ea)
    if (separates(na % u)) return false;
  for (const Vec3& v : eb)
    if (separates(nb % v)) return false;
  return true;
}

class Engine {
 public:
  Engine(const Mesh& mesh, const DecimationSettings& s, bool record) : s_(s), record_(record) {
    om_.request_vertex_status();
    om_.request_edge_status();
    om_.request_halfedge_status();
    om_.request_face_status();
    const size_t nv = mesh.vertex_count(), nf = mesh.face_count();
    // Quadrics are evaluated around the bounding-box centre: far from the origin (terrain tiles)
    // the constant terms would otherwise cancel catastrophically.
    Vec3 lo(std::numeric_limits<double>::max()), hi(-std::numeric_limits<double>::max());
    for (size_t v = 0; v < nv; ++v)
      for (int c = 0; c < 3; ++c) {
        lo[c] = std::min(lo[c], double(mesh.positions[3 * v + c]));
        hi[c] = std::max(hi[c], double(mesh.positions[3 * v + c]));
      }
    centre_ = nv ? 0.5 * (lo + hi) : Vec3(0.0);
    om_.reserve(nv, 3 * nf, nf);
    for (size_t v = 0; v < nv; ++v)
      om_.add_vertex(Vec3(mesh.positions[3 * v], mesh.positions[3 * v + 1],
                          mesh.positions[3 * v + 2]) -
                     centre_);
    // Output positions in float: a vertex no collapse moved keeps its input bits exactly (the
    // round trip through the centred doubles does not preserve tiny coordinates).
    positions_ = mesh.positions;
    corners_ = mesh.indices;
    for (size_t f = 0; f < nf; ++f) {
      const uint32_t* t = &mesh.indices[3 * f];
      const FH fh = om_.add_face(VH(int(t[0])), VH(int(t[1])), VH(int(t[2])));
      if (!fh.is_valid() || size_t(fh.idx()) != f)
        throw std::logic_error(
            "thicket::meshlod: collapse engine given a mesh repair_mesh would change (face " +
            std::to_string(f) + ")");
    }
    faces_alive_ = nf;
    face_visit_.assign(nf, 0);
    layout_ = detail::AttributeLayout(mesh);
    attributes_ = layout_.interleave(mesh);
    if (layout_.stride > 0) {
      // The input surface, which every interpolation reads: each input face is owned by the
      // current face it lies under (at first itself), and moves to a neighbour when that face
      // changes or goes.
      input_attributes_ = attributes_;
      input_corners_ = mesh.indices;
      input_points_.resize(nv);
      for (size_t v = 0; v < nv; ++v) input_points_[v] = om_.point(VH(int(v)));
      input_centroid_.resize(nf);
      input_radius_.resize(nf);
      input_usable_.resize(nf);
      owned_head_.resize(nf);
      owned_next_.assign(nf, detail::kNone);
      owned_centre_.resize(nf);
      owned_radius_.resize(nf);
      for (size_t f = 0; f < nf; ++f) {
        const uint32_t* t = &input_corners_[3 * f];
        const Vec3 &a = input_points_[t[0]], &b = input_points_[t[1]], &c = input_points_[t[2]];
        input_centroid_[f] = (a + b + c) / 3.0;
        input_radius_[f] = std::sqrt(
            std::max({(a - input_centroid_[f]).sqrnorm(), (b - input_centroid_[f]).sqrnorm(),
                      (c - input_centroid_[f]).sqrnorm()}));
        input_usable_[f] = ((b - a) % (c - a)).sqrnorm() > 0;  // barycentric weights exist
        owned_head_[f] = uint32_t(f);
        owned_centre_[f] = input_centroid_[f];
        owned_radius_[f] = input_radius_[f];
      }
    }
    cos_max_ = s.max_normal_deviation_degrees < 180.0
                   ? std::cos(s.max_normal_deviation_degrees * kPi / 180.0)
                   : -2.0;  // below any cosine: no check

    quadric_.assign(nv, Quadric());
    input_normal_.assign(nf, Vec3(0.0));
    for (const FH fh : om_.faces()) {
      const uint32_t* t = &corners_[3 * size_t(fh.idx())];
      const Vec3 p0 = point(t[0]), p1 = point(t[1]), p2 = point(t[2]);
      Vec3 n = (p1 - p0) % (p2 - p0);
      const double twice_area = n.norm();
      if (!(twice_area > 0)) continue;  // zero area: no plane, no normal to keep
      n /= twice_area;
      input_normal_[size_t(fh.idx())] = n;
      const Quadric q = Quadric::plane(n, -(p0 | n), s.area_weighted_quadrics ? 0.5 * twice_area : 1.0);
      for (int k = 0; k < 3; ++k) quadric_[t[k]] += q;
    }
    // Boundary planes: through the edge, perpendicular to its face; weighted like a face plane (1,
    // or the squared edge length, which scales like an area).
    for (const HH hh : om_.halfedges()) {
      if (!om_.is_boundary(hh)) continue;
      const FH face = om_.face_handle(om_.opposite_halfedge_handle(hh));
      const VH a = om_.from_vertex_handle(hh), b = om_.to_vertex_handle(hh);
      const Vec3 pa = om_.point(a), edge = om_.point(b) - pa;
      Vec3 n = edge % input_normal_[size_t(face.idx())];
      const double length = n.norm();
      if (!(length > 0)) continue;
      n /= length;
      const Quadric q = Quadric::plane(n, -(pa | n), s.area_weighted_quadrics ? edge.sqrnorm() : 1.0);
      quadric_[size_t(a.idx())] += q;
      quadric_[size_t(b.idx())] += q;
    }
    if (s.lock_boundary)
      for (const VH vh : om_.vertices())
        if (om_.is_boundary(vh)) om_.status(vh).set_locked(true);
    if (s.lock_seams) {
      const std::vector<uint8_t> coincident = detail::coincident_vertices(mesh);
      for (const VH vh : om_.vertices())
        if (coincident[size_t(vh.idx())] && om_.is_boundary(vh)) {
          om_.status(vh).set_locked(true);
          ++seam_vertices_;
        }
    }

    const size_t ne = om_.n_edges();
    stamp_.assign(ne, 0);
    blocked_.assign(ne, 0);
    target_.assign(ne, Vec3(0.0));
    remove_from_.assign(ne, 0);
    std::vector<Candidate> initial;
    initial.reserve(ne);
    for (const EH eh : om_.edges()) {
      Candidate c;
      if (evaluate(eh, c)) initial.push_back(c);
    }
    heap_ = Heap(std::greater<Candidate>(), std::move(initial));
  }

  void run(size_t target_faces) {
    while (faces_alive_ > target_faces && !heap_.empty()) {
      const Candidate c = heap_.top();
      heap_.pop();
      if (c.stamp != stamp_[c.edge]) continue;  // superseded by a later evaluation
      const EH eh(int(c.edge));
      if (om_.status(eh).deleted()) continue;
      HH hh = om_.halfedge_handle(eh, remove_from_[c.edge]);
      const Vec3& x = target_[c.edge];
      bool ok = legal(hh, x);
      if (!ok && free_direction(eh)) {
        hh = om_.opposite_halfedge_handle(hh);
        ok = legal(hh, x);
      }
      if (!ok) {
        blocked_[c.edge] = 1;  // looked at again when its neighbourhood changes
        continue;
      }
      collapse(hh, x, c.cost);
    }
  }

  detail::CollapseRun finish() {
    detail::CollapseRun r = std::move(run_);
    const size_t nv = om_.n_vertices(), nf = om_.n_faces();
    r.vertex_alive.resize(nv);
    for (size_t v = 0; v < nv; ++v) r.vertex_alive[v] = !om_.status(VH(int(v))).deleted();
    r.positions = std::move(positions_);
    r.layout = layout_;
    r.attributes = std::move(attributes_);
    r.seam_vertices = seam_vertices_;
    r.corners = std::move(corners_);
    r.face_alive.resize(nf);
    for (size_t f = 0; f < nf; ++f) r.face_alive[f] = !om_.status(FH(int(f))).deleted();
    r.faces_alive = faces_alive_;
    return r;
  }

 private:
  struct Candidate {
    double cost;
    uint32_t edge, stamp;
    // Ties broken by edge index: the order, hence the output, is deterministic.
    bool operator>(const Candidate& o) const {
      return cost > o.cost || (cost == o.cost && edge > o.edge);
    }
  };
  using Heap = std::priority_queue<Candidate, std::vector<Candidate>, std::greater<Candidate>>;

  Vec3 point(uint32_t v) const { return om_.point(VH(int(v))); }
  bool locked(VH v) const { return om_.status(v).locked(); }

  // Either endpoint may be removed unless a lock or the boundary decides it.
  bool free_direction(EH eh) const {
    const VH a = om_.to_vertex_handle(om_.halfedge_handle(eh, 0));
    const VH b = om_.from_vertex_handle(om_.halfedge_handle(eh, 0));
    return !locked(a) && !locked(b) && om_.is_boundary(a) == om_.is_boundary(b);
  }

  // Cost and position of collapsing `eh`; false if it can never be collapsed (both ends locked).
  bool evaluate(EH eh, Candidate& out) {
    const uint32_t e = uint32_t(eh.idx());
    const HH h0 = om_.halfedge_handle(eh, 0);
    const VH a = om_.from_vertex_handle(h0), b = om_.to_vertex_handle(h0);
    ++stamp_[e];
    blocked_[e] = 0;
    const bool la = locked(a), lb = locked(b);
    if (la && lb) return false;
    Quadric q = quadric_[size_t(a.idx())];
    q += quadric_[size_t(b.idx())];
    const Vec3 pa = om_.point(a), pb = om_.point(b);
    Vec3 x;
    // Halfedge 0 runs a -> b and removes a; halfedge 1 removes b.
    int remove = 0;
    if (la || lb) {
      x = la ? pa : pb;
      remove = la ? 1 : 0;
    } else {
      const bool ba = om_.is_boundary(a), bb = om_.is_boundary(b);
      if (ba != bb) remove = ba ? 1 : 0;  // keep the boundary vertex (OpenMesh's rule)
      const Vec3 edge = pb - pa, mid = 0.5 * (pa + pb);
      // The solve's point is trusted within one edge length of the edge's midpoint; farther, a
      // nearly singular A is pulling it along a nearly flat direction, where it gains little.
      if (!q.minimiser(x) || (x - mid).sqrnorm() > edge.sqrnorm()) {
        // Best point on the edge: Q(pa + t e) is quadratic in t.
        const double eae = edge | q.a_times(edge);
        const double slope = (q.a_times(pa) + Vec3(q.b0, q.b1, q.b2)) | edge;
        const double t = eae > 0 ? std::clamp(-slope / eae, 0.0, 1.0) : 0.5;
        x = pa + t * edge;
      }
    }
    target_[e] = x;
    remove_from_[e] = uint8_t(remove);
    out.cost = std::max(0.0, q(x));
    out.edge = e;
    out.stamp = stamp_[e];
    return true;
  }

  void reevaluate(EH eh) {
    Candidate c;
    if (evaluate(eh, c)) heap_.push(c);
  }

  // OpenMesh's topological tests (those of BaseDecimaterT::is_collapse_legal) and the geometric
  // vetoes of DecimationSettings, for removing from_vertex(hh) into a vertex at x.
  bool legal(HH hh, const Vec3& x) {
    const VH v0 = om_.from_vertex_handle(hh), v1 = om_.to_vertex_handle(hh);
    if (locked(v0)) return false;
    if (locked(v1) && !(x == om_.point(v1))) return false;  // a locked vertex does not move
    if (!om_.is_collapse_ok(hh)) return false;
    const HH oh = om_.opposite_halfedge_handle(hh);
    const FH fl = om_.face_handle(hh), fr = om_.face_handle(oh);
    const VH vl = fl.is_valid() ? om_.to_vertex_handle(om_.next_halfedge_handle(hh)) : VH();
    const VH vr = fr.is_valid() ? om_.to_vertex_handle(om_.next_halfedge_handle(oh)) : VH();
    if (vl.is_valid() && vr.is_valid() && om_.find_halfedge(vl, vr).is_valid() &&
        om_.valence(vl) == 3 && om_.valence(vr) == 3)
      return false;  // would leave a doubled triangle
    if (om_.is_boundary(v0)) {
      if (!om_.is_boundary(v1)) return false;
      if (vl.is_valid() && vr.is_valid()) return false;
    }
    if (om_.cw_rotated_halfedge_handle(om_.cw_rotated_halfedge_handle(hh)) == hh)
      return false;  // v0 has a single face

    // Texture coordinates the kept vertex would get, for the texture-space fold test below.
    float attributes_x[kMaxStride];
    const int uv = layout_.texcoord;
    if (uv >= 0) attributes_at(v0, v1, x, attributes_x);

    double worst_before = 0, worst_after = 0;
    for (const VH v : {v0, v1})
      for (const FH fh : om_.vf_range(v)) {
        const uint32_t* t = &corners_[3 * size_t(fh.idx())];
        const Vec3 p0 = point(t[0]), p1 = point(t[1]), p2 = point(t[2]);
        const Vec3 n = (p1 - p0) % (p2 - p0);
        const double before = n.norm();
        worst_before = std::max(worst_before, aspect(p0, p1, p2, before));
        if (fh == fl || fh == fr) continue;  // deleted by the collapse
        Vec3 q[3] = {p0, p1, p2};
        for (int k = 0; k < 3; ++k)
          if (t[k] == uint32_t(v0.idx()) || t[k] == uint32_t(v1.idx())) q[k] = x;
        const Vec3 m = (q[1] - q[0]) % (q[2] - q[0]);
        const double after = m.norm();
        if (!(after > 0)) return false;  // a collapse must not create a zero-area face
        if (before > 0 && (m | n) < cos_max_ * after * before) return false;  // flips
        const Vec3& n_in = input_normal_[size_t(fh.idx())];
        if ((m | n_in) < cos_max_ * after && n_in.sqrnorm() > 0) return false;  // drifts
        worst_after = std::max(worst_after, aspect(q[0], q[1], q[2], after));
        if (uv >= 0) {
          // Folds over in texture space (or collapses to zero area there): the texture would be
          // mirrored or smeared on this face. A face already without texture area is left alone.
          const float* c[3];
          for (int k = 0; k < 3; ++k) c[k] = &attributes_[stride() * t[k] + uv];
          const double uv_before = uv_area(c[0], c[1], c[2]);
          for (int k = 0; k < 3; ++k)
            if (t[k] == uint32_t(v0.idx()) || t[k] == uint32_t(v1.idx())) c[k] = attributes_x + uv;
          if (uv_before != 0 && !(uv_area(c[0], c[1], c[2]) * uv_before > 0)) return false;
        }
      }
    if (s_.max_aspect_ratio > 0 && worst_after > s_.max_aspect_ratio &&
        worst_after > worst_before)
      return false;
    return !(s_.prevent_local_intersections && creates_local_intersection(v0, v1, fl, fr, x));
  }

  // Would a face around the merged vertex at x cut through a face of the surrounding 2-ring that
  // shares no vertex with it? The flip tests above catch folds between neighbours; this catches a
  // moved fan passing through the faces one ring further out (measured on CGAL's joint.off,
  // rotor.off and femur.off, whose 10 % outputs self-intersected without it).
  bool creates_local_intersection(VH v0, VH v1, FH fl, FH fr, const Vec3& x) {
    const uint32_t i0 = uint32_t(v0.idx()), i1 = uint32_t(v1.idx());
    fan_.clear();
    for (const VH v : {v0, v1})
      for (const FH fh : om_.vf_range(v)) {
        if (fh == fl || fh == fr) continue;
        FanFace f;
        const uint32_t* t = &corners_[3 * size_t(fh.idx())];
        for (int k = 0; k < 3; ++k) {
          f.v[k] = t[k] == i0 ? i1 : t[k];
          f.p[k] = f.v[k] == i1 ? x : point(t[k]);
        }
        f.lo = f.hi = f.p[0];
        for (int k = 1; k < 3; ++k) f.lo.minimize(f.p[k]), f.hi.maximize(f.p[k]);
        f.face = uint32_t(fh.idx());
        fan_.push_back(f);
      }
    ++visit_stamp_;
    for (const FanFace& f : fan_) face_visit_[f.face] = visit_stamp_;
    for (const VH v : {v0, v1})
      for (const VH w : om_.vv_range(v))
        for (const FH fh : om_.vf_range(w)) {
          const uint32_t g = uint32_t(fh.idx());
          if (face_visit_[g] == visit_stamp_ || fh == fl || fh == fr) continue;
          face_visit_[g] = visit_stamp_;
          const uint32_t* t = &corners_[3 * size_t(g)];
          Vec3 q[3] = {point(t[0]), point(t[1]), point(t[2])};
          Vec3 lo = q[0], hi = q[0];
          for (int k = 1; k < 3; ++k) lo.minimize(q[k]), hi.maximize(q[k]);
          for (const FanFace& f : fan_) {
            if (f.hi[0] < lo[0] || hi[0] < f.lo[0] || f.hi[1] < lo[1] || hi[1] < f.lo[1] ||
                f.hi[2] < lo[2] || hi[2] < f.lo[2])
              continue;
            bool shares = false;
            for (int k = 0; k < 3 && !shares; ++k)
              shares = t[k] == f.v[0] || t[k] == f.v[1] || t[k] == f.v[2];
            if (!shares) {
              if (triangles_overlap(f.p, q)) return true;
              continue;
            }
            // Neighbours touch at their shared corners: shrink both a little towards their
            // centroids, so that only a real crossing (a fold through the other face) overlaps.
            Vec3 a[3], b[3];
            const Vec3 ca = (f.p[0] + f.p[1] + f.p[2]) / 3.0, cb = (q[0] + q[1] + q[2]) / 3.0;
            for (int k = 0; k < 3; ++k) {
              a[k] = f.p[k] + kShrink * (ca - f.p[k]);
              b[k] = q[k] + kShrink * (cb - q[k]);
            }
            if (triangles_overlap(a, b)) return true;
          }
        }
    return false;
  }

  size_t stride() const { return size_t(layout_.stride); }

  // The faces around v0 and v1 before collapsing v0 into v1 (v1's, then v0's others), each once.
  template <class F>
  void for_each_fan_face(VH v0, VH v1, F&& f) const {
    for (const FH fh : om_.vf_range(v1)) f(fh);
    for (const FH fh : om_.vf_range(v0)) {
      const uint32_t* t = &corners_[3 * size_t(fh.idx())];
      if (t[0] != uint32_t(v1.idx()) && t[1] != uint32_t(v1.idx()) && t[2] != uint32_t(v1.idx()))
        f(fh);
    }
  }

  // The attributes (stride() floats) a vertex placed at x by collapsing v0 into v1 gets: v1's or
  // v0's own when x is that vertex's position (bit-exact, like the positions), otherwise the
  // input's, interpolated with barycentric weights at the point nearest to x of the input faces
  // owned by the faces of the two rings around v0 and v1 (ownership is approximate at the edge
  // of a fan: the second ring catches input faces a neighbour took). From the input surface, not
  // the current one, so that errors do not accumulate over the collapses a vertex takes part in:
  // measured on the seamed sphere of tests/meshlod/attributes_test.cpp, the worst texture
  // coordinate error fell from 1.9x / 0.66x the Hausdorff error (interpolating on the current
  // faces around the edge) to 0.18x / 0.04x at 50 % / 10 % of the faces, and the values equal
  // the input's at the nearest input point to rounding. A seam is a boundary, so faces beyond it
  // are not in these rings and own no input face of this side (input faces only move between
  // faces of one fan): the interpolation never mixes two charts. Normals are renormalised; a
  // zero result (opposite normals) takes that input face's own normal.
  void attributes_at(VH v0, VH v1, const Vec3& x, float* out) {
    // legal() asks first (for the texture-space test), then collapse() for the same collapse.
    if (cached_.valid && cached_.v0 == v0 && cached_.v1 == v1 && cached_.x == x) {
      std::copy(cached_.values, cached_.values + stride(), out);
      return;
    }
    interpolate_attributes(v0, v1, x, out);
    cached_.valid = true;
    cached_.v0 = v0, cached_.v1 = v1, cached_.x = x;
    std::copy(out, out + stride(), cached_.values);
  }

  void interpolate_attributes(VH v0, VH v1, const Vec3& x, float* out) {
    const size_t a = stride();
    const uint32_t i0 = uint32_t(v0.idx()), i1 = uint32_t(v1.idx());
    if (x == om_.point(v1) || x == om_.point(v0)) {
      const float* src = &attributes_[a * (x == om_.point(v1) ? i1 : i0)];
      std::copy(src, src + a, out);
      return;
    }
    double best = std::numeric_limits<double>::infinity(), w[3] = {0, 0, 0}, wi[3];
    uint32_t nearest = detail::kNone;
    ++visit_stamp_;
    auto search = [&](FH fh) {
      const size_t g = size_t(fh.idx());
      if (face_visit_[g] == visit_stamp_) return;
      face_visit_[g] = visit_stamp_;
      if (owned_head_[g] == detail::kNone) return;
      // All the input faces this face owns lie in one sphere: skip them together when it is
      // farther than the best so far.
      const double outside = (x - owned_centre_[g]).norm() - owned_radius_[g];
      if (outside > 0 && outside * outside >= best) return;
      for (uint32_t f = owned_head_[size_t(fh.idx())]; f != detail::kNone; f = owned_next_[f]) {
        if (!input_usable_[f]) continue;
        // The face's bounding sphere is farther than the best so far: so is the face.
        const double beyond = (x - input_centroid_[f]).norm() - input_radius_[f];
        if (beyond > 0 && beyond * beyond >= best) continue;
        const uint32_t* t = &input_corners_[3 * size_t(f)];
        const double d = closest_on_triangle(x, input_points_[t[0]], input_points_[t[1]],
                                             input_points_[t[2]], wi);
        if (d < best) {
          best = d;
          std::copy(wi, wi + 3, w);
          nearest = f;
        }
      }
    };
    for (const VH v : {v1, v0}) {
      for (const FH fh : om_.vf_range(v)) search(fh);
      for (const VH u : om_.vv_range(v))
        for (const FH fh : om_.vf_range(u)) search(fh);
    }
    const float* from[3];
    Vec3 face_normal(0.0);
    if (nearest != detail::kNone) {
      const uint32_t* t = &input_corners_[3 * size_t(nearest)];
      for (int c = 0; c < 3; ++c) from[c] = &input_attributes_[a * t[c]];
      const Vec3 &q0 = input_points_[t[0]], &q1 = input_points_[t[1]], &q2 = input_points_[t[2]];
      face_normal = (q1 - q0) % (q2 - q0);
    } else {
      // Only zero-area input faces there: x's projection onto the edge, linearly.
      const Vec3 p0 = om_.point(v0), p1 = om_.point(v1), e = p0 - p1;
      const double t = e.sqrnorm() > 0 ? std::clamp(((x - p1) | e) / e.sqrnorm(), 0.0, 1.0) : 0.0;
      w[0] = 1 - t, w[1] = t, w[2] = 0;
      from[0] = &attributes_[a * i1], from[1] = from[2] = &attributes_[a * i0];
    }
    for (size_t k = 0; k < a; ++k) {
      double value = 0;
      for (int c = 0; c < 3; ++c) value += w[c] * from[c][k];
      out[k] = static_cast<float>(value);
    }
    if (layout_.normal >= 0) {
      float* n = out + layout_.normal;
      double length = std::sqrt(double(n[0]) * n[0] + double(n[1]) * n[1] + double(n[2]) * n[2]);
      Vec3 unit(n[0], n[1], n[2]);
      if (length > 0) {
        unit /= length;
      } else if (face_normal.sqrnorm() > 0) {
        unit = face_normal.normalized();
      }
      for (int c = 0; c < 3; ++c) n[c] = static_cast<float>(unit[c]);
    }
  }

  // After a collapse into v1: the input faces owned by the old fan (gathered_) go to the face
  // around v1 nearest to their centroid (the previous owner first: it usually stays nearest, and
  // then the bounding spheres rule out the other faces without a distance computation).
  void reassign_input_faces(VH v1) {
    fan_faces_.clear();
    for (const FH fh : om_.vf_range(v1)) {
      const uint32_t* t = &corners_[3 * size_t(fh.idx())];
      FanBound b;
      b.face = uint32_t(fh.idx());
      for (int k = 0; k < 3; ++k) b.p[k] = point(t[k]);
      b.centroid = (b.p[0] + b.p[1] + b.p[2]) / 3.0;
      b.radius =
          std::sqrt(std::max({(b.p[0] - b.centroid).sqrnorm(), (b.p[1] - b.centroid).sqrnorm(),
                              (b.p[2] - b.centroid).sqrnorm()}));
      fan_faces_.push_back(b);
    }
    for (const auto [f, previous] : gathered_) {
      double best = std::numeric_limits<double>::infinity(), w[3];
      uint32_t owner = fan_faces_[0].face;
      const Vec3& c = input_centroid_[f];
      const FanBound* first = nullptr;
      for (const FanBound& g : fan_faces_)
        if (g.face == previous) first = &g;
      if (first) {
        best = closest_on_triangle(c, first->p[0], first->p[1], first->p[2], w);
        owner = first->face;
      }
      for (const FanBound& g : fan_faces_) {
        if (&g == first) continue;
        // Outside the sphere by more than the best distance: cannot be nearer.
        const double reach = g.radius + std::sqrt(best);
        if ((c - g.centroid).sqrnorm() > reach * reach) continue;
        const double d = closest_on_triangle(c, g.p[0], g.p[1], g.p[2], w);
        if (d < best) best = d, owner = g.face;
      }
      owned_next_[f] = owned_head_[owner];
      owned_head_[owner] = f;
    }
    // The bounding sphere of each fan face's input faces: centred at their centroids' mean.
    for (const FanBound& g : fan_faces_) {
      Vec3 centre(0.0);
      size_t count = 0;
      for (uint32_t f = owned_head_[g.face]; f != detail::kNone; f = owned_next_[f])
        centre += input_centroid_[f], ++count;
      if (count == 0) continue;
      centre /= double(count);
      double radius = 0;
      for (uint32_t f = owned_head_[g.face]; f != detail::kNone; f = owned_next_[f])
        radius = std::max(radius, (input_centroid_[f] - centre).norm() + input_radius_[f]);
      owned_centre_[g.face] = centre;
      owned_radius_[g.face] = radius;
    }
  }

  void collapse(HH hh, const Vec3& x, double cost) {
    const VH v0 = om_.from_vertex_handle(hh), v1 = om_.to_vertex_handle(hh);
    const uint32_t i0 = uint32_t(v0.idx()), i1 = uint32_t(v1.idx());
    const FH fl = om_.face_handle(hh), fr = om_.face_handle(om_.opposite_halfedge_handle(hh));
    const Vec3 p0 = om_.point(v0), p1 = om_.point(v1);
    if (record_) {
      detail::Collapse c;
      c.removed = i0;
      c.kept = i1;
      for (int k = 0; k < 3; ++k) {
        c.removed_position[k] = positions_[3 * i0 + k];
        c.kept_position[k] = positions_[3 * i1 + k];
      }
      const float* a0 = attributes_.data() + stride() * i0;
      const float* a1 = attributes_.data() + stride() * i1;
      run_.removed_attributes.insert(run_.removed_attributes.end(), a0, a0 + stride());
      run_.kept_attributes.insert(run_.kept_attributes.end(), a1, a1 + stride());
      int n = 0;
      for (const FH f : {fl, fr})
        if (f.is_valid()) c.faces[n++] = uint32_t(f.idx());
      c.cost = cost;
      run_.collapses.push_back(c);
    }
    for (const FH fh : om_.vf_range(v0)) {
      if (fh == fl || fh == fr) continue;
      for (int k = 0; k < 3; ++k) {
        uint32_t& corner = corners_[3 * size_t(fh.idx()) + k];
        if (corner != i0) continue;
        corner = i1;
        if (record_) run_.changed_corners.push_back(uint32_t(3 * fh.idx() + k));
      }
    }
    if (record_) run_.change_begin.push_back(uint32_t(run_.changed_corners.size()));
    faces_alive_ -= size_t(fl.is_valid()) + size_t(fr.is_valid());

    // The kept vertex's attributes at x, and the input faces under the fan that is changing.
    float attributes_x[kMaxStride];
    if (stride() > 0) {
      attributes_at(v0, v1, x, attributes_x);
      gathered_.clear();
      for_each_fan_face(v0, v1, [&](FH fh) {
        uint32_t& head = owned_head_[size_t(fh.idx())];
        // The previous owner, unless the collapse deletes it.
        const uint32_t owner = fh == fl || fh == fr ? detail::kNone : uint32_t(fh.idx());
        for (uint32_t f = head; f != detail::kNone; f = owned_next_[f])
          gathered_.push_back({f, owner});
        head = detail::kNone;
      });
    }
    // corners_ of the fan now name v1 instead of v0; v1 moves to x below.
    om_.collapse(hh);
    om_.set_point(v1, x);
    cached_.valid = false;  // the mesh changed
    if (stride() > 0) {
      std::copy(attributes_x, attributes_x + stride(), &attributes_[stride() * i1]);
      reassign_input_faces(v1);
    }
    // x is often one of the ends (locks, the edge fallback): then copy that end's float exactly.
    if (x == p0)
      std::copy(&positions_[3 * i0], &positions_[3 * i0] + 3, &positions_[3 * i1]);
    else if (!(x == p1))
      for (int k = 0; k < 3; ++k) positions_[3 * i1 + k] = static_cast<float>(x[k] + centre_[k]);
    quadric_[i1] += quadric_[i0];
    // v1's quadric and position changed: its edges get new costs. Around its neighbours, faces
    // changed shape, so collapses vetoed there may have become legal.
    for (const EH eh : om_.ve_range(v1)) reevaluate(eh);
    for (const VH w : om_.vv_range(v1))
      for (const EH eh : om_.ve_range(w))
        if (blocked_[size_t(eh.idx())]) reevaluate(eh);
  }

  // 1e-4 of the way to the centroid: far above rounding, far below a visible fold.
  static constexpr double kShrink = 1e-4;
  struct FanFace {
    uint32_t v[3];
    Vec3 p[3];
    Vec3 lo, hi;
    uint32_t face;
  };
  std::vector<FanFace> fan_;
  std::vector<uint32_t> face_visit_;
  uint32_t visit_stamp_ = 0;
  DecimationSettings s_;
  bool record_;
  OmMesh om_;
  Vec3 centre_;
  std::vector<uint32_t> corners_;
  std::vector<float> positions_;
  detail::AttributeLayout layout_;
  std::vector<float> attributes_;  // layout_.stride per vertex
  // The input surface (only with attributes): points (centred), corners, attributes, and the
  // input faces each current face owns, as linked lists.
  std::vector<Vec3> input_points_, input_centroid_;
  std::vector<uint32_t> input_corners_;
  std::vector<float> input_attributes_;
  std::vector<double> input_radius_;  // of each input face's bounding sphere at its centroid
  std::vector<uint8_t> input_usable_;
  struct {
    bool valid = false;
    VH v0, v1;
    Vec3 x;
    float values[kMaxStride];
  } cached_;
  std::vector<uint32_t> owned_head_, owned_next_;  // per current face; per input face
  std::vector<Vec3> owned_centre_;  // per current face: a sphere around its input faces
  std::vector<double> owned_radius_;
  struct FanBound {
    uint32_t face;
    Vec3 p[3], centroid;
    double radius;
  };
  struct Gathered {
    uint32_t face, owner;  // an input face and the current face that owned it (or kNone)
  };
  std::vector<Gathered> gathered_;
  std::vector<FanBound> fan_faces_;
  size_t seam_vertices_ = 0;
  double cos_max_ = -2.0;
  size_t faces_alive_ = 0;
  std::vector<Quadric> quadric_;
  std::vector<Vec3> input_normal_;
  std::vector<uint32_t> stamp_;
  std::vector<uint8_t> blocked_, remove_from_;
  std::vector<Vec3> target_;
  Heap heap_;
  detail::CollapseRun run_;
};

}  // namespace

RepairedMesh repair_mesh(const Mesh& mesh, const RepairSettings& settings) {
  validate_mesh(mesh, "repair_mesh: input mesh");
  if (!(settings.max_nonmanifold_fraction >= 0.0 && settings.max_nonmanifold_fraction <= 1.0))
    throw std::invalid_argument("thicket::meshlod::repair_mesh: max_nonmanifold_fraction = " +
                                std::to_string(settings.max_nonmanifold_fraction) +
                                " is outside [0, 1]");
  RepairedMesh out;
  RepairReport& report = out.report;
  const size_t nv = mesh.vertex_count(), nf = mesh.face_count();

  // Degenerate and duplicate triangles first, so that a duplicate is not mistaken for a third
  // face on its edges.
  std::vector<uint32_t> kept_faces;
  kept_faces.reserve(nf);
  struct TripleHash {
    size_t operator()(const std::array<uint32_t, 3>& t) const {
      uint64_t h = 1469598103934665603ull;
      for (uint32_t v : t) h = (h ^ v) * 1099511628211ull;
      return size_t(h);
    }
  };
  std::unordered_set<std::array<uint32_t, 3>, TripleHash> seen;
  seen.reserve(nf);
  for (size_t f = 0; f < nf; ++f) {
    const uint32_t* t = &mesh.indices[3 * f];
    if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0]) {
      ++report.degenerate_faces;
      continue;
    }
    std::array<uint32_t, 3> key = {t[0], t[1], t[2]};
    std::sort(key.begin(), key.end());
    if (!seen.insert(key).second) {
      ++report.duplicate_faces;
      continue;
    }
    kept_faces.push_back(uint32_t(f));
  }

  std::vector<uint8_t> flipped(nf, 0);
  // The corners of input face f as repaired: (t0, t2, t1) if flipped.
  auto corners_of = [&](uint32_t f) {
    const uint32_t* t = &mesh.indices[3 * size_t(f)];
    return flipped[f] ? std::array<uint32_t, 3>{t[0], t[2], t[1]}
                      : std::array<uint32_t, 3>{t[0], t[1], t[2]};
  };
  // Consistent orientation: across every edge with exactly two faces the two must run it in
  // opposite directions. A breadth-first walk over such edges decides which faces to flip; a
  // part that cannot be oriented (Moebius-like) keeps its conflicts, which OpenMesh then refuses.
  {
    std::unordered_map<uint64_t, std::vector<uint32_t>> edge_faces;  // slots in kept_faces
    edge_faces.reserve(3 * kept_faces.size() / 2);
    auto key = [](uint32_t a, uint32_t b) {
      return (uint64_t(std::min(a, b)) << 32) | uint64_t(std::max(a, b));
    };
    for (uint32_t i = 0; i < kept_faces.size(); ++i) {
      const uint32_t* t = &mesh.indices[3 * size_t(kept_faces[i])];
      for (int k = 0; k < 3; ++k) edge_faces[key(t[k], t[(k + 1) % 3])].push_back(i);
    }
    // Does face slot i run the edge a -> b?
    auto runs = [&](uint32_t i, uint32_t a, uint32_t b) {
      const uint32_t* t = &mesh.indices[3 * size_t(kept_faces[i])];
      for (int k = 0; k < 3; ++k)
        if (t[k] == a && t[(k + 1) % 3] == b) return true;
      return false;
    };
    std::vector<int8_t> flip(kept_faces.size(), -1);
    std::vector<uint32_t> part, queue;
    for (uint32_t seed = 0; seed < kept_faces.size(); ++seed) {
      if (flip[seed] >= 0) continue;
      part.clear();
      queue.assign(1, seed);
      flip[seed] = 0;
      for (size_t q = 0; q < queue.size(); ++q) {
        const uint32_t i = queue[q];
        part.push_back(i);
        const uint32_t* t = &mesh.indices[3 * size_t(kept_faces[i])];
        for (int k = 0; k < 3; ++k) {
          const uint32_t a = t[k], b = t[(k + 1) % 3];
          const auto& faces = edge_faces[key(a, b)];
          if (faces.size() != 2) continue;  // boundary or non-manifold: no constraint
          const uint32_t j = faces[0] == i ? faces[1] : faces[0];
          // j must run b -> a once both are in their final orientation.
          const int8_t want = int8_t(flip[i] ^ int8_t(runs(j, a, b)));
          if (flip[j] < 0) {
            flip[j] = want;
            queue.push_back(j);
          }
        }
      }
      size_t flips = 0;
      for (const uint32_t i : part) flips += size_t(flip[i]);
      const bool invert = 2 * flips > part.size();  // keep the majority's orientation
      for (const uint32_t i : part) flip[i] = int8_t(flip[i] ^ int8_t(invert));
    }
    for (uint32_t i = 0; i < kept_faces.size(); ++i)
      if (flip[i] == 1) ++report.reoriented_faces;
    for (uint32_t i = 0; i < kept_faces.size(); ++i) flipped[kept_faces[i]] = uint8_t(flip[i] == 1);
  }

  // What OpenMesh refuses is non-manifold (a third face on an edge, a face whose orientation
  // disagrees with a neighbour's, a fan that would make a vertex complex).
  OmMesh om;
  om.reserve(nv, 3 * kept_faces.size(), kept_faces.size());
  for (size_t v = 0; v < nv; ++v) om.add_vertex(Vec3(0.0));
  for (const uint32_t f : kept_faces) {
    const std::array<uint32_t, 3> t = corners_of(f);
    if (om.add_face(VH(int(t[0])), VH(int(t[1])), VH(int(t[2]))).is_valid())
      out.source_face.push_back(f);
    else
      ++report.nonmanifold_faces;
  }
  if (report.nonmanifold_faces > settings.max_nonmanifold_fraction * double(nf))
    throw std::invalid_argument(
        "thicket::meshlod::repair_mesh: " + std::to_string(report.nonmanifold_faces) + " of " +
        std::to_string(nf) +
        " triangles lie on non-manifold edges or vertices (more than max_nonmanifold_fraction = " +
        std::to_string(settings.max_nonmanifold_fraction) +
        "): not a surface that can be decimated safely");
  if (out.source_face.empty())
    throw std::invalid_argument("thicket::meshlod::repair_mesh: no usable triangle (" +
                                std::to_string(nf) + " triangles, " +
                                std::to_string(report.degenerate_faces) + " degenerate)");
  for (const auto hh : om.halfedges())
    if (om.is_boundary(hh)) ++report.boundary_edges;

  constexpr uint32_t unused = std::numeric_limits<uint32_t>::max();
  std::vector<uint32_t> remap(nv, unused);
  for (const uint32_t f : out.source_face)
    for (const uint32_t v : corners_of(f)) remap[v] = 0;
  for (size_t v = 0; v < nv; ++v) {
    if (remap[v] == unused) {
      ++report.isolated_vertices;
      continue;
    }
    remap[v] = uint32_t(out.source_vertex.size());
    out.source_vertex.push_back(uint32_t(v));
  }
  Mesh& m = out.mesh;
  const detail::AttributeLayout layout(mesh);
  const std::vector<float> attributes = layout.interleave(mesh);
  m.positions.reserve(3 * out.source_vertex.size());
  for (const uint32_t v : out.source_vertex) {
    for (int c = 0; c < 3; ++c) m.positions.push_back(mesh.positions[3 * v + c]);
    layout.append_to(m, attributes.data() + size_t(layout.stride) * v);
  }
  m.indices.reserve(3 * out.source_face.size());
  for (const uint32_t f : out.source_face)
    for (const uint32_t v : corners_of(f)) m.indices.push_back(remap[v]);
  for (size_t f = 0; f < m.face_count(); ++f) {
    const float* a = &m.positions[3 * m.indices[3 * f]];
    const float* b = &m.positions[3 * m.indices[3 * f + 1]];
    const float* c = &m.positions[3 * m.indices[3 * f + 2]];
    const double u[3] = {double(b[0]) - a[0], double(b[1]) - a[1], double(b[2]) - a[2]};
    const double w[3] = {double(c[0]) - a[0], double(c[1]) - a[1], double(c[2]) - a[2]};
    const double n[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2],
                         u[0] * w[1] - u[1] * w[0]};
    if (n[0] == 0 && n[1] == 0 && n[2] == 0) ++report.zero_area_faces;
  }
  return out;
}

namespace detail {

std::vector<float> AttributeLayout::interleave(const Mesh& m) const {
  const size_t n = m.vertex_count(), a = size_t(stride);
  std::vector<float> out(a * n);
  auto put = [&](const std::vector<float>& values, int offset, size_t width) {
    if (offset < 0) return;
    for (size_t v = 0; v < n; ++v)
      std::copy(&values[width * v], &values[width * v] + width, &out[a * v + size_t(offset)]);
  };
  put(m.vertex_colors, color, 3);
  put(m.vertex_normals, normal, 3);
  put(m.texcoords, texcoord, 2);
  return out;
}

void AttributeLayout::append_to(Mesh& m, const float* a) const {
  if (color >= 0) m.vertex_colors.insert(m.vertex_colors.end(), a + color, a + color + 3);
  if (normal >= 0) m.vertex_normals.insert(m.vertex_normals.end(), a + normal, a + normal + 3);
  if (texcoord >= 0) m.texcoords.insert(m.texcoords.end(), a + texcoord, a + texcoord + 2);
}

std::vector<uint8_t> coincident_vertices(const Mesh& mesh) {
  struct Hash {
    size_t operator()(const std::array<float, 3>& p) const {
      uint64_t h = 1469598103934665603ull;
      for (const float c : p) {
        uint32_t bits;
        std::memcpy(&bits, &c, sizeof bits);
        h = (h ^ bits) * 1099511628211ull;
      }
      return size_t(h);
    }
  };
  const size_t n = mesh.vertex_count();
  std::unordered_map<std::array<float, 3>, uint32_t, Hash> first;  // position -> first vertex
  first.reserve(n);
  std::vector<uint8_t> out(n, 0);
  for (size_t v = 0; v < n; ++v) {
    // + 0.0f turns -0 into +0, so that the two zeros (equal as numbers) hash alike.
    const std::array<float, 3> p = {mesh.positions[3 * v] + 0.0f, mesh.positions[3 * v + 1] + 0.0f,
                                    mesh.positions[3 * v + 2] + 0.0f};
    const auto [it, inserted] = first.emplace(p, uint32_t(v));
    if (!inserted) out[v] = out[it->second] = 1;
  }
  return out;
}

bool triangles_overlap(const double* a, const double* b) {
  const Vec3 pa[3] = {Vec3(a[0], a[1], a[2]), Vec3(a[3], a[4], a[5]), Vec3(a[6], a[7], a[8])};
  const Vec3 pb[3] = {Vec3(b[0], b[1], b[2]), Vec3(b[3], b[4], b[5]), Vec3(b[6], b[7], b[8])};
  return meshlod::triangles_overlap(pa, pb);
}

CollapseRun run_collapses(const Mesh& mesh, const DecimationSettings& settings, size_t target_faces,
                          bool record) {
  Engine engine(mesh, settings, record);
  engine.run(target_faces);
  return engine.finish();
}

void decimate_optimal(const Mesh& mesh, const DecimationSettings& settings,
                      DecimationResult& result) {
  result.faces_before = mesh.face_count();
  result.source_vertex.clear();
  result.mesh = Mesh();
  // decimate() has always dropped what OpenMesh cannot hold and reported the count, rather than
  // rejecting the mesh: no non-manifold limit here (simplify and build_progressive_mesh have one).
  // A mesh of degenerate triangles only decimates to nothing.
  bool any_face = false;
  for (size_t f = 0; f < mesh.face_count() && !any_face; ++f) {
    const uint32_t* t = &mesh.indices[3 * f];
    any_face = t[0] != t[1] && t[1] != t[2] && t[2] != t[0];
  }
  if (!any_face) {
    result.faces_rejected_on_import = mesh.face_count();
    return;
  }
  RepairSettings lenient;
  lenient.max_nonmanifold_fraction = 1.0;
  RepairedMesh repaired = repair_mesh(mesh, lenient);
  result.faces_rejected_on_import = repaired.report.faces_removed();
  const CollapseRun run = run_collapses(repaired.mesh, settings, settings.target_faces, false);
  const size_t nv = repaired.mesh.vertex_count();
  std::vector<uint32_t> remap(nv, kNone);
  Mesh& out = result.mesh;
  out.indices.reserve(3 * run.faces_alive);
  for (size_t f = 0; f < run.face_alive.size(); ++f) {
    if (!run.face_alive[f]) continue;
    for (int k = 0; k < 3; ++k) out.indices.push_back(run.corners[3 * f + k]);
  }
  for (const uint32_t v : out.indices) remap[v] = 0;
  uint32_t next = 0;
  const size_t stride = size_t(run.layout.stride);
  for (size_t v = 0; v < nv; ++v) {
    if (remap[v] == kNone) continue;
    remap[v] = next++;
    for (int c = 0; c < 3; ++c) out.positions.push_back(run.positions[3 * v + c]);
    run.layout.append_to(out, run.attributes.data() + stride * v);
  }
  for (uint32_t& v : out.indices) v = remap[v];
  result.faces_after = out.face_count();
  result.seam_vertices = run.seam_vertices;
}

}  // namespace detail
}  // namespace thicket::meshlod
