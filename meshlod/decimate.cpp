// Quadric-error decimation with OpenMesh's DecimaterT:
//   M. Garland, P. Heckbert, "Surface Simplification Using Quadric Error Metrics", SIGGRAPH 1997.
// ModBoundaryQuadricT (below: ModQuadricT plus boundary planes) gives the collapse priority;
// ModNormalFlippingT, ModInputNormalT (below) and ModAspectRatioT are binary constraints that veto
// collapses.
#include "meshlod/decimate.h"

#include "meshlod/collapse_engine.h"

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModAspectRatioT.hh>
#include <OpenMesh/Tools/Decimater/ModNormalFlippingT.hh>
// After the mesh headers: QuadricT.hh uses vector_traits without including it.
#include <OpenMesh/Core/Geometry/QuadricT.hh>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace thicket::meshlod {
namespace {

// Double-precision points: terrain tiles far from the origin lose too many bits in float for the
// quadrics and normal tests. Input floats convert to double and back exactly.
struct Traits : OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
  using Normal = OpenMesh::Vec3d;
};
using OmMesh = OpenMesh::TriMesh_ArrayKernelT<Traits>;

// Collapse priority: the quadric error metric of Garland & Heckbert (1997), as in OpenMesh's
// ModQuadricT (area-weighted plane quadrics of the faces around each vertex, summed as vertices
// merge, evaluated at the kept vertex), plus the boundary constraint planes of their section 6.1
// that ModQuadricT lacks: for every boundary edge, the plane through the edge perpendicular to its
// face, weighted by the squared edge length (so it scales like the area-weighted face planes).
// Without them nothing penalises moving a boundary vertex along its face plane, and an open mesh
// erodes from its edges: the test terrain's Hausdorff error at 50 % was 9.5e-3 of the diagonal
// with ModQuadricT and 2.1e-4 with its boundary locked.
template <class MeshT>
class ModBoundaryQuadricT : public OpenMesh::Decimater::ModBaseT<MeshT> {
 public:
  DECIMATING_MODULE(ModBoundaryQuadricT, MeshT, BoundaryQuadric);
  using Quadric = OpenMesh::Geometry::QuadricT<double>;

  explicit ModBoundaryQuadricT(MeshT& mesh) : Base(mesh, false) { mesh.add_property(quadrics_); }
  ~ModBoundaryQuadricT() override { Base::mesh().remove_property(quadrics_); }

  void initialize() override {
    MeshT& m = Base::mesh();
    for (const auto vh : m.vertices()) m.property(quadrics_, vh).clear();
    for (const auto fh : m.faces()) {
      auto fv = m.fv_iter(fh);
      const auto v0 = *fv, v1 = *++fv, v2 = *++fv;
      const OpenMesh::Vec3d p0 = m.point(v0), p1 = m.point(v1), p2 = m.point(v2);
      OpenMesh::Vec3d n = (p1 - p0) % (p2 - p0);
      const double twice_area = n.norm();
      if (twice_area > 0) n /= twice_area;
      Quadric q(n[0], n[1], n[2], -(p0 | n));
      q *= 0.5 * twice_area;
      for (const auto v : {v0, v1, v2}) m.property(quadrics_, v) += q;
    }
    for (const auto hh : m.halfedges()) {
      if (!m.is_boundary(hh)) continue;
      const auto face = m.face_handle(m.opposite_halfedge_handle(hh));
      const auto a = m.from_vertex_handle(hh), b = m.to_vertex_handle(hh);
      const OpenMesh::Vec3d pa = m.point(a), edge = m.point(b) - pa;
      OpenMesh::Vec3d n = edge % m.calc_face_normal(face);
      const double length = n.norm();  // = |edge| when the face is not degenerate
      if (!(length > 0)) continue;
      n /= length;
      Quadric q(n[0], n[1], n[2], -(pa | n));
      q *= kBoundaryWeight * edge.sqrnorm();
      m.property(quadrics_, a) += q;
      m.property(quadrics_, b) += q;
    }
  }

  float collapse_priority(const CollapseInfo& ci) override {
    Quadric q = Base::mesh().property(quadrics_, ci.v0);
    q += Base::mesh().property(quadrics_, ci.v1);
    return float(q(ci.p1));
  }

  void postprocess_collapse(const CollapseInfo& ci) override {
    Base::mesh().property(quadrics_, ci.v1) += Base::mesh().property(quadrics_, ci.v0);
  }

 private:
  // Relative weight of a boundary plane against the face planes (which weigh area ~ |edge|^2/2).
  static constexpr double kBoundaryWeight = 1.0;
  OpenMesh::VPropHandleT<Quadric> quadrics_;
};

// Binary constraint: refuses a collapse that would turn any face it changes more than
// max_deviation away from the normal *that face had in the input*.
//
// ModNormalFlippingT compares with the face's current normal, which the decimater updates after
// every collapse, so the bound holds per collapse only: a face can drift 45 degrees at a time and
// end up edge-on or upside down (measured on a terrain with 64-degree slopes, decimated with
// ModNormalFlippingT alone: 5 edge-on faces at 50 %, 1 at 20 % and 10 %). Against the input normal
// the bound is cumulative: if every input normal is within T of "up", every output normal is within
// T + max_deviation of it, so T + max_deviation < 90 degrees rules out downward faces. Face handles
// survive collapses (only the two faces on the collapsed edge are deleted), so each face's input
// normal is well defined.
template <class MeshT>
class ModInputNormalT : public OpenMesh::Decimater::ModBaseT<MeshT> {
 public:
  DECIMATING_MODULE(ModInputNormalT, MeshT, InputNormal);

  explicit ModInputNormalT(MeshT& mesh) : Base(mesh, true) { mesh.add_property(input_normal_); }
  ~ModInputNormalT() override { Base::mesh().remove_property(input_normal_); }

  void set_max_deviation_degrees(double degrees) {
    min_cos_ = std::cos(degrees * 3.14159265358979323846 / 180.0);
  }

  void initialize() override {
    MeshT& m = Base::mesh();
    for (const auto fh : m.faces()) m.property(input_normal_, fh) = m.calc_face_normal(fh);
  }

  float collapse_priority(const CollapseInfo& ci) override {
    MeshT& m = Base::mesh();
    m.set_point(ci.v0, ci.p1);  // simulate the collapse
    bool legal = true;
    for (const auto fh : m.vf_range(ci.v0)) {
      if (fh == ci.fl || fh == ci.fr) continue;  // deleted by the collapse
      const auto& n0 = m.property(input_normal_, fh);
      // A degenerate input face has no normal to keep; a collapse may well repair it.
      if (n0.sqrnorm() == 0) continue;
      // calc_face_normal returns 0 for a face the collapse makes degenerate: refused too.
      if (OpenMesh::dot(n0, m.calc_face_normal(fh)) < min_cos_) {
        legal = false;
        break;
      }
    }
    m.set_point(ci.v0, ci.p0);  // undo
    return legal ? float(Base::LEGAL_COLLAPSE) : float(Base::ILLEGAL_COLLAPSE);
  }

 private:
  OpenMesh::FPropHandleT<typename MeshT::Normal> input_normal_;
  double min_cos_ = 0.0;
};

void validate_settings(const DecimationSettings& s) {
  const double d = s.max_normal_deviation_degrees;
  if (!(d > 0.0 && d <= 180.0))
    throw std::invalid_argument("thicket::meshlod::decimate: max_normal_deviation_degrees = " +
                                std::to_string(d) + " is outside (0, 180]");
  const double a = s.max_aspect_ratio;
  // Below ~1.2 even an equilateral triangle (1.155) fails, so every collapse would be vetoed
  // unless it improves the worst triangle: almost certainly a units mistake.
  if (!(a == 0.0 || (a >= 1.2 && std::isfinite(a))))
    throw std::invalid_argument("thicket::meshlod::decimate: max_aspect_ratio = " +
                                std::to_string(a) + " must be 0 (no limit) or in [1.2, inf)");
  if (!(s.aspect_penalty >= 1.0))
    throw std::invalid_argument("thicket::meshlod::decimate: aspect_penalty = " +
                                std::to_string(s.aspect_penalty) +
                                " must be >= 1 (INFINITY: the aspect-ratio limit refuses)");
  if (!(s.distance_hold == 0.0 || (s.distance_hold >= 1.0 && std::isfinite(s.distance_hold))))
    throw std::invalid_argument("thicket::meshlod::decimate: distance_hold = " +
                                std::to_string(s.distance_hold) + " must be 0 (off) or in [1, inf)");
  if (!(s.boundary_weight > 0.0 && std::isfinite(s.boundary_weight)))
    throw std::invalid_argument("thicket::meshlod::decimate: boundary_weight = " +
                                std::to_string(s.boundary_weight) + " must be finite and > 0");
}

// Placement::input_vertex: the mesh in `om` (faces OpenMesh refuses counted in result as
// rejected), with DecimationSettings' locks.
void import_and_lock(const Mesh& mesh, const DecimationSettings& settings, OmMesh& om,
                     DecimationResult& result) {
  // Status flags requested here, not by the decimater: DecimaterT releases the ones it requested
  // when destroyed, and the deleted flags are read after it is gone.
  om.request_vertex_status();
  om.request_edge_status();
  om.request_halfedge_status();
  om.request_face_status();
  // ModNormalFlippingT compares against stored face normals; DecimaterT keeps them updated.
  om.request_face_normals();

  const size_t nv = mesh.vertex_count();
  om.reserve(nv, 3 * mesh.face_count(), mesh.face_count());
  for (size_t v = 0; v < nv; ++v) {
    const float* p = &mesh.positions[3 * v];
    om.add_vertex(OmMesh::Point(p[0], p[1], p[2]));
  }
  for (size_t f = 0; f < mesh.face_count(); ++f) {
    const uint32_t* t = &mesh.indices[3 * f];
    if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0]) {
      ++result.faces_rejected_on_import;
      continue;
    }
    // add_face refuses a face at a complex vertex/edge (message on stderr, invalid handle).
    const auto fh = om.add_face(OmMesh::VertexHandle(static_cast<int>(t[0])),
                                OmMesh::VertexHandle(static_cast<int>(t[1])),
                                OmMesh::VertexHandle(static_cast<int>(t[2])));
    if (!fh.is_valid()) ++result.faces_rejected_on_import;
  }
  om.update_face_normals();

  if (settings.lock_boundary)
    for (const auto vh : om.vertices())
      if (om.is_boundary(vh)) om.status(vh).set_locked(true);
  if (settings.lock_seams) {
    // A vertex no face could be imported for is isolated, not a boundary vertex: not locked.
    const std::vector<uint8_t> coincident = detail::coincident_vertices(mesh);
    for (const auto vh : om.vertices())
      if (coincident[size_t(vh.idx())] && om.is_boundary(vh) && !om.is_isolated(vh)) {
        om.status(vh).set_locked(true);
        ++result.seam_vertices;
      }
  }
}

// DecimaterT with the quadric priority and the vetoes the settings enable, down to
// settings.target_faces.
void run_decimater(const DecimationSettings& settings, OmMesh& om) {
  OpenMesh::Decimater::DecimaterT<OmMesh> decimater(om);
  ModBoundaryQuadricT<OmMesh>::Handle quadric;
  OpenMesh::Decimater::ModNormalFlippingT<OmMesh>::Handle normal_flipping;
  OpenMesh::Decimater::ModAspectRatioT<OmMesh>::Handle aspect_ratio;
  ModInputNormalT<OmMesh>::Handle input_normal;
  decimater.add(quadric);
  if (settings.max_normal_deviation_degrees < 180.0) {
    decimater.add(normal_flipping);
    decimater.module(normal_flipping)
        .set_max_normal_deviation(settings.max_normal_deviation_degrees);
    decimater.add(input_normal);
    decimater.module(input_normal)
        .set_max_deviation_degrees(settings.max_normal_deviation_degrees);
  }
  if (settings.max_aspect_ratio > 0.0) {
    decimater.add(aspect_ratio);
    decimater.module(aspect_ratio)
        .set_aspect_ratio(static_cast<float>(settings.max_aspect_ratio));
  }
  if (!decimater.initialize())
    throw std::logic_error("thicket::meshlod::decimate: OpenMesh decimater failed to initialize");
  decimater.decimate_to_faces(0, settings.target_faces);
}

// result.mesh and result.source_vertex from the decimated `om`.
void export_decimated(const Mesh& mesh, const OmMesh& om, DecimationResult& result) {
  const size_t nv = mesh.vertex_count();
  // Export without garbage_collection(): handles still equal input indices, which gives
  // source_vertex directly. Vertices no surviving face references are dropped.
  constexpr uint32_t unused = std::numeric_limits<uint32_t>::max();
  std::vector<uint32_t> remap(nv, unused);
  std::vector<uint32_t>& indices = result.mesh.indices;
  indices.reserve(3 * om.n_faces());
  for (const auto fh : om.faces()) {
    if (om.status(fh).deleted()) continue;
    for (const auto vh : om.fv_range(fh)) indices.push_back(static_cast<uint32_t>(vh.idx()));
  }
  for (const uint32_t v : indices) remap[v] = 0;
  for (size_t v = 0; v < nv; ++v) {
    if (remap[v] == unused) continue;
    remap[v] = static_cast<uint32_t>(result.source_vertex.size());
    result.source_vertex.push_back(static_cast<uint32_t>(v));
  }
  for (uint32_t& v : indices) v = remap[v];

  Mesh& out = result.mesh;
  out.positions.resize(3 * result.source_vertex.size());
  const detail::AttributeLayout layout(mesh);
  const std::vector<float> attributes = layout.interleave(mesh);
  for (size_t i = 0; i < result.source_vertex.size(); ++i) {
    const size_t s = result.source_vertex[i];
    const OmMesh::Point& p = om.point(OmMesh::VertexHandle(static_cast<int>(s)));
    // A halfedge collapse never moves the vertex it keeps, so this float is the input's.
    for (int c = 0; c < 3; ++c) out.positions[3 * i + c] = static_cast<float>(p[c]);
    layout.append_to(out, attributes.data() + size_t(layout.stride) * s);
  }
}

}  // namespace

namespace detail {
void validate_decimation_settings(const DecimationSettings& settings) {
  validate_settings(settings);
}
}  // namespace detail

DecimationResult decimate(const Mesh& mesh, const DecimationSettings& settings) {
  const auto start = std::chrono::steady_clock::now();
  validate_mesh(mesh, "decimate: input mesh");
  validate_settings(settings);

  DecimationResult result;
  result.faces_before = mesh.face_count();

  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };

  // Nothing to do: pass the mesh through untouched (including any non-manifold faces OpenMesh
  // would have dropped on import).
  if (settings.target_faces >= mesh.face_count()) {
    result.mesh = mesh;
    result.faces_after = mesh.face_count();
    result.source_vertex.resize(mesh.vertex_count());
    for (size_t i = 0; i < result.source_vertex.size(); ++i)
      result.source_vertex[i] = static_cast<uint32_t>(i);
    result.seconds = elapsed();
    return result;
  }

  if (settings.placement == Placement::optimal) {
    detail::decimate_optimal(mesh, settings, result);
    result.seconds = elapsed();
    return result;
  }

  OmMesh om;
  import_and_lock(mesh, settings, om, result);
  run_decimater(settings, om);
  export_decimated(mesh, om, result);
  result.faces_after = result.mesh.face_count();
  result.seconds = elapsed();
  return result;
}

}  // namespace thicket::meshlod
