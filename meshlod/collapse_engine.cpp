// The collapse engine: edge collapses with quadric-optimal placement on OpenMesh's TriMesh:
//   M. Garland, P. Heckbert, "Surface Simplification Using Quadric Error Metrics", SIGGRAPH 1997:
//   face-plane quadrics (unweighted as in the paper, or area-weighted), boundary constraint
//   planes (section 6.1), and the optimal
//   position of section 4 (solve A v = -b; when A is ill-conditioned, the best point on the edge).
//   H. Hoppe, "Progressive Meshes", SIGGRAPH 1996: the collapse sequence is recorded so that
//   progressive_mesh.cpp can turn it into vertex splits.
// Vertex attributes (colours, normals, texture coordinates) do not enter the cost: the kept
// vertex gets them by barycentric interpolation at the closest point to its new position on the
// input surface (input_surface.h), and a collapse that would fold a face over in texture space
// is refused like one that flips its normal.
// OpenMesh provides the halfedge structure, the collapse and its topological legality test
// (is_collapse_ok, plus the extra tests of its DecimaterT); the loop, the priority queue and the
// geometric vetoes (normal flips, input normals, aspect ratio, deferred or refused) are here
// because OpenMesh's DecimaterT evaluates a collapse at one of the edge's endpoints only.
#include "meshlod/collapse_engine.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <queue>
#include <stdexcept>
#include <string>
#include <vector>

#include "meshlod/face_tree.h"
#include "meshlod/fan_distance.h"
#include "meshlod/input_surface.h"
#include "meshlod/om_mesh.h"
#include "meshlod/quadric.h"
#include "meshlod/repair.h"
#include "meshlod/triangle_geometry.h"

namespace thicket::meshlod {
namespace {

using detail::aspect;
using detail::EH;
using detail::FH;
using detail::HH;
using detail::kMaxStride;
using detail::OmMesh;
using detail::Quadric;
using detail::triangles_overlap;
using detail::uv_area;
using detail::Vec3;
using detail::VH;

constexpr double kPi = 3.14159265358979323846;

// The distance hold's two directions, each with its own running maximum: the new fan's points
// from the input (`out`) and the input vertices merged into the collapsed edge from the new fan
// (`in`).
struct Distances {
  double out = 0, in = 0;
  void raise(const Distances& d) { out = std::max(out, d.out), in = std::max(in, d.in); }
};

class Engine {
 public:
  Engine(const Mesh& mesh, const DecimationSettings& s, bool record) : s_(s), record_(record) {
    import_mesh(mesh);
    layout_ = detail::AttributeLayout(mesh);
    attributes_ = layout_.interleave(mesh);
    if (layout_.stride > 0) surface_.capture(layout_);
    defer_slivers_ = s_.max_aspect_ratio > 0 && std::isfinite(s_.aspect_penalty);
    cos_max_ = s.max_normal_deviation_degrees < 180.0
                   ? std::cos(s.max_normal_deviation_degrees * kPi / 180.0)
                   : -2.0;  // below any cosine: no check
    add_quadrics();
    if (s_.distance_hold > 0) capture_input();
    lock_vertices(mesh);
    queue_every_edge();
  }
  Engine(const Engine&) = delete;  // surface_ refers to om_, corners_ and attributes_
  Engine& operator=(const Engine&) = delete;

  // `one_off`: the distance hold measures only the end of the run (kMeasureWindow).
  void run(size_t target_faces, bool one_off) {
    const double measure_below =
        one_off && target_faces > 0 ? kMeasureWindow * double(target_faces) : HUGE_VAL;
    const double hold_below =
        one_off && target_faces > 0 ? kHoldWindow * double(target_faces) : HUGE_VAL;
    while (faces_alive_ > target_faces && !heap_.empty()) {
      const Candidate c = heap_.top();
      heap_.pop();
      if (c.stamp != stamp_[c.edge]) continue;  // superseded by a later evaluation
      const EH eh(int(c.edge));
      if (om_.status(eh).deleted()) continue;
      HH hh;
      const Veto veto = try_edge(eh, target_[c.edge], hh);
      if (veto == Veto::none && distance_ && !held_[c.edge] && stands_for(eh) >= kMeasuredFrom &&
          double(faces_alive_) <= measure_below) {
        // The distance hold (DecimationSettings::distance_hold): a collapse whose new faces lie
        // much farther from the input than any collapse's so far goes back into the queue once,
        // at kHoldPenalty times its cost, so that collapses cheaper than that which keep the
        // surface closer come first; when it comes off again it is taken (and a change around
        // the edge measures it afresh).
        const Distances d = fan_distance(hh, target_[c.edge]);
        if (double(faces_alive_) <= hold_below &&
            ((d.out > floor_ && d.out > s_.distance_hold * max_distance_.out) ||
             (d.in > floor_ && d.in > s_.distance_hold * max_distance_.in))) {
          held_[c.edge] = 1;
          held_distance_[c.edge] = d;
          heap_.push(Candidate{c.cost * kHoldPenalty, c.edge, ++stamp_[c.edge]});
          continue;
        }
        max_distance_.raise(d);
      } else if (veto == Veto::none && held_[c.edge]) {
        max_distance_.raise(held_distance_[c.edge]);
        ++held_collapses_;
      }
      if (veto == Veto::none) {
        fallback_collapses_ += fallback_[c.edge] > 0;
        inherited_overlaps_ += inherited_;
        deferred_collapses_ += deferred_[c.edge];
        collapse(hh, target_[c.edge], cost_[c.edge]);
      } else if (veto == Veto::aspect && defer_slivers_ && !deferred_[c.edge]) {
        // The aspect-ratio limit as a price, not a ban (DecimationSettings::aspect_penalty):
        // the collapse goes back into the queue at aspect_penalty times its cost and, when it
        // comes off again, only the aspect-ratio limit is waived. A collapse of no error (inside
        // a flat piece of a CAD surface) stays free; one along a crease waits until the
        // collapses within the limit cost aspect_penalty times as much. (A change around the edge
        // re-evaluates it, and the limit applies again to its new position.)
        deferred_[c.edge] = 1;
        heap_.push(Candidate{c.cost * s_.aspect_penalty, c.edge, ++stamp_[c.edge]});
      } else if (veto == Veto::aspect || !queue_fallback(eh, c.cost)) {
        // (An aspect-ratio veto, with aspect_penalty = INFINITY, is not retried at other
        // positions: on meshes with slivers, such as CGAL's blade.off, it is most of the vetoes,
        // and retrying tripled the time for no measured gain in error.)
        blocked_[c.edge] = uint8_t(veto);  // looked at again when its neighbourhood changes
      }
    }
  }

  // Why the collapses ran out above the target, in words (DecimationResult::stopped_because).
  std::string stopped_because(size_t target_faces) const {
    if (faces_alive_ <= target_faces) return {};
    size_t count[kVetoKinds] = {};
    for (const EH eh : om_.edges())
      if (!om_.status(eh).deleted()) ++count[blocked_[size_t(eh.idx())]];
    std::string why = "no legal collapse left at " + std::to_string(faces_alive_) +
                      " faces; edges refused by: ";
    bool first = true;
    for (int k = 1; k < kVetoKinds; ++k) {
      if (count[k] == 0) continue;
      why += (first ? "" : ", ") + std::string(kVetoNames[k]) + " " + std::to_string(count[k]);
      first = false;
    }
    return why;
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
    r.fallback_collapses = fallback_collapses_;
    r.inherited_overlaps = inherited_overlaps_;
    r.deferred_collapses = deferred_collapses_;
    r.held_collapses = held_collapses_;
    return r;
  }

 private:
  // What refused a collapse; blocked_[edge] holds the last one (0: not blocked). Both ends locked
  // counts as `locked` from the start.
  enum class Veto : uint8_t { none, locked, topology, zero_area, normal, aspect, texture,
                              intersection };
  static constexpr int kVetoKinds = 8;
  static constexpr const char* kVetoNames[kVetoKinds] = {
      "", "locked vertices", "topology (OpenMesh's link condition, boundary rules)",
      "zero-area faces", "the normal limit", "the aspect-ratio limit", "texture folds",
      "the intersection test"};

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
  // x where the output will have it: rounded to float (positions_) and centred again. Every
  // test in legal() then sees the triangles the output will have; with slivers taken beyond
  // the aspect-ratio limit, rounding afterwards turned a legal collapse into a zero-area or
  // folded face (CGAL's blade.off at 10 %).
  Vec3 as_output(const Vec3& x) const {
    Vec3 r;
    for (int c = 0; c < 3; ++c) r[c] = double(static_cast<float>(x[c] + centre_[c])) - centre_[c];
    return r;
  }
  bool locked(VH v) const { return om_.status(v).locked(); }

  // om_ holds the mesh centred on its bounding box; positions_ and corners_ its floats and
  // indices. Throws if OpenMesh refuses a face (the mesh did not come from repair_mesh).
  void import_mesh(const Mesh& mesh) {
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
    // 64 float steps (2^-24 relative) of the largest output coordinate.
    const double magnitude = nv ? std::max(lo.max_abs(), hi.max_abs()) : 0.0;
    min_height2_ = std::pow(64.0 * magnitude / 16777216.0, 2);
    // A float centre: a float coordinate minus it is exact in double, so om_ holds the output's
    // geometry exactly, shifted (as_output()).
    for (int c = 0; c < 3; ++c) centre_[c] = double(static_cast<float>(centre_[c]));
    om_.reserve(nv, 3 * nf, nf);
    for (size_t v = 0; v < nv; ++v)
      om_.add_vertex(
          Vec3(mesh.positions[3 * v], mesh.positions[3 * v + 1], mesh.positions[3 * v + 2]) -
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
    near_visit_.assign(nf, 0);
    vertex_visit_.assign(nv, 0);
  }

  // Each vertex's quadric: the planes of its faces, and of the boundary edges it ends
  // (section 6.1).
  void add_quadrics() {
    const size_t nv = om_.n_vertices(), nf = om_.n_faces();
    quadric_.assign(nv, Quadric());
    input_normal_.assign(nf, Vec3(0.0));
    surface_normal_.assign(nv, Vec3(0.0));
    for (const FH fh : om_.faces()) {
      const uint32_t* t = &corners_[3 * size_t(fh.idx())];
      const Vec3 p0 = point(t[0]), p1 = point(t[1]), p2 = point(t[2]);
      Vec3 n = (p1 - p0) % (p2 - p0);
      const double twice_area = n.norm();
      if (!(twice_area > 0)) continue;  // zero area: no plane, no normal to keep
      n /= twice_area;
      input_normal_[size_t(fh.idx())] = n;
      for (int k = 0; k < 3; ++k) surface_normal_[t[k]] += 0.5 * twice_area * n;
      const Quadric q =
          Quadric::plane(n, -(p0 | n), s_.area_weighted_quadrics ? 0.5 * twice_area : 1.0);
      for (int k = 0; k < 3; ++k) quadric_[t[k]] += q;
    }
    // Boundary planes: through the edge, perpendicular to its face; boundary_weight times a face
    // plane's weight (1, or the squared edge length, which scales like an area).
    for (const HH hh : om_.halfedges()) {
      if (!om_.is_boundary(hh)) continue;
      const FH face = om_.face_handle(om_.opposite_halfedge_handle(hh));
      const VH a = om_.from_vertex_handle(hh), b = om_.to_vertex_handle(hh);
      const Vec3 pa = om_.point(a), edge = om_.point(b) - pa;
      Vec3 n = edge % input_normal_[size_t(face.idx())];
      const double length = n.norm();
      if (!(length > 0)) continue;
      n /= length;
      const Quadric q = Quadric::plane(
          n, -(pa | n), s_.boundary_weight * (s_.area_weighted_quadrics ? edge.sqrnorm() : 1.0));
      quadric_[size_t(a.idx())] += q;
      quadric_[size_t(b.idx())] += q;
    }
  }

  // DecimationSettings::lock_boundary and lock_seams: locked vertices never move.
  void lock_vertices(const Mesh& mesh) {
    if (s_.lock_boundary)
      for (const VH vh : om_.vertices())
        if (om_.is_boundary(vh)) om_.status(vh).set_locked(true);
    if (s_.lock_seams) {
      const std::vector<uint8_t> coincident = detail::coincident_vertices(mesh);
      for (const VH vh : om_.vertices())
        if (coincident[size_t(vh.idx())] && om_.is_boundary(vh)) {
          om_.status(vh).set_locked(true);
          ++seam_vertices_;
        }
    }
  }

  // The heap starts with every edge that can ever collapse.
  void queue_every_edge() {
    const size_t ne = om_.n_edges();
    stamp_.assign(ne, 0);
    blocked_.assign(ne, 0);
    fallback_.assign(ne, 0);
    deferred_.assign(ne, 0);
    held_.assign(ne, 0);
    held_distance_.assign(ne, Distances());
    cost_.assign(ne, 0.0);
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
    fallback_[e] = 0;
    const bool la = locked(a), lb = locked(b);
    if (la && lb) {
      blocked_[e] = uint8_t(Veto::locked);
      return false;
    }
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
    target_[e] = as_output(x);
    remove_from_[e] = uint8_t(remove);
    out.cost = std::max(0.0, q(x));
    cost_[e] = out.cost;
    deferred_[e] = 0;
    held_[e] = 0;
    out.edge = e;
    out.stamp = stamp_[e];
    return true;
  }

  void reevaluate(EH eh) {
    Candidate c;
    if (evaluate(eh, c)) heap_.push(c);
  }

  // The legality of collapsing `eh` into x in the recorded direction, or the other one when
  // either end may go; `hh` is the halfedge to collapse when the result is Veto::none.
  Veto try_edge(EH eh, const Vec3& x, HH& hh) {
    hh = om_.halfedge_handle(eh, remove_from_[size_t(eh.idx())]);
    Veto veto = legal(hh, x);
    if (veto != Veto::none && free_direction(eh)) {
      const HH other = om_.opposite_halfedge_handle(hh);
      if (legal(other, x) == Veto::none) {
        hh = other;
        veto = Veto::none;
      }
    }
    return veto;
  }

  // The quadric-optimal position of `eh` was vetoed: requeue the edge at the next cheapest of its
  // ends and midpoint (Garland & Heckbert's candidate positions), at that position's cost, which
  // is >= the vetoed one, so the order by cost stands. Each candidate is tested when it comes off
  // the heap (most are superseded by a neighbour's collapse before then); when all three have
  // been refused the edge is blocked until its neighbourhood changes. Without this a veto dropped
  // the edge, and at coarse levels collapses went to worse edges or ran out above the target.
  bool queue_fallback(EH eh, double vetoed_cost) {
    const size_t e = size_t(eh.idx());
    if (fallback_[e] >= 3) return false;
    const HH h0 = om_.halfedge_handle(eh, 0);
    const VH a = om_.from_vertex_handle(h0), b = om_.to_vertex_handle(h0);
    if (locked(a) || locked(b)) return false;  // a locked end admits one position only
    Quadric q = quadric_[size_t(a.idx())];
    q += quadric_[size_t(b.idx())];
    const Vec3 pa = om_.point(a), pb = om_.point(b);
    const Vec3 options[3] = {pb, pa, 0.5 * (pa + pb)};
    std::pair<double, int> order[3];
    for (int k = 0; k < 3; ++k) order[k] = {std::max(0.0, q(options[k])), k};
    std::sort(order, order + 3);
    const auto [cost, k] = order[fallback_[e]++];
    target_[e] = as_output(options[k]);
    // Halfedge 0 (a -> b) removes a: keeping b's position removes a, keeping a's removes b. An
    // interior end next to a boundary one is the one removed (evaluate()'s rule), whatever the
    // position.
    const bool ba = om_.is_boundary(a), bb = om_.is_boundary(b);
    remove_from_[e] = uint8_t(ba != bb ? (ba ? 1 : 0) : (k == 1 ? 1 : 0));
    cost_[e] = std::max(cost, vetoed_cost);
    deferred_[e] = 0;  // a new position: the aspect-ratio limit applies to it afresh
    held_[e] = 0;
    heap_.push(Candidate{cost_[e], uint32_t(e), ++stamp_[e]});
    return true;
  }

  // OpenMesh's topological tests (those of BaseDecimaterT::is_collapse_legal) and the geometric
  // vetoes of DecimationSettings, for removing from_vertex(hh) into a vertex at x.
  Veto legal(HH hh, const Vec3& x) {
    inherited_ = false;
    const VH v0 = om_.from_vertex_handle(hh), v1 = om_.to_vertex_handle(hh);
    if (locked(v0)) return Veto::locked;
    if (locked(v1) && !(x == om_.point(v1))) return Veto::locked;  // a locked vertex does not move
    if (!om_.is_collapse_ok(hh)) return Veto::topology;
    const HH oh = om_.opposite_halfedge_handle(hh);
    const FH fl = om_.face_handle(hh), fr = om_.face_handle(oh);
    const VH vl = fl.is_valid() ? om_.to_vertex_handle(om_.next_halfedge_handle(hh)) : VH();
    const VH vr = fr.is_valid() ? om_.to_vertex_handle(om_.next_halfedge_handle(oh)) : VH();
    if (vl.is_valid() && vr.is_valid() && om_.find_halfedge(vl, vr).is_valid() &&
        om_.valence(vl) == 3 && om_.valence(vr) == 3)
      return Veto::topology;  // would leave a doubled triangle
    if (om_.is_boundary(v0)) {
      if (!om_.is_boundary(v1)) return Veto::topology;
      if (vl.is_valid() && vr.is_valid()) return Veto::topology;
    }
    if (om_.cw_rotated_halfedge_handle(om_.cw_rotated_halfedge_handle(hh)) == hh)
      return Veto::topology;  // v0 has a single face

    // Texture coordinates the kept vertex would get, for the texture-space fold test below.
    float attributes_x[kMaxStride];
    const int uv = layout_.texcoord;
    if (uv >= 0) surface_.attributes_at(v0, v1, x, attributes_x);

    const Vec3 merged = surface_normal_[size_t(v0.idx())] + surface_normal_[size_t(v1.idx())];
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
        if (!(after > 0)) return Veto::zero_area;  // a collapse must not create one
        const double shape = aspect(q[0], q[1], q[2], after);
        // Nor one flat in the output's floats: lower than a few float steps of its coordinates
        // (height^2 = twice the area / aspect), its normal is rounding noise and the rounded
        // face may be degenerate or folded.
        if (after < min_height2_ * shape) return Veto::zero_area;
        if (before > 0 && (m | n) < cos_max_ * after * before) return Veto::normal;  // flips
        if (drifts(m, after, fh, t, v0, v1, merged)) return Veto::normal;
        worst_after = std::max(worst_after, shape);
        if (uv >= 0) {
          // Folds over in texture space (or collapses to zero area there): the texture would be
          // mirrored or smeared on this face. A face already without texture area is left alone.
          const float* c[3];
          for (int k = 0; k < 3; ++k) c[k] = &attributes_[stride() * t[k] + uv];
          const double uv_before = uv_area(c[0], c[1], c[2]);
          for (int k = 0; k < 3; ++k)
            if (t[k] == uint32_t(v0.idx()) || t[k] == uint32_t(v1.idx())) c[k] = attributes_x + uv;
          if (uv_before != 0 && !(uv_area(c[0], c[1], c[2]) * uv_before > 0))
            return Veto::texture;
        }
      }
    const bool sliver = s_.max_aspect_ratio > 0 && worst_after > s_.max_aspect_ratio &&
                        worst_after > worst_before;
    if (sliver && !deferred_[size_t(om_.edge_handle(hh).idx())]) return Veto::aspect;
    if (s_.prevent_local_intersections && creates_local_intersection(hh, v0, v1, fl, fr, x))
      return Veto::intersection;
    return Veto::none;
  }

  // The input surface for the distance hold, and its scale.
  void capture_input() {
    std::vector<Vec3> points(om_.n_vertices());
    Vec3 lo(std::numeric_limits<double>::max()), hi(-std::numeric_limits<double>::max());
    for (size_t v = 0; v < points.size(); ++v) {
      points[v] = om_.point(VH(int(v)));
      lo.minimize(points[v]), hi.maximize(points[v]);
    }
    distance_ = std::make_unique<detail::InputDistance>(points, corners_);
    stands_.assign(points.size(), 1);
    floor_ = points.empty() ? 0.0 : kDistanceFloor * (hi - lo).norm();
  }

  // How far the faces the collapse of hh into x makes lie from the input surface: the largest
  // distance of a few points of each (x, and the thirds of the fan's faces that move with it)
  // from the input faces around the input vertices merged into the fan's corners. Only a
  // distance above max_distance_ is needed exactly (it is what the hold compares and the
  // running maximum keeps); below it, max_distance_ is returned, which lets most points stop at
  // the first input face within it.
  Distances fan_distance(HH hh, const Vec3& x) {
    const VH v0 = om_.from_vertex_handle(hh), v1 = om_.to_vertex_handle(hh);
    const FH fl = om_.face_handle(hh), fr = om_.face_handle(om_.opposite_halfedge_handle(hh));
    const uint32_t i0 = uint32_t(v0.idx()), i1 = uint32_t(v1.idx());
    samples_.clear();
    samples_.push_back(x);
    fan_faces_.clear();
    for (const VH v : {v0, v1})
      for (const HH h : om_.voh_range(v)) {
        const FH fh = om_.face_handle(h);
        if (!fh.is_valid() || fh == fl || fh == fr) continue;
        // The face (v, a, b) becomes (x, a, b): the thirds of edge x a and its centre; those of
        // edge x b are the next face's x a, unless that edge is on the boundary.
        const HH next = om_.next_halfedge_handle(h);
        const Vec3 a = om_.point(om_.to_vertex_handle(h)), b = om_.point(om_.to_vertex_handle(next));
        if (((a - x) % (b - x)).sqrnorm() > 0) fan_faces_.push_back({x, a, b});
        samples_.push_back((2.0 * x + a) / 3.0);
        samples_.push_back((x + 2.0 * a) / 3.0);
        samples_.push_back((x + a + b) / 3.0);
        if (om_.is_boundary(om_.opposite_halfedge_handle(om_.next_halfedge_handle(next)))) {
          samples_.push_back((2.0 * x + b) / 3.0);
          samples_.push_back((x + 2.0 * b) / 3.0);
        }
      }
    // The other direction first: the input vertices merged into v0 and v1 against the new fan
    // (a fan that stays on the surface can still leave a protrusion of the input behind).
    double worst = max_distance_.in * max_distance_.in;
    for (const uint32_t v : {i0, i1})
      distance_->for_each_merged(v, [&](const Vec3& p) {
        double best = std::numeric_limits<double>::max();
        for (size_t k = 0; k < fan_faces_.size() && best > worst; ++k) {
          double w[3];
          const std::array<Vec3, 3>& t = fan_faces_[k];
          best = std::min(best, detail::closest_on_triangle(p, t[0], t[1], t[2], w));
        }
        if (!fan_faces_.empty()) worst = std::max(worst, best);
      });
    // Then the fan's points against the input faces around the input vertices merged into v0
    // and v1: most points lie within the largest distance so far of one of them, which settles
    // them.
    Distances d;
    d.in = std::sqrt(worst);
    worst = max_distance_.out * max_distance_.out;
    const double enough = worst;
    distance_->start();
    distance_->add(i0);
    distance_->add(i1);
    open_.clear();
    for (const Vec3& p : samples_) {
      const double d2 = distance_->nearest(p, 0, distance_->patch_size(),
                                           std::numeric_limits<double>::max(), enough);
      if (d2 > enough) open_.push_back({p, d2});
    }
    d.out = std::sqrt(worst);
    if (open_.empty()) return d;
    // Then those around the fan's other corners, for the points still farther than that.
    const size_t first = distance_->patch_size();
    ++vertex_stamp_;
    vertex_visit_[i0] = vertex_visit_[i1] = vertex_stamp_;
    for (const VH v : {v0, v1})
      for (const VH w : om_.vv_range(v))
        if (vertex_visit_[size_t(w.idx())] != vertex_stamp_) {
          vertex_visit_[size_t(w.idx())] = vertex_stamp_;
          distance_->add(uint32_t(w.idx()));
        }
    for (const auto& [p, d2] : open_)
      worst = std::max(worst, distance_->nearest(p, first, distance_->patch_size(), d2, worst));
    d.out = std::sqrt(worst);
    return d;
  }

  // The cumulative half of the normal limit (DecimationSettings::max_normal_deviation_degrees):
  // does face `fh` (corners t, v0 and v1 merging), with new normal m of length `after`, turn
  // more than the limit from every normal of the input surface it stands for? Those are its own
  // input normal and, for each corner, the summed normal of the input faces around the vertices
  // collapsed into that corner (`merged` for v0 and v1 together). The face's own input normal
  // alone stood for less and less of the surface as the face grew: at 2 % of the faces a face
  // spans hundreds of input faces, and holding it within 45 degrees of one of them refused the
  // collapses of thin parts (CGAL's elk.off at 2 %: 1.77x CGAL GH's Hausdorff distance with it,
  // 1.05x without it). Each reference is a positive sum of input normals, so on a heightfield
  // whose input normals tilt at most T from up every one of them tilts at most T as well and the
  // output's faces at most T + the limit (Decimate.NoNormalFlipsOnTerrain).
  bool drifts(const Vec3& m, double after, FH fh, const uint32_t* t, VH v0, VH v1,
              const Vec3& merged) const {
    const Vec3& n_in = input_normal_[size_t(fh.idx())];
    if (!(n_in.sqrnorm() > 0) || (m | n_in) >= cos_max_ * after) return false;
    for (int k = 0; k < 3; ++k) {
      const bool moved = t[k] == uint32_t(v0.idx()) || t[k] == uint32_t(v1.idx());
      const Vec3& r = moved ? merged : surface_normal_[t[k]];
      const double length = r.norm();
      if (length > 0 && (m | r) >= cos_max_ * after * length) return false;
    }
    return true;
  }

  // Would a face around the merged vertex at x cut through another face of the mesh? The flip
  // tests above catch folds between neighbours; this catches a moved fan passing through other
  // faces: one or two rings further out (measured on CGAL's joint.off, rotor.off and femur.off,
  // whose 10 % outputs self-intersected without it), or far away on the surface but near in
  // space, which coarse faces reach: another strand of a knot, the other wall of a thin part,
  // another component.
  //
  // First the faces of the vertices next to v0 and v1 (the two rings around the edge), from the
  // mesh's own lists, which legal() has just read. Then every other face whose box meets a new
  // face's box (tree_), when the faces are few (at most kEveryFaceBelow alive) or the new faces
  // reach out of the box of the faces just tested (long faces, e.g. a collapse taken beyond the
  // aspect-ratio limit: CGAL's turbine.off at 0.5 % had 9 pairs of crossing faces with the two
  // rings only). Above kEveryFaceBelow faces a face of another part of the surface that lies
  // inside the two rings' box is not seen: testing every collapse against the tree cost 18-25 %
  // of the decimation time (bench/meshlod.md, "The intersection test"), and no such crossing
  // was found in the outputs of bench/meshlod.md's 29 meshes at 10 % and 2 % with the two rings
  // alone; the crossings the two rings missed came at coarse levels (CGAL's knot1.off at 0.5 %,
  // 58 faces; the nested spheres of DecimateQuality.NoSelfIntersectionBetweenFacesFarApartOnTheSurface).
  //
  // A crossing counts only if the other face did not already cross a face around the collapse
  // before it (crossed_before): next to an intersection the input had, every collapse would be
  // refused otherwise (CGAL's mask_cone.off stopped at 77 faces for 46 asked), and letting it
  // pass creates no intersection the input did not have.
  bool creates_local_intersection(HH hh, VH v0, VH v1, FH fl, FH fr, const Vec3& x) {
    collect_fan(v0, v1, fl, fr, x);
    fan_of_ = {hh.idx(), x};
    gone_v_[0] = v0, gone_v_[1] = v1;
    ++visit_stamp_;
    for (const FanFace& f : fan_) face_visit_[f.face] = visit_stamp_;
    if (fl.is_valid()) face_visit_[size_t(fl.idx())] = visit_stamp_;
    if (fr.is_valid()) face_visit_[size_t(fr.idx())] = visit_stamp_;
    inherited_ = false;
    if (fan_.empty()) return false;
    ring_.clear();
    ++vertex_stamp_;
    for (const VH v : {v0, v1}) vertex_visit_[size_t(v.idx())] = vertex_stamp_;
    for (const VH v : {v0, v1})
      for (const VH w : om_.vv_range(v))
        if (vertex_visit_[size_t(w.idx())] != vertex_stamp_) {
          vertex_visit_[size_t(w.idx())] = vertex_stamp_;
          ring_.push_back(w);
        }
    detail::Box tested{fan_[0].lo, fan_[0].lo};  // the box of the faces tested
    for (const VH w : ring_)
      for (const FH fh : om_.vf_range(w)) {
        const uint32_t g = uint32_t(fh.idx());
        if (face_visit_[g] == visit_stamp_) continue;
        face_visit_[g] = visit_stamp_;
        if (fan_crosses(g, &tested)) return true;
      }
    fan_boxes_.clear();
    detail::Box fan_box{fan_[0].lo, fan_[0].hi};
    for (const FanFace& f : fan_) {
      fan_boxes_.push_back(detail::Box{f.lo, f.hi});
      fan_box.include(fan_boxes_.back());
    }
    if (faces_alive_ > kEveryFaceBelow && tested.contains(fan_box)) return false;
    if (tree_.empty() || kRebuildFraction * faces_alive_ <= tree_.built_over()) build_tree();
    return tree_.any_overlapping(fan_boxes_.data(), fan_boxes_.size(), [&](uint32_t g) {
      return face_visit_[g] != visit_stamp_ && fan_crosses(g, nullptr);
    });
  }

  // Does a face of fan_ cross face g (and not cross it before the collapse: then it sets
  // inherited_ instead)? Adds g's box to *box if given.
  bool fan_crosses(uint32_t g, detail::Box* box) {
    const uint32_t* t = &corners_[3 * size_t(g)];
    const Vec3 q[3] = {point(t[0]), point(t[1]), point(t[2])};
    Vec3 lo = q[0], hi = q[0];
    for (int k = 1; k < 3; ++k) lo.minimize(q[k]), hi.maximize(q[k]);
    if (box) box->include(detail::Box{lo, hi});
    const Vec3 n = (q[1] - q[0]) % (q[2] - q[0]);
    for (const FanFace& f : fan_) {
      if (f.hi[0] < lo[0] || hi[0] < f.lo[0] || f.hi[1] < lo[1] || hi[1] < f.lo[1] ||
          f.hi[2] < lo[2] || hi[2] < f.lo[2])
        continue;
      // Either face strictly on one side of the other's plane: faces_cross's first two axes
      // would separate them; most pairs end here, at a fraction of its cost.
      const bool shared = shares_corner(f.v, t);
      if (one_side(f.n, f.p[0], q, shared) || one_side(n, q[0], f.p, shared)) continue;
      if (!faces_cross(f.p, f.v, q, t)) continue;
      if (!crossed_before(g, q, t)) return true;
      inherited_ = true;
      return false;  // every crossing with g continues one the input had
    }
    return false;
  }

  // Did face g (points q, corners t) cross, before the collapse, another face the collapse
  // changes or one next to them (the faces of v0, v1 and of the vertices next to them)? Then a
  // crossing of g and the new fan continues an intersection the mesh had there rather than
  // making one. Requiring the same pair of faces before and after (enough while only the two
  // rings were tested) froze a thin ring whose input's pole fans cross its tube far from their
  // own vertices at 1,062 faces for 64 asked
  // (Decimate.NormalLimitFollowsTheSurfaceACoarseFaceStandsFor): the fan's faces there cross
  // faces the old ones did not, an intersection curve moving along the surface. Only reached
  // for a crossing, so its cost is that of meshes with intersections.
  bool crossed_before(uint32_t g, const Vec3* q, const uint32_t* t) {
    ++vertex_stamp_;
    ++near_stamp_;
    const auto crossed_around = [&](VH w) {
      for (const FH fh : om_.vf_range(w)) {
        const size_t h = size_t(fh.idx());
        if (near_visit_[h] == near_stamp_ || h == g) continue;
        near_visit_[h] = near_stamp_;
        const uint32_t* c = &corners_[3 * h];
        const Vec3 p[3] = {point(c[0]), point(c[1]), point(c[2])};
        if (faces_cross(p, c, q, t)) return true;
      }
      return false;
    };
    for (const VH v : {gone_v_[0], gone_v_[1]}) vertex_visit_[size_t(v.idx())] = vertex_stamp_;
    for (const VH v : {gone_v_[0], gone_v_[1]}) {
      if (crossed_around(v)) return true;
      for (const VH w : om_.vv_range(v))
        if (vertex_visit_[size_t(w.idx())] != vertex_stamp_) {
          vertex_visit_[size_t(w.idx())] = vertex_stamp_;
          if (crossed_around(w)) return true;
        }
    }
    return false;
  }

  detail::Box face_box(FH fh) const {
    const uint32_t* t = &corners_[3 * size_t(fh.idx())];
    detail::Box b{point(t[0]), point(t[0])};
    for (int k = 1; k < 3; ++k) b.lo.minimize(point(t[k])), b.hi.maximize(point(t[k]));
    return b;
  }

  // tree_ over the faces alive now.
  void build_tree() {
    std::vector<uint32_t> faces;
    faces.reserve(faces_alive_);
    std::vector<detail::Box> boxes(om_.n_faces());
    for (const FH fh : om_.faces()) {  // skips deleted faces
      faces.push_back(uint32_t(fh.idx()));
      boxes[size_t(fh.idx())] = face_box(fh);
    }
    tree_.build(faces, boxes);
  }

  // fan_: the faces around v0 and v1 that survive the collapse, before and after it.
  void collect_fan(VH v0, VH v1, FH fl, FH fr, const Vec3& x) {
    const uint32_t i0 = uint32_t(v0.idx()), i1 = uint32_t(v1.idx());
    fan_.clear();
    for (const VH v : {v0, v1})
      for (const FH fh : om_.vf_range(v)) {
        if (fh == fl || fh == fr) continue;
        FanFace f;
        const uint32_t* t = &corners_[3 * size_t(fh.idx())];
        for (int k = 0; k < 3; ++k) {
          f.v[k] = t[k] == i0 ? i1 : t[k];
          f.before[k] = point(t[k]);
          f.p[k] = f.v[k] == i1 ? x : f.before[k];
        }
        f.n = (f.p[1] - f.p[0]) % (f.p[2] - f.p[0]);
        f.lo = f.hi = f.p[0];
        for (int k = 1; k < 3; ++k) f.lo.minimize(f.p[k]), f.hi.maximize(f.p[k]);
        f.face = uint32_t(fh.idx());
        fan_.push_back(f);
      }
  }

  static bool shares_corner(const uint32_t* ia, const uint32_t* ib) {
    for (int k = 0; k < 3; ++k)
      if (ib[k] == ia[0] || ib[k] == ia[1] || ib[k] == ia[2]) return true;
    return false;
  }

  // Do the points b (shrunk towards their centroid as faces_cross shrinks them if `shrunk`) lie
  // strictly on one side of the plane through `origin` with normal n? Then a triangle in that
  // plane and b do not cross: faces_cross's first axis (or second) separates them; this is the
  // same test from the plane's normal computed once per face instead of once per pair.
  static bool one_side(const Vec3& n, const Vec3& origin, const Vec3* b, bool shrunk) {
    double d[3];
    for (int k = 0; k < 3; ++k) d[k] = n | (b[k] - origin);
    if (shrunk) {
      const double centre = (d[0] + d[1] + d[2]) / 3.0;
      for (double& dk : d) dk += kShrink * (centre - dk);
    }
    return (d[0] > 0 && d[1] > 0 && d[2] > 0) || (d[0] < 0 && d[1] < 0 && d[2] < 0);
  }

  // Do triangles a and b (corner ids ia, ib) cross? Neighbours touch at their shared corners:
  // they are shrunk a little towards their centroids first, so that only a real crossing (a fold
  // through the other face) overlaps.
  static bool faces_cross(const Vec3* a, const uint32_t* ia, const Vec3* b, const uint32_t* ib) {
    bool shares = false;
    for (int k = 0; k < 3 && !shares; ++k) shares = ib[k] == ia[0] || ib[k] == ia[1] || ib[k] == ia[2];
    if (!shares) return triangles_overlap(a, b);
    Vec3 sa[3], sb[3];
    const Vec3 ca = (a[0] + a[1] + a[2]) / 3.0, cb = (b[0] + b[1] + b[2]) / 3.0;
    for (int k = 0; k < 3; ++k) {
      sa[k] = a[k] + kShrink * (ca - a[k]);
      sb[k] = b[k] + kShrink * (cb - b[k]);
    }
    return triangles_overlap(sa, sb);
  }

  size_t stride() const { return size_t(layout_.stride); }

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
      surface_.attributes_at(v0, v1, x, attributes_x);
      surface_.release_fan(v0, v1, fl, fr);
    }
    // corners_ of the fan now name v1 instead of v0; v1 moves to x below.
    om_.collapse(hh);
    om_.set_point(v1, x);
    surface_.invalidate();  // the mesh changed
    if (stride() > 0) {
      std::copy(attributes_x, attributes_x + stride(), &attributes_[stride() * i1]);
      surface_.reassign(v1);
    }
    // x is often one of the ends (locks, the edge fallback): then copy that end's float exactly.
    if (x == p0)
      std::copy(&positions_[3 * i0], &positions_[3 * i0] + 3, &positions_[3 * i1]);
    else if (!(x == p1))
      for (int k = 0; k < 3; ++k) positions_[3 * i1 + k] = static_cast<float>(x[k] + centre_[k]);
    quadric_[i1] += quadric_[i0];
    surface_normal_[i1] += surface_normal_[i0];
    if (distance_) {
      distance_->merge(i0, i1);
      stands_[i1] += stands_[i0];
    }
    // v1's quadric and position changed: its edges get new costs. Around its neighbours, faces
    // changed shape, so collapses vetoed there may have become legal.
    if (!tree_.empty()) {
      for (const FH fh : {fl, fr})
        if (fh.is_valid()) tree_.remove(uint32_t(fh.idx()));
      // fan_ holds the new faces' boxes when legal() tested this collapse last (it always does
      // before a collapse when the tree exists: the intersection test is its last rule).
      if (fan_of_ == std::make_pair(hh.idx(), x))
        for (const FanFace& f : fan_) tree_.update(f.face, detail::Box{f.lo, f.hi});
      else
        for (const FH fh : om_.vf_range(v1)) tree_.update(uint32_t(fh.idx()), face_box(fh));
    }
    for (const EH eh : om_.ve_range(v1)) reevaluate(eh);
    for (const VH w : om_.vv_range(v1))
      for (const EH eh : om_.ve_range(w))
        if (blocked_[size_t(eh.idx())]) reevaluate(eh);
  }

  // 1e-4 of the way to the centroid: far above rounding, far below a visible fold.
  static constexpr double kShrink = 1e-4;
  struct FanFace {
    uint32_t v[3];
    Vec3 p[3], before[3];  // after and before the collapse
    Vec3 lo, hi;
    Vec3 n;  // (p[1] - p[0]) x (p[2] - p[0])
    uint32_t face;
  };
  std::vector<FanFace> fan_;
  std::pair<int, Vec3> fan_of_{-1, Vec3(0.0)};  // the halfedge and position fan_ was made for
  VH gone_v_[2];  // the ends of the edge being tested (crossed_before)
  std::vector<uint32_t> near_visit_;  // per face: near_stamp_ when crossed_before tested it
  uint32_t near_stamp_ = 0;
  std::vector<uint32_t> face_visit_;
  // creates_local_intersection's candidates: the current faces' boxes (built at its first call,
  // rebuilt once the faces alive are 1 / kRebuildFraction of those it was built over: the
  // faces grow as they go, and with them the inner boxes, which makes queries visit more
  // nodes; a rebuild costs a few milliseconds per 10,000 faces).
  static constexpr size_t kRebuildFraction = 4;
  // Below this many faces every collapse is tested against every face its new faces' box meets
  // (creates_local_intersection).
  static constexpr size_t kEveryFaceBelow = 4096;
  detail::FaceTree tree_;
  std::vector<detail::Box> fan_boxes_;
  std::vector<VH> ring_;  // the vertices next to the edge being tested
  std::vector<uint32_t> vertex_visit_;
  uint32_t vertex_stamp_ = 0;
  uint32_t visit_stamp_ = 0;
  DecimationSettings s_;
  bool record_;
  OmMesh om_;
  Vec3 centre_;
  std::vector<uint32_t> corners_;
  std::vector<float> positions_;
  detail::AttributeLayout layout_;
  std::vector<float> attributes_;                             // layout_.stride per vertex
  detail::InputSurface surface_{om_, corners_, attributes_};  // only with attributes
  size_t seam_vertices_ = 0;
  double cos_max_ = -2.0;
  double min_height2_ = 0;  // the squared height below which a new face counts as zero-area
  bool defer_slivers_ = false;  // aspect_penalty finite: the aspect-ratio limit defers
  size_t faces_alive_ = 0;
  std::vector<Quadric> quadric_;
  std::vector<Vec3> input_normal_;  // of each input face (0 for a zero-area one)
  // Per vertex: the area-weighted normals of the input faces around it, summed over the vertices
  // collapsed into it (drifts()).
  std::vector<Vec3> surface_normal_;
  std::vector<uint32_t> stamp_;
  std::vector<uint8_t> blocked_, remove_from_, fallback_;
  bool inherited_ = false;  // the last legal() let an overlap pass that was there before
  size_t fallback_collapses_ = 0, inherited_overlaps_ = 0, deferred_collapses_ = 0;
  // Per edge: deferred_ 1 once its collapse has been requeued at aspect_penalty times its cost
  // (the aspect-ratio limit no longer applies to it); cost_ its quadric cost before that.
  std::vector<uint8_t> deferred_;
  std::vector<double> cost_;
  // The distance hold: per edge, held_ 1 once its collapse has gone back into the queue at
  // kHoldPenalty times its cost, with the distance measured then; the largest distance of the
  // collapses taken; distances below floor_ (kDistanceFloor of the diagonal) are never held.
  // (1e-5: far below any error a decimation to a visible level makes, so that the first
  // collapses of a flat region, where the largest distance so far is 0, are not all held.)
  static constexpr double kHoldPenalty = 2.0;
  static constexpr double kDistanceFloor = 1e-5;
  std::unique_ptr<detail::InputDistance> distance_;
  std::vector<uint8_t> held_;
  std::vector<Distances> held_distance_;
  Distances max_distance_;
  double floor_ = 0;
  size_t held_collapses_ = 0;
  // Collapses whose two ends stand for fewer input vertices than this together are not
  // measured: at the input's own resolution the new fan's faces lie over the input faces whose
  // planes the kept vertex's quadric holds, so the cost measures them; measuring every collapse
  // cost ~50 % of the decimation time (bunny00.off at 10 %), from 4 on ~25 % (from 8, the
  // largest distance so far is measured too late to catch turbine.off's collapse at 10 %).
  static constexpr uint32_t kMeasuredFrom = 4;
  // For a one-off decimation to a face target (simplify()), collapses are measured only once the
  // faces left are within kMeasureWindow times the target, and held only within kHoldWindow
  // times it (the collapses between set the running maximum the hold compares with). The
  // collapses the hold is for come in the last percent of the run, where the quadric costs are
  // close together; measuring the whole run costs 25-38 % of the decimation time. (decimate()
  // and build_progressive_mesh measure every collapse: a level extracted from a progressive
  // mesh is the mesh decimate() makes for its face count, which a window relative to the
  // target would break.) At 1.5 and 1.25, bull.off at 2 % went back to 1.34x CGAL GH's
  // Hausdorff distance.
  static constexpr double kMeasureWindow = 2.0, kHoldWindow = 1.5;
  std::vector<uint32_t> stands_;  // how many input vertices each vertex stands for
  uint32_t stands_for(EH eh) const {
    const HH h = om_.halfedge_handle(eh, 0);
    return stands_[size_t(om_.from_vertex_handle(h).idx())] +
           stands_[size_t(om_.to_vertex_handle(h).idx())];
  }
  std::vector<Vec3> samples_;
  std::vector<std::array<Vec3, 3>> fan_faces_;
  std::vector<std::pair<Vec3, double>> open_;
  std::vector<Vec3> target_;
  Heap heap_;
  detail::CollapseRun run_;
};

}  // namespace

namespace detail {

CollapseRun run_collapses(const Mesh& mesh, const DecimationSettings& settings, size_t target_faces,
                          bool record, bool one_off) {
  Engine engine(mesh, settings, record);
  engine.run(target_faces, one_off);
  std::string why = engine.stopped_because(target_faces);
  CollapseRun run = engine.finish();
  run.stopped_because = std::move(why);
  return run;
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
  const RepairedMesh repaired = repair_mesh(mesh, lenient);
  decimate_repaired(repaired.mesh, settings, result, false);
  result.faces_before = mesh.face_count();
  result.faces_rejected_on_import = repaired.report.faces_removed();
}

void decimate_repaired(const Mesh& mesh, const DecimationSettings& settings,
                       DecimationResult& result, bool one_off) {
  result.faces_before = mesh.face_count();
  result.source_vertex.clear();
  result.mesh = Mesh();
  result.faces_rejected_on_import = 0;
  const CollapseRun run = run_collapses(mesh, settings, settings.target_faces, false, one_off);
  const size_t nv = mesh.vertex_count();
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
  result.stopped_because = run.stopped_because;
  result.fallback_collapses = run.fallback_collapses;
  result.inherited_overlaps = run.inherited_overlaps;
  result.deferred_collapses = run.deferred_collapses;
  result.held_collapses = run.held_collapses;
}

}  // namespace detail
}  // namespace thicket::meshlod
