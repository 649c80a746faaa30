// Crease-split, area- and angle-weighted vertex normals (vertex_normals.h).
//
// Why not OpenMesh's or CGAL's: OpenMesh's crease-aware normals (PolyMeshT::update_halfedge_normals
// with a feature angle) sum unit face normals unweighted, so a vertex's normal leans towards
// whichever side happens to be cut into more triangles, and OpenMesh drops the faces around
// non-manifold vertices on import; CGAL's Polygon_mesh_processing::compute_vertex_normals has no
// crease angle at all. What is needed here (fans split at creases, weighted, on any soup) is short
// enough to write once on the soup's own indices.
#include "hybrid/assets/vertex_normals.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <stdexcept>
#include <utility>
#include <vector>

namespace thicket::hybrid {
namespace {

using D3 = std::array<double, 3>;

D3 sub(const float* a, const float* b) {
  return {double(a[0]) - b[0], double(a[1]) - b[1], double(a[2]) - b[2]};
}
D3 cross(const D3& a, const D3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double dot(const D3& a, const D3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

const float* position(const TriangleSoup& soup, size_t corner) {
  return &soup.positions[3 * size_t{soup.indices[corner]}];
}

// Unit normal and area of every face (zero for a zero-area face).
void face_frames(const TriangleSoup& soup, std::vector<D3>& normal, std::vector<double>& area) {
  const size_t faces = soup.face_count();
  normal.resize(faces);
  area.resize(faces);
  for (size_t f = 0; f < faces; ++f) {
    const float* p0 = position(soup, 3 * f);
    const D3 c = cross(sub(position(soup, 3 * f + 1), p0), sub(position(soup, 3 * f + 2), p0));
    const double len = std::sqrt(dot(c, c));
    area[f] = 0.5 * len;
    normal[f] = len > 0 ? D3{c[0] / len, c[1] / len, c[2] / len} : D3{0, 0, 0};
  }
}

// The face's angle (radians) at its corner k.
double corner_angle(const TriangleSoup& soup, size_t f, int k) {
  const float* a = position(soup, 3 * f + k);
  const D3 u = sub(position(soup, 3 * f + (k + 1) % 3), a);
  const D3 v = sub(position(soup, 3 * f + (k + 2) % 3), a);
  const D3 c = cross(u, v);
  return std::atan2(std::sqrt(dot(c, c)), dot(u, v));
}

// The corners around each vertex, in increasing corner order: corners[start[v]..start[v + 1]).
void vertex_corners(const TriangleSoup& soup, std::vector<uint32_t>& start,
                    std::vector<uint32_t>& corners) {
  start.assign(soup.vertex_count() + 1, 0);
  for (uint32_t v : soup.indices) ++start[v + 1];
  std::partial_sum(start.begin(), start.end(), start.begin());
  corners.resize(soup.indices.size());
  std::vector<uint32_t> next(start.begin(), start.end() - 1);
  for (size_t c = 0; c < soup.indices.size(); ++c) {
    corners[next[soup.indices[c]]++] = static_cast<uint32_t>(c);
  }
}

uint32_t find(std::vector<uint32_t>& parent, uint32_t i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

// Fans of one vertex's corners `fan` (local indices into `around`): two faces are in one fan when
// they share an edge at the vertex that only they hold (manifold) and is no crease.
void join_fans(const TriangleSoup& soup, const uint32_t* around, size_t count,
               const std::vector<D3>& normal, double cos_crease, std::vector<uint32_t>& fan) {
  fan.resize(count);
  std::iota(fan.begin(), fan.end(), 0u);
  std::vector<std::pair<uint32_t, uint32_t>> edges;  // (the edge's other vertex, local corner)
  edges.reserve(2 * count);
  for (uint32_t j = 0; j < count; ++j) {
    const size_t f = around[j] / 3, k = around[j] % 3;
    edges.emplace_back(soup.indices[3 * f + (k + 1) % 3], j);
    edges.emplace_back(soup.indices[3 * f + (k + 2) % 3], j);
  }
  std::sort(edges.begin(), edges.end());
  for (size_t e = 0; e + 1 < edges.size(); ++e) {
    const bool pair = edges[e].first == edges[e + 1].first &&
                      (e + 2 == edges.size() || edges[e + 2].first != edges[e].first) &&
                      (e == 0 || edges[e - 1].first != edges[e].first);
    if (!pair) continue;
    const uint32_t a = edges[e].second, b = edges[e + 1].second;
    if (dot(normal[around[a] / 3], normal[around[b] / 3]) >= cos_crease) {
      fan[find(fan, a)] = find(fan, b);
    }
  }
}

}  // namespace

void compute_vertex_normals(TriangleSoup& soup, double crease_angle_degrees) {
  if (!(crease_angle_degrees >= 0.0 && crease_angle_degrees <= 180.0)) {
    throw std::invalid_argument("crease_angle must be in [0, 180] degrees");
  }
  const double cos_crease = std::cos(crease_angle_degrees * 3.14159265358979323846 / 180.0);
  std::vector<D3> normal;
  std::vector<double> area;
  face_frames(soup, normal, area);
  std::vector<uint32_t> start, corners, fan, fan_normal;
  vertex_corners(soup, start, corners);
  soup.normals.clear();
  soup.normal_indices.assign(soup.indices.size(), 0);
  std::vector<D3> sums;
  for (size_t v = 0; v + 1 < start.size(); ++v) {
    const uint32_t* around = &corners[start[v]];
    const size_t count = start[v + 1] - start[v];
    join_fans(soup, around, count, normal, cos_crease, fan);
    // One normal per fan, numbered in the order of the fans' first corners; sums in corner order.
    fan_normal.assign(count, UINT32_MAX);
    sums.clear();
    for (uint32_t j = 0; j < count; ++j) {
      const uint32_t root = find(fan, j);
      if (fan_normal[root] == UINT32_MAX) {
        fan_normal[root] = static_cast<uint32_t>(sums.size());
        sums.push_back({0, 0, 0});
      }
      const size_t f = around[j] / 3;
      const double weight = area[f] * corner_angle(soup, f, static_cast<int>(around[j] % 3));
      D3& s = sums[fan_normal[root]];
      for (int a = 0; a < 3; ++a) s[a] += weight * normal[f][a];
      soup.normal_indices[around[j]] =
          static_cast<uint32_t>(soup.normals.size() / 3 + fan_normal[root]);
    }
    for (const D3& s : sums) {
      const double len = std::sqrt(dot(s, s));
      for (int a = 0; a < 3; ++a) soup.normals.push_back(len > 0 ? float(s[a] / len) : 0.f);
    }
  }
}

void recompute_vertex_normals(meshlod::Mesh& mesh) {
  if (mesh.vertex_normals.size() != mesh.positions.size()) {
    throw std::invalid_argument("recompute_vertex_normals: the mesh needs 3 normals per vertex");
  }
  std::vector<D3> sums(mesh.vertex_count(), D3{0, 0, 0});
  for (size_t f = 0; f < mesh.face_count(); ++f) {
    const uint32_t* t = &mesh.indices[3 * f];
    const float* p[3] = {&mesh.positions[3 * size_t{t[0]}], &mesh.positions[3 * size_t{t[1]}],
                         &mesh.positions[3 * size_t{t[2]}]};
    const D3 c = cross(sub(p[1], p[0]), sub(p[2], p[0]));  // |c| = 2 * area
    for (int k = 0; k < 3; ++k) {
      const D3 u = sub(p[(k + 1) % 3], p[k]), v = sub(p[(k + 2) % 3], p[k]);
      const D3 uv = cross(u, v);
      const double angle = std::atan2(std::sqrt(dot(uv, uv)), dot(u, v));
      // c * angle / 2: the unit normal times area times angle, as compute_vertex_normals.
      for (int a = 0; a < 3; ++a) sums[t[k]][a] += 0.5 * angle * c[a];
    }
  }
  for (size_t v = 0; v < sums.size(); ++v) {
    const double len = std::sqrt(dot(sums[v], sums[v]));
    if (!(len > 0)) continue;
    for (int a = 0; a < 3; ++a)
      mesh.vertex_normals[3 * v + a] = static_cast<float>(sums[v][a] / len);
  }
}

}  // namespace thicket::hybrid
