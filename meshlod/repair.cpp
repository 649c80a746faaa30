// Mesh repair before decimation (repair.h), and the coincident vertices of attribute seams.
// OpenMesh decides what is non-manifold: a face its halfedge structure refuses is removed, so that
// what remains imports whole into the collapse engine.
#include "meshlod/repair.h"

#include <algorithm>
#include <array>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

#include "meshlod/attribute_transfer.h"
#include "meshlod/collapse_engine.h"
#include "meshlod/om_mesh.h"

namespace thicket::meshlod {
namespace {

using detail::OmMesh;
using detail::Vec3;
using detail::VH;

// The input faces that are neither degenerate (a repeated index) nor a duplicate of an earlier
// face, in input order. Done first, so that a duplicate is not mistaken for a third face on its
// edges.
std::vector<uint32_t> drop_degenerate_and_duplicate_faces(const Mesh& mesh, RepairReport& report) {
  const size_t nf = mesh.face_count();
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
  return kept_faces;
}

// Consistent orientation: across every edge with exactly two faces the two must run it in
// opposite directions. A breadth-first walk over such edges decides which faces to flip; a part
// that cannot be oriented (Moebius-like) keeps its conflicts, which OpenMesh then refuses.
// Returns, for each input face, 1 if it is to be flipped.
std::vector<uint8_t> orient_consistently(const Mesh& mesh, const std::vector<uint32_t>& kept_faces,
                                         RepairReport& report) {
  std::vector<uint8_t> flipped(mesh.face_count(), 0);
  // Each vertex's face slots (a flat array, not a map of edges to lists: this runs on every
  // input, before each decimation); the faces on edge a b are those of a's that contain b.
  std::vector<uint32_t> begin(mesh.vertex_count() + 1, 0), slots(3 * kept_faces.size());
  for (const uint32_t f : kept_faces)
    for (int k = 0; k < 3; ++k) ++begin[mesh.indices[3 * size_t(f) + k] + 1];
  for (size_t v = 0; v < mesh.vertex_count(); ++v) begin[v + 1] += begin[v];
  {
    std::vector<uint32_t> fill(begin.begin(), begin.end() - 1);
    for (uint32_t i = 0; i < kept_faces.size(); ++i)
      for (int k = 0; k < 3; ++k) slots[fill[mesh.indices[3 * size_t(kept_faces[i]) + k]]++] = i;
  }
  auto has = [&](uint32_t i, uint32_t v) {
    const uint32_t* t = &mesh.indices[3 * size_t(kept_faces[i])];
    return t[0] == v || t[1] == v || t[2] == v;
  };
  // The other face on edge a b of face slot i if the edge has exactly two faces, else kNoFace.
  constexpr uint32_t kNoFace = std::numeric_limits<uint32_t>::max();
  // (The shorter of the two lists is searched: a fan's apex can hold thousands of faces.)
  auto other_face = [&](uint32_t i, uint32_t a, uint32_t b) {
    if (begin[b + 1] - begin[b] < begin[a + 1] - begin[a]) std::swap(a, b);
    uint32_t other = kNoFace, count = 0;
    for (uint32_t s = begin[a]; s < begin[a + 1]; ++s) {
      const uint32_t j = slots[s];
      if (!has(j, b)) continue;
      if (++count > 2) return kNoFace;
      if (j != i) other = j;
    }
    return count == 2 ? other : kNoFace;
  };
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
        const uint32_t j = other_face(i, a, b);
        if (j == kNoFace) continue;  // boundary or non-manifold: no constraint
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
  return flipped;
}

// The corners of input face f as repaired: (t0, t2, t1) if flipped.
std::array<uint32_t, 3> repaired_corners(const Mesh& mesh, const std::vector<uint8_t>& flipped,
                                         uint32_t f) {
  const uint32_t* t = &mesh.indices[3 * size_t(f)];
  return flipped[f] ? std::array<uint32_t, 3>{t[0], t[2], t[1]}
                    : std::array<uint32_t, 3>{t[0], t[1], t[2]};
}

// Fills out.source_face with the kept faces OpenMesh accepts; what it refuses is non-manifold (a
// third face on an edge, a face whose orientation disagrees with a neighbour's, a fan that would
// make a vertex complex). Throws if too many go, or none is left.
void import_manifold_faces(const Mesh& mesh, const std::vector<uint32_t>& kept_faces,
                           const std::vector<uint8_t>& flipped, const RepairSettings& settings,
                           RepairedMesh& out) {
  RepairReport& report = out.report;
  const size_t nv = mesh.vertex_count(), nf = mesh.face_count();
  OmMesh om;
  om.reserve(nv, 3 * kept_faces.size(), kept_faces.size());
  for (size_t v = 0; v < nv; ++v) om.add_vertex(Vec3(0.0));
  for (const uint32_t f : kept_faces) {
    const std::array<uint32_t, 3> t = repaired_corners(mesh, flipped, f);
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
}

// out.mesh: the vertices the accepted faces use (the others counted as isolated) with their
// attributes, and the accepted faces renumbered, all in input order.
void compact(const Mesh& mesh, const std::vector<uint8_t>& flipped, RepairedMesh& out) {
  RepairReport& report = out.report;
  const size_t nv = mesh.vertex_count();
  constexpr uint32_t unused = std::numeric_limits<uint32_t>::max();
  std::vector<uint32_t> remap(nv, unused);
  for (const uint32_t f : out.source_face)
    for (const uint32_t v : repaired_corners(mesh, flipped, f)) remap[v] = 0;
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
    for (const uint32_t v : repaired_corners(mesh, flipped, f)) m.indices.push_back(remap[v]);
}

// Faces with distinct indices but collinear or coincident positions (kept: decimation collapses
// them first, they cost nothing).
size_t count_zero_area_faces(const Mesh& m) {
  size_t count = 0;
  for (size_t f = 0; f < m.face_count(); ++f) {
    const float* a = &m.positions[3 * m.indices[3 * f]];
    const float* b = &m.positions[3 * m.indices[3 * f + 1]];
    const float* c = &m.positions[3 * m.indices[3 * f + 2]];
    const double u[3] = {double(b[0]) - a[0], double(b[1]) - a[1], double(b[2]) - a[2]};
    const double w[3] = {double(c[0]) - a[0], double(c[1]) - a[1], double(c[2]) - a[2]};
    const double n[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2],
                         u[0] * w[1] - u[1] * w[0]};
    if (n[0] == 0 && n[1] == 0 && n[2] == 0) ++count;
  }
  return count;
}

}  // namespace

RepairedMesh repair_mesh(const Mesh& mesh, const RepairSettings& settings) {
  validate_mesh(mesh, "repair_mesh: input mesh");
  if (!(settings.max_nonmanifold_fraction >= 0.0 && settings.max_nonmanifold_fraction <= 1.0))
    throw std::invalid_argument("thicket::meshlod::repair_mesh: max_nonmanifold_fraction = " +
                                std::to_string(settings.max_nonmanifold_fraction) +
                                " is outside [0, 1]");
  RepairedMesh out;
  const std::vector<uint32_t> kept_faces = drop_degenerate_and_duplicate_faces(mesh, out.report);
  const std::vector<uint8_t> flipped = orient_consistently(mesh, kept_faces, out.report);
  import_manifold_faces(mesh, kept_faces, flipped, settings, out);
  compact(mesh, flipped, out);
  out.report.zero_area_faces = count_zero_area_faces(out.mesh);
  return out;
}

namespace detail {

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
  std::vector<uint8_t> out(n, 0);
  // Without attributes two vertices at one place differ in nothing but their index: an unwelded
  // crack (CGAL's elephant-with-holes.off, mask_cone.off), not a seam. Locking them froze those
  // boundaries and stopped decimation far above the target (758 faces for 89 asked).
  if (mesh.vertex_colors.empty() && mesh.vertex_normals.empty() && mesh.texcoords.empty())
    return out;
  std::unordered_map<std::array<float, 3>, uint32_t, Hash> first;  // position -> first vertex
  first.reserve(n);
  for (size_t v = 0; v < n; ++v) {
    // + 0.0f turns -0 into +0, so that the two zeros (equal as numbers) hash alike.
    const std::array<float, 3> p = {mesh.positions[3 * v] + 0.0f, mesh.positions[3 * v + 1] + 0.0f,
                                    mesh.positions[3 * v + 2] + 0.0f};
    const auto [it, inserted] = first.emplace(p, uint32_t(v));
    if (!inserted) out[v] = out[it->second] = 1;
  }
  return out;
}

}  // namespace detail
}  // namespace thicket::meshlod
