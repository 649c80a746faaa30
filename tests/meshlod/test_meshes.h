// Procedural meshes for the meshlod tests: generated in the test, no files.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "meshlod/mesh.h"

namespace thicket::meshlod::test_meshes {

constexpr double kPi = 3.14159265358979323846;

// UV sphere of `radius` centred at the origin: `rings` latitude bands, `segments` longitude
// steps, one vertex at each pole. Closed manifold, outward (counter-clockwise) winding.
// Faces: 2 * segments * (rings - 1). Vertices: segments * (rings - 1) + 2.
// With segments a multiple of 4 the bounding box is exactly [-r, r]^3 (diagonal 2*sqrt(3)*r).
inline Mesh uv_sphere(double radius, int rings, int segments) {
  Mesh m;
  auto add = [&](double x, double y, double z) {
    m.positions.push_back(static_cast<float>(radius * x));
    m.positions.push_back(static_cast<float>(radius * y));
    m.positions.push_back(static_cast<float>(radius * z));
  };
  add(0, 0, 1);  // north pole, vertex 0
  for (int i = 1; i < rings; ++i) {
    const double theta = kPi * i / rings;
    for (int j = 0; j < segments; ++j) {
      const double phi = 2 * kPi * j / segments;
      add(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
    }
  }
  add(0, 0, -1);  // south pole
  const uint32_t south = static_cast<uint32_t>(m.vertex_count() - 1);
  auto ring = [&](int i, int j) {  // vertex j of latitude ring i (1..rings-1)
    return static_cast<uint32_t>(1 + (i - 1) * segments + (j % segments));
  };
  auto tri = [&](uint32_t a, uint32_t b, uint32_t c) {
    m.indices.insert(m.indices.end(), {a, b, c});
  };
  for (int j = 0; j < segments; ++j) {
    tri(0, ring(1, j), ring(1, j + 1));
    for (int i = 1; i + 1 < rings; ++i) {
      tri(ring(i, j), ring(i + 1, j), ring(i + 1, j + 1));
      tri(ring(i, j), ring(i + 1, j + 1), ring(i, j + 1));
    }
    tri(south, ring(rings - 1, j + 1), ring(rings - 1, j));
  }
  return m;
}

// Height of the bumpy terrain at (x, y) in [0, 1]^2: two octaves of ridges and a bump,
// amplitude ~0.03. The steepest input face tilts 39.5 degrees from up (measured by the tests):
// steep enough that unconstrained collapses fold faces over, gentle enough that a 45-degree
// normal constraint provably cannot (39.5 + 45 < 90).
inline double terrain_height(double x, double y) {
  return 0.02 * std::sin(6 * kPi * x) * std::cos(4 * kPi * y) +
         0.008 * std::sin(17 * kPi * (x + 0.3 * y)) +
         0.012 * std::exp(-60 * ((x - 0.3) * (x - 0.3) + (y - 0.6) * (y - 0.6)));
}

// A sheet that passes through itself: the prolate cycloid x = t - 2 sin t, z = 2 cos t for t in
// [-pi, pi] (a loop around t = 0 whose ends cross at t = +-1.895, where x = 0 and z = -0.64),
// `along` segments in t, extruded over y in [0, 2] with `across` segments. Open, one component;
// the faces at t = +-1.895 cross along the line x = 0, z = -0.64: a self-intersection of the
// input, close in connectivity once the loop is decimated. Faces: 2 * along * across.
inline Mesh looped_sheet(int along, int across) {
  Mesh m;
  for (int j = 0; j <= across; ++j)
    for (int i = 0; i <= along; ++i) {
      const double t = -kPi + 2 * kPi * i / along, y = 2.0 * j / across;
      m.positions.insert(m.positions.end(), {static_cast<float>(t - 2 * std::sin(t)),
                                             static_cast<float>(y),
                                             static_cast<float>(2 * std::cos(t))});
    }
  auto v = [&](int i, int j) { return static_cast<uint32_t>(j * (along + 1) + i); };
  for (int j = 0; j < across; ++j)
    for (int i = 0; i < along; ++i) {
      m.indices.insert(m.indices.end(), {v(i, j), v(i + 1, j), v(i + 1, j + 1)});
      m.indices.insert(m.indices.end(), {v(i, j), v(i + 1, j + 1), v(i, j + 1)});
    }
  return m;
}

// A closed surface of revolution about z that passes through itself in one place: the profile
// (r, z) runs from the north pole (0, 1.3) down a half-circle of radius ~1 sampled in `rings`
// steps, except that around the equator four consecutive profile points A = (1, 0.3),
// B = (1, 0.1), C = (1.1, 0.2), D = (0.9, 0.2) make the band A-B (a cylinder) and the band C-D
// (a flat annulus) cross along the circle r = 1, z = 0.2. The crossing faces are two rings
// apart, as in a scanned mesh's small folds. `segments` steps around z. Faces:
// 2 * segments * (profile points - 1), profile points = rings + 4.
inline Mesh knotted_spindle(int rings, int segments) {
  std::vector<std::pair<double, double>> profile;  // (r, z), north to south, poles excluded
  for (int i = 1; i <= rings / 2; ++i) {
    const double a = 0.5 * kPi * i / (rings / 2 + 1);  // from the pole towards A
    profile.push_back({std::sin(a), 0.3 + std::cos(a)});
  }
  for (const auto& p : {std::pair{1.0, 0.3}, std::pair{1.0, 0.1}, std::pair{1.1, 0.2},
                        std::pair{0.9, 0.2}, std::pair{1.0, 0.0}})
    profile.push_back(p);
  for (int i = 1; i <= rings / 2; ++i) {
    const double a = 0.5 * kPi * i / (rings / 2 + 1);
    profile.push_back({std::cos(a), -std::sin(a)});
  }
  Mesh m;
  m.positions.reserve(3 * (profile.size() * size_t(segments) + 2));
  for (const float c : {0.f, 0.f, 1.3f}) m.positions.push_back(c);
  for (const auto& [r, z] : profile)
    for (int j = 0; j < segments; ++j) {
      const double phi = 2 * kPi * j / segments;
      m.positions.insert(m.positions.end(), {static_cast<float>(r * std::cos(phi)),
                                             static_cast<float>(r * std::sin(phi)),
                                             static_cast<float>(z)});
    }
  for (const float c : {0.f, 0.f, -1.f}) m.positions.push_back(c);
  const uint32_t south = static_cast<uint32_t>(m.vertex_count() - 1);
  const int n = static_cast<int>(profile.size());
  auto ring = [&](int i, int j) { return static_cast<uint32_t>(1 + i * segments + j % segments); };
  for (int j = 0; j < segments; ++j) {
    m.indices.insert(m.indices.end(), {0, ring(0, j), ring(0, j + 1)});
    for (int i = 0; i + 1 < n; ++i) {
      m.indices.insert(m.indices.end(), {ring(i, j), ring(i + 1, j), ring(i + 1, j + 1)});
      m.indices.insert(m.indices.end(), {ring(i, j), ring(i + 1, j + 1), ring(i, j + 1)});
    }
    m.indices.insert(m.indices.end(), {south, ring(n - 1, j + 1), ring(n - 1, j)});
  }
  return m;
}

// uv_sphere with its northern and southern halves unwelded: the equator's vertices are two
// copies at the same positions, one per half, so the mesh is two open hemispheres meeting in a
// crack (as exported by tools that split a model into parts). Positions only. `rings` must be
// even.
inline Mesh unwelded_sphere(double radius, int rings, int segments) {
  Mesh m = uv_sphere(radius, rings, segments);
  const uint32_t equator = static_cast<uint32_t>(1 + (rings / 2 - 1) * segments);  // its ring
  const uint32_t copy = static_cast<uint32_t>(m.vertex_count());
  for (int j = 0; j < segments; ++j)
    for (int c = 0; c < 3; ++c) m.positions.push_back(m.positions[3 * (equator + j) + c]);
  // A face with a corner south of the equator belongs to the southern half: its equator corners
  // become the copies.
  for (size_t f = 0; f < m.face_count(); ++f) {
    uint32_t* t = &m.indices[3 * f];
    const bool south = t[0] > equator + segments - 1 || t[1] > equator + segments - 1 ||
                       t[2] > equator + segments - 1;
    if (!south) continue;
    for (int k = 0; k < 3; ++k)
      if (t[k] >= equator && t[k] < equator + uint32_t(segments)) t[k] = copy + (t[k] - equator);
  }
  return m;
}

// n x n grid heightfield over [0, 1]^2, z = terrain_height: open mesh with a square boundary.
// Every face's normal points up (+z). Faces: 2 (n - 1)^2.
inline Mesh terrain(int n) {
  Mesh m;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double x = double(j) / (n - 1), y = double(i) / (n - 1);
      m.positions.insert(m.positions.end(), {static_cast<float>(x), static_cast<float>(y),
                                             static_cast<float>(terrain_height(x, y))});
    }
  auto v = [&](int i, int j) { return static_cast<uint32_t>(i * n + j); };
  for (int i = 0; i + 1 < n; ++i)
    for (int j = 0; j + 1 < n; ++j) {
      m.indices.insert(m.indices.end(), {v(i, j), v(i, j + 1), v(i + 1, j + 1)});
      m.indices.insert(m.indices.end(), {v(i, j), v(i + 1, j + 1), v(i + 1, j)});
    }
  return m;
}

// z component of the (unnormalised) normal of triangle t: > 0 means it faces up.
inline double face_normal_z(const Mesh& m, size_t t) {
  const float* a = &m.positions[3 * m.indices[3 * t]];
  const float* b = &m.positions[3 * m.indices[3 * t + 1]];
  const float* c = &m.positions[3 * m.indices[3 * t + 2]];
  const double ux = b[0] - a[0], uy = b[1] - a[1], vx = c[0] - a[0], vy = c[1] - a[1];
  return ux * vy - uy * vx;
}

// Colour as a function of position (linear RGB in [0, 1] for points in [-1, 1]^3); evaluated the
// same way by the test on input and output, so an exact comparison is fair.
inline void color_of(const float* p, float* rgb) {
  for (int c = 0; c < 3; ++c) rgb[c] = 0.5f + 0.5f * p[c];
}

inline void paint_by_position(Mesh& m) {
  m.vertex_colors.resize(m.positions.size());
  for (size_t v = 0; v < m.vertex_count(); ++v)
    color_of(&m.positions[3 * v], &m.vertex_colors[3 * v]);
}

// Normals of a sphere centred at the origin: each vertex's position, normalised.
inline void add_sphere_normals(Mesh& m) {
  m.vertex_normals.resize(m.positions.size());
  for (size_t v = 0; v < m.vertex_count(); ++v) {
    const float* p = &m.positions[3 * v];
    const double r = std::sqrt(double(p[0]) * p[0] + double(p[1]) * p[1] + double(p[2]) * p[2]);
    for (int c = 0; c < 3; ++c) m.vertex_normals[3 * v + c] = static_cast<float>(p[c] / r);
  }
}

// The point of the unit sphere that the latitude-longitude map of uv_sphere_with_seam sends
// (u, v) to: longitude phi = 2 pi u, polar angle theta = pi (1 - v).
inline void sphere_point_of_uv(double u, double v, double out[3]) {
  const double theta = kPi * (1 - v), phi = 2 * kPi * u;
  out[0] = std::sin(theta) * std::cos(phi);
  out[1] = std::sin(theta) * std::sin(phi);
  out[2] = std::cos(theta);
}

// uv_sphere's geometry with latitude-longitude texture coordinates laid out as an exporter
// writes them: u = phi / 2 pi, v = 1 - theta / pi. Where one surface point has several uvs it is
// several vertices at the same position: the seam meridian phi = 0 (u = 0 on one side, u = 1 on
// the other) and each pole (one copy per segment, u at the segment's middle). The mesh is a
// topological disc whose boundary is the seam. Vertices: (segments + 1) (rings - 1) + 2 segments;
// faces as uv_sphere's. Counter-clockwise seen from outside, and in uv space too.
inline Mesh uv_sphere_with_seam(double radius, int rings, int segments) {
  Mesh m;
  auto add = [&](const float p[3], double u, double v) {
    m.positions.insert(m.positions.end(), p, p + 3);
    m.texcoords.push_back(static_cast<float>(u));
    m.texcoords.push_back(static_cast<float>(v));
  };
  const float north[3] = {0, 0, static_cast<float>(radius)};
  const float south[3] = {0, 0, static_cast<float>(-radius)};
  for (int j = 0; j < segments; ++j) add(north, (j + 0.5) / segments, 1.0);  // 0 .. segments-1
  auto ring = [&](int i, int j) {  // ring i (1..rings-1), column j (0..segments)
    return static_cast<uint32_t>(segments + (i - 1) * (segments + 1) + j);
  };
  for (int i = 1; i < rings; ++i) {
    const double theta = kPi * i / rings;
    float first[3] = {0, 0, 0};
    for (int j = 0; j <= segments; ++j) {
      const double phi = 2 * kPi * j / segments;
      float p[3] = {static_cast<float>(radius * std::sin(theta) * std::cos(phi)),
                    static_cast<float>(radius * std::sin(theta) * std::sin(phi)),
                    static_cast<float>(radius * std::cos(theta))};
      if (j == 0) std::copy(p, p + 3, first);
      if (j == segments) std::copy(first, first + 3, p);  // the same position, bit for bit
      add(p, double(j) / segments, 1.0 - double(i) / rings);
    }
  }
  const uint32_t south_base = static_cast<uint32_t>(m.vertex_count());
  for (int j = 0; j < segments; ++j) add(south, (j + 0.5) / segments, 0.0);
  auto tri = [&](uint32_t a, uint32_t b, uint32_t c) {
    m.indices.insert(m.indices.end(), {a, b, c});
  };
  for (int j = 0; j < segments; ++j) {
    tri(static_cast<uint32_t>(j), ring(1, j), ring(1, j + 1));
    for (int i = 1; i + 1 < rings; ++i) {
      tri(ring(i, j), ring(i + 1, j), ring(i + 1, j + 1));
      tri(ring(i, j), ring(i + 1, j + 1), ring(i, j + 1));
    }
    tri(south_base + static_cast<uint32_t>(j), ring(rings - 1, j + 1), ring(rings - 1, j));
  }
  return m;
}

}  // namespace thicket::meshlod::test_meshes
