// Normals and texture coordinates through validation, repair, decimation (both placements), the
// progressive mesh and its cache, and simplify: values that are a known function of position on
// the input must still be that function of position on every output vertex, within a tolerance
// tied to the geometric error; UV seams stay closed and nothing is smeared across them.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "meshlod/decimate.h"
#include "meshlod/error.h"
#include "meshlod/progressive_mesh.h"
#include "meshlod/repair.h"
#include "meshlod/simplify.h"
#include "test_meshes.h"

namespace thicket::meshlod {
namespace {

using test_meshes::kPi;

double length3(const float* v) {
  return std::sqrt(double(v[0]) * v[0] + double(v[1]) * v[1] + double(v[2]) * v[2]);
}

// Degrees between a and b (any lengths).
double angle_degrees(const float* a, const double* b) {
  const double la = length3(a), lb = std::sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]);
  const double c = (a[0] * b[0] + a[1] * b[1] + a[2] * b[2]) / (la * lb);
  return std::acos(std::clamp(c, -1.0, 1.0)) * 180.0 / kPi;
}

// The terrain with texture coordinates u = x, v = y: a planar projection, so a vertex's uv is
// exactly its position's (x, y) and any interpolation error shows as a difference.
Mesh uv_terrain(int n) {
  Mesh m = test_meshes::terrain(n);
  for (size_t v = 0; v < m.vertex_count(); ++v)
    m.texcoords.insert(m.texcoords.end(), {m.positions[3 * v], m.positions[3 * v + 1]});
  return m;
}

// The 60 x 120 sphere with seams, its analytic normals and latitude-longitude uvs.
Mesh seamed_sphere() {
  Mesh m = test_meshes::uv_sphere_with_seam(1.0, 60, 120);
  test_meshes::add_sphere_normals(m);
  return m;
}

// Twice the signed uv area of triangle t.
double uv_area(const Mesh& m, size_t t) {
  const float* a = &m.texcoords[2 * m.indices[3 * t]];
  const float* b = &m.texcoords[2 * m.indices[3 * t + 1]];
  const float* c = &m.texcoords[2 * m.indices[3 * t + 2]];
  return (double(b[0]) - a[0]) * (double(c[1]) - a[1]) -
         (double(c[0]) - a[0]) * (double(b[1]) - a[1]);
}

// Squared distance from p to triangle t of m, and the closest point's barycentric weights w
// (C. Ericson, "Real-Time Collision Detection", 5.1.5; brute force is fine at test sizes).
double closest_on_triangle(const float* pf, const Mesh& m, size_t t, double w[3]) {
  double a[3], b[3], c[3], p[3];
  for (int k = 0; k < 3; ++k) {
    a[k] = m.positions[3 * m.indices[3 * t] + k];
    b[k] = m.positions[3 * m.indices[3 * t + 1] + k];
    c[k] = m.positions[3 * m.indices[3 * t + 2] + k];
    p[k] = pf[k];
  }
  auto dot = [](const double* x, const double* y) {
    return x[0] * y[0] + x[1] * y[1] + x[2] * y[2];
  };
  auto sub = [](const double* x, const double* y, double* r) {
    for (int k = 0; k < 3; ++k) r[k] = x[k] - y[k];
  };
  auto set = [&](double w0, double w1, double w2) {
    w[0] = w0, w[1] = w1, w[2] = w2;
    double d = 0;
    for (int k = 0; k < 3; ++k) {
      const double q = w0 * a[k] + w1 * b[k] + w2 * c[k] - p[k];
      d += q * q;
    }
    return d;
  };
  double ab[3], ac[3], ap[3], bp[3], cp[3];
  sub(b, a, ab), sub(c, a, ac), sub(p, a, ap), sub(p, b, bp), sub(p, c, cp);
  const double d1 = dot(ab, ap), d2 = dot(ac, ap), d3 = dot(ab, bp), d4 = dot(ac, bp);
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d1 <= 0 && d2 <= 0) return set(1, 0, 0);
  if (d3 >= 0 && d4 <= d3) return set(0, 1, 0);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return set(1 - d1 / (d1 - d3), d1 / (d1 - d3), 0);
  if (d6 >= 0 && d5 <= d6) return set(0, 0, 1);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return set(1 - d2 / (d2 - d6), 0, d2 / (d2 - d6));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) {
    const double t2 = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return set(0, 1 - t2, t2);
  }
  const double v = vb / (va + vb + vc), t3 = vc / (va + vb + vc);
  return set(1 - v - t3, v, t3);
}

// What a decimated seamed sphere is checked for.
struct SphereCheck {
  double worst_uv = 0;  // largest |S(u, v) - p / |p||: where the uv sends the vertex, on the
                        // unit sphere, against where it is (robust at the poles, where u is
                        // arbitrary)
  double worst_uv_vs_input = 0;  // the same against the input's interpolated uv at the nearest
                                 // point of the input surface, mapped by S likewise
  double worst_normal = 0;       // degrees between the carried normal and the analytic p / |p|
  double worst_length = 0;       // largest | |n| - 1 |
  double widest_u = 0;   // largest u extent of one triangle (a triangle across the seam: ~1)
  size_t folded_uv = 0;  // triangles whose uv area is not positive (the input's are)
  size_t open_seam = 0;  // boundary edges with no boundary edge back between the same points
  double hausdorff = 0;  // measure_error against the input, absolute (radius 1)
};

SphereCheck check_sphere(const Mesh& in, const Mesh& out) {
  SphereCheck c;
  EXPECT_EQ(out.vertex_normals.size(), out.positions.size());
  EXPECT_EQ(out.texcoords.size(), 2 * out.vertex_count());
  if (out.texcoords.size() != 2 * out.vertex_count() ||
      out.vertex_normals.size() != out.positions.size())
    return c;
  for (size_t v = 0; v < out.vertex_count(); ++v) {
    const float* p = &out.positions[3 * v];
    const double r = length3(p);
    const double dir[3] = {p[0] / r, p[1] / r, p[2] / r};
    double s[3];
    test_meshes::sphere_point_of_uv(out.texcoords[2 * v], out.texcoords[2 * v + 1], s);
    c.worst_uv = std::max(c.worst_uv, std::sqrt((s[0] - dir[0]) * (s[0] - dir[0]) +
                                                (s[1] - dir[1]) * (s[1] - dir[1]) +
                                                (s[2] - dir[2]) * (s[2] - dir[2])));
    // The input's own (piecewise-linear) uv at the input surface point nearest to the vertex:
    // what the texture shows there on the input.
    double best = INFINITY, w[3] = {1, 0, 0}, wi[3];
    size_t face = 0;
    for (size_t t = 0; t < in.face_count(); ++t) {
      const double d = closest_on_triangle(p, in, t, wi);
      if (d < best) best = d, face = t, std::copy(wi, wi + 3, w);
    }
    double ref[2] = {0, 0};
    for (int k = 0; k < 3; ++k)
      for (int a = 0; a < 2; ++a) ref[a] += w[k] * in.texcoords[2 * in.indices[3 * face + k] + a];
    double sr[3];
    test_meshes::sphere_point_of_uv(ref[0], ref[1], sr);
    c.worst_uv_vs_input = std::max(c.worst_uv_vs_input, std::sqrt((s[0] - sr[0]) * (s[0] - sr[0]) +
                                                                  (s[1] - sr[1]) * (s[1] - sr[1]) +
                                                                  (s[2] - sr[2]) * (s[2] - sr[2])));
    const float* n = &out.vertex_normals[3 * v];
    c.worst_normal = std::max(c.worst_normal, angle_degrees(n, dir));
    c.worst_length = std::max(c.worst_length, std::fabs(length3(n) - 1.0));
  }
  std::map<std::pair<uint32_t, uint32_t>, int> edges;  // directed edges
  for (size_t t = 0; t < out.face_count(); ++t) {
    float lo = 2, hi = -2;
    for (int k = 0; k < 3; ++k) {
      const float u = out.texcoords[2 * out.indices[3 * t + k]];
      lo = std::min(lo, u), hi = std::max(hi, u);
      ++edges[{out.indices[3 * t + k], out.indices[3 * t + (k + 1) % 3]}];
    }
    c.widest_u = std::max(c.widest_u, double(hi - lo));
    c.folded_uv += !(uv_area(out, t) > 0);
  }
  // Boundary edges by their end positions: a closed seam pairs each with one running back
  // between the same two points on the other side.
  using Point = std::array<float, 3>;
  auto point = [&](uint32_t v) {
    return Point{out.positions[3 * v], out.positions[3 * v + 1], out.positions[3 * v + 2]};
  };
  std::map<std::pair<Point, Point>, int> boundary;
  for (const auto& [e, count] : edges)
    if (!edges.count({e.second, e.first})) ++boundary[{point(e.first), point(e.second)}];
  for (const auto& [e, count] : boundary) {
    const auto twin = boundary.find({e.second, e.first});
    if (twin == boundary.end() || twin->second != count) c.open_seam += size_t(count);
  }
  const MeshError e = measure_error(in, out);
  c.hausdorff = e.hausdorff * e.diagonal;
  return c;
}

void print(const char* what, size_t faces, const SphereCheck& c) {
  std::printf(
      "%s: %zu faces, hausdorff %.2e, worst uv %.2e (%.2fx hausdorff; against the input's uv "
      "%.2e, %.2fx), worst normal %.3f deg, "
      "| |n| - 1 | %.1e, widest u %.3f, folded uv %zu, open seam edges %zu\n",
      what, faces, c.hausdorff, c.worst_uv, c.worst_uv / c.hausdorff, c.worst_uv_vs_input,
      c.worst_uv_vs_input / c.hausdorff, c.worst_normal, c.worst_length, c.widest_u, c.folded_uv,
      c.open_seam);
}

// What every decimated level of the seamed sphere must satisfy. A kept vertex gets the input's
// attributes at the nearest point of the input surface (input_surface.cpp), so:
// - against the input's own uv at that point only rounding remains (measured ~2e-7 absolute);
//   1 % of the Hausdorff error is 40x above that at 50 % of the faces, and far below what
//   interpolating from the already decimated surface gave (0.7-1.9x the Hausdorff error);
// - against the analytic map, the input's own linear interpolation of the latitude-longitude
//   map is added, largest in the fans at the poles (5.4e-4 on this sphere, whatever the level):
//   measured 0.04-0.18x the Hausdorff error; 0.3x is the bound. Keeping the kept vertex's uv
//   instead (no interpolation) gives 12.5x at 10 %.
// - normals: the analytic normal is p / |p|; the carried one is the input's normal at the
//   nearest input point, within 0.04 degrees measured; 0.5 degrees is a tenth of the output's
//   own facets' deviation (~5 degrees at 10 %), where no interpolation gives 9.3 degrees.
// - nothing across the seam (a triangle spanning it has a u extent near 1; the input's widest
//   is 1/120 and the coarsest levels' ~0.3), no texture-space fold, the seam closed.
void expect_sphere_ok(const SphereCheck& c, const char* what) {
  EXPECT_LT(c.worst_uv_vs_input, 0.01 * c.hausdorff) << what;
  EXPECT_LT(c.worst_uv, 0.3 * c.hausdorff) << what;
  EXPECT_LT(c.worst_normal, 0.5) << what;
  EXPECT_LT(c.worst_length, 1e-6) << what;  // renormalised in double, rounded to float
  EXPECT_LT(c.widest_u, 0.5) << what;
  EXPECT_EQ(c.folded_uv, 0u) << what;
  EXPECT_EQ(c.open_seam, 0u) << what;
}

TEST(Attributes, ValidateMeshChecksSizesAndValues) {
  Mesh m = test_meshes::uv_sphere(1.0, 4, 4);
  test_meshes::add_sphere_normals(m);
  m.texcoords.assign(2 * m.vertex_count(), 0.5f);
  EXPECT_NO_THROW(validate_mesh(m));
  auto message = [](const Mesh& bad) -> std::string {
    try {
      validate_mesh(bad, "test");
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "(no exception)";
  };
  Mesh short_normals = m;
  short_normals.vertex_normals.pop_back();
  EXPECT_NE(message(short_normals).find("vertex_normals.size()"), std::string::npos)
      << message(short_normals);
  Mesh uv3 = m;
  uv3.texcoords.assign(3 * m.vertex_count(), 0.f);
  EXPECT_NE(message(uv3).find("texcoords.size()"), std::string::npos) << message(uv3);
  Mesh nan_normal = m;
  nan_normal.vertex_normals[4] = std::nanf("");
  EXPECT_NE(message(nan_normal).find("vertex 1 has a non-finite value in vertex_normals"),
            std::string::npos)
      << message(nan_normal);
  Mesh inf_uv = m;
  inf_uv.texcoords[5] = INFINITY;
  EXPECT_NE(message(inf_uv).find("vertex 2 has a non-finite value in texcoords"), std::string::npos)
      << message(inf_uv);
  DecimationSettings s;
  s.target_faces = 4;
  EXPECT_THROW(decimate(inf_uv, s), std::invalid_argument);
  EXPECT_THROW(build_progressive_mesh(nan_normal), std::invalid_argument);
}

TEST(Attributes, TerrainTexcoordsFollowThePlacedPositions) {
  const Mesh in = uv_terrain(101);
  for (const double fraction : {0.1, 0.01}) {
    DecimationSettings s;
    s.target_faces = static_cast<size_t>(fraction * double(in.face_count()));
    const DecimationResult r = decimate(in, s);
    ASSERT_EQ(r.mesh.texcoords.size(), 2 * r.mesh.vertex_count());
    EXPECT_TRUE(r.mesh.vertex_normals.empty());
    EXPECT_TRUE(r.mesh.vertex_colors.empty());
    EXPECT_EQ(r.seam_vertices, 0u);
    double worst = 0, moved = 0;
    size_t folded = 0;
    for (size_t v = 0; v < r.mesh.vertex_count(); ++v) {
      const float* p = &r.mesh.positions[3 * v];
      const float* uv = &r.mesh.texcoords[2 * v];
      worst = std::max(worst, std::hypot(double(uv[0]) - p[0], double(uv[1]) - p[1]));
      moved = std::max(moved, std::fabs(p[2] - test_meshes::terrain_height(p[0], p[1])));
    }
    for (size_t t = 0; t < r.mesh.face_count(); ++t) folded += !(uv_area(r.mesh, t) > 0);
    const MeshError e = measure_error(in, r.mesh);
    std::printf(
        "terrain at %4.1f %%: %zu faces, hausdorff %.2e, worst |uv - (x, y)| %.2e, "
        "worst height off the terrain %.2e, folded uv %zu\n",
        100 * fraction, r.faces_after, e.hausdorff * e.diagonal, worst, moved, folded);
    EXPECT_GT(moved, 1e-4);  // vertices left the input surface: interpolation was needed
    EXPECT_EQ(folded, 0u);
    // A kept vertex gets the input's uv at its nearest input point, which is (x, y) of that
    // point: it differs from the vertex's own (x, y) by the horizontal part of the vertex's
    // offset from the input surface. The offset is at most the Hausdorff error (every output
    // vertex is one of measure_error's samples) and leaves the surface along a normal tilted at
    // most 39.5 degrees from up (the input's steepest face), so the bound is sin(39.5 deg) =
    // 0.64 of the Hausdorff error. Measured: 0.23x at 10 %, 0.05x at 1 %; without interpolation
    // 38x at 10 %.
    EXPECT_LT(worst, 0.65 * e.hausdorff * e.diagonal);
  }
}

TEST(Attributes, SeamedSphereAtTenPercent) {
  const Mesh in = seamed_sphere();
  DecimationSettings s;
  s.target_faces = in.face_count() / 10;
  const DecimationResult r = decimate(in, s);
  EXPECT_EQ(r.seam_vertices, 2u * 59 + 2u * 120);
  const SphereCheck c = check_sphere(in, r.mesh);
  print("seamed sphere 10 %", r.faces_after, c);
  EXPECT_LE(r.faces_after, s.target_faces);
  expect_sphere_ok(c, "10 %");
  // What the locked seams cost: the same sphere without seams (one vertex per position, no
  // attributes) decimated to the same count.
  const Mesh closed = test_meshes::uv_sphere(1.0, 60, 120);
  const MeshError plain = measure_error(closed, decimate(closed, s).mesh);
  std::printf("the sphere without seams at 10 %%: hausdorff %.2e\n",
              plain.hausdorff * plain.diagonal);

  // Unlocked, each side of the seam is decimated apart: it opens.
  s.lock_seams = false;
  const DecimationResult open = decimate(in, s);
  EXPECT_EQ(open.seam_vertices, 0u);
  const SphereCheck o = check_sphere(in, open.mesh);
  print("seamed sphere 10 %, lock_seams = false", open.faces_after, o);
  EXPECT_GT(o.open_seam, 0u);
  EXPECT_LT(o.widest_u, 0.5);  // still nothing across the seam
  EXPECT_LT(o.worst_uv_vs_input, 0.01 * o.hausdorff);
}

// A triangle as its corners' positions, normals and uvs, rotated so the smallest corner comes
// first: meshes equal up to vertex and face order have equal sorted lists.
using Corner = std::array<float, 8>;
std::vector<std::array<Corner, 3>> corners(const Mesh& m) {
  std::vector<std::array<Corner, 3>> out;
  for (size_t f = 0; f < m.face_count(); ++f) {
    std::array<Corner, 3> t;
    for (int k = 0; k < 3; ++k) {
      const uint32_t v = m.indices[3 * f + k];
      for (int c = 0; c < 3; ++c) {
        t[k][c] = m.positions[3 * v + c];
        t[k][3 + c] = m.vertex_normals.empty() ? 0.f : m.vertex_normals[3 * v + c];
      }
      for (int c = 0; c < 2; ++c) t[k][6 + c] = m.texcoords.empty() ? 0.f : m.texcoords[2 * v + c];
    }
    std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
    out.push_back(t);
  }
  std::sort(out.begin(), out.end());
  return out;
}

const ProgressiveMesh& seamed_pm() {
  static const ProgressiveMesh pm = [] {
    ProgressiveSettings s;
    s.measure_errors = false;
    return build_progressive_mesh(seamed_sphere(), s);
  }();
  return pm;
}

TEST(Attributes, ProgressiveLevelsCarryThem) {
  const Mesh in = seamed_sphere();
  const ProgressiveMesh& pm = seamed_pm();
  ASSERT_EQ(pm.normals.size(), pm.positions.size());
  ASSERT_EQ(pm.texcoords.size(), 2 * pm.vertex_count(pm.split_count()));
  EXPECT_TRUE(pm.colors.empty());
  EXPECT_EQ(pm.split_normal.size(), 3 * pm.split_count());
  EXPECT_EQ(pm.split_texcoord.size(), 2 * pm.split_count());
  EXPECT_TRUE(corners(extract_level(pm, pm.split_count())) == corners(in));
  for (const double fraction : {0.5, 0.2, 0.1}) {
    const size_t target = static_cast<size_t>(fraction * double(in.face_count()));
    const Mesh level = extract_for_faces(pm, target);
    const SphereCheck c = check_sphere(in, level);
    char what[64];
    std::snprintf(what, sizeof what, "seamed sphere level at %4.1f %%", 100 * fraction);
    print(what, level.face_count(), c);
    expect_sphere_ok(c, what);
    // The same collapses as decimate(): bit-identical attributes too.
    DecimationSettings s;
    s.target_faces = target;
    const DecimationResult direct = decimate(in, s);
    ASSERT_EQ(direct.faces_after, level.face_count());
    EXPECT_TRUE(corners(direct.mesh) == corners(level)) << fraction;
  }
  // The locked seams (358 vertices, 240 of them pole copies with a face each) are a floor: the
  // base level keeps them, closed, and everything else as coarse as the constraints allow.
  const Mesh base = extract_level(pm, 0);
  const SphereCheck b = check_sphere(in, base);
  print("seamed sphere base level", base.face_count(), b);
  EXPECT_GT(base.face_count(), 240u);
  EXPECT_EQ(b.open_seam, 0u);
  EXPECT_EQ(b.folded_uv, 0u);
  EXPECT_LT(b.worst_uv_vs_input, 0.01 * b.hausdorff);
}

std::string temp_path(const std::string& name) {
  return ::testing::TempDir() + "thicket_meshlod_attributes_" + name;
}

TEST(Attributes, CacheRoundTripKeepsThem) {
  const std::string path = temp_path("roundtrip.thkpm");
  save_progressive_mesh(seamed_pm(), path);
  const ProgressiveMesh loaded = load_progressive_mesh(path);
  std::remove(path.c_str());
  EXPECT_EQ(loaded.normals, seamed_pm().normals);
  EXPECT_EQ(loaded.texcoords, seamed_pm().texcoords);
  EXPECT_EQ(loaded.split_normal, seamed_pm().split_normal);
  EXPECT_EQ(loaded.split_texcoord, seamed_pm().split_texcoord);
  EXPECT_TRUE(loaded.colors.empty());
  const size_t level = level_for_faces(loaded, 2000);
  const Mesh a = extract_level(loaded, level), b = extract_level(seamed_pm(), level);
  EXPECT_EQ(a.vertex_normals, b.vertex_normals);
  EXPECT_EQ(a.texcoords, b.texcoords);
}

// A cache of format version 2 (before normals and texcoords), written field by field as that
// version did, is refused as stale and rebuilt; the rebuilt file then loads.
TEST(Attributes, VersionTwoCacheIsRebuilt) {
  const Mesh in = seamed_sphere();
  ProgressiveSettings s;
  s.measure_errors = false;
  const ProgressiveMesh& pm = seamed_pm();
  std::vector<char> payload;
  auto value = [&](const auto& v) {
    const char* p = reinterpret_cast<const char*>(&v);
    payload.insert(payload.end(), p, p + sizeof v);
  };
  auto array = [&](const auto& v) {
    value(uint64_t(v.size()));
    const char* p = reinterpret_cast<const char*>(v.data());
    payload.insert(payload.end(), p, p + v.size() * sizeof v[0]);
  };
  value(uint64_t(pm.base_vertex_count));
  value(uint64_t(pm.base_face_count));
  value(pm.diagonal);
  value(progressive_fingerprint(in, s));  // even a matching fingerprint must not be trusted
  for (int i = 0; i < 7; ++i) value(uint64_t(0));  // the repair report
  array(pm.positions);
  array(pm.colors);
  array(pm.indices);
  array(pm.split_vertex);
  array(pm.split_position);
  array(pm.split_color);
  array(pm.face_end);
  array(pm.change_begin);
  array(pm.changed_corners);
  array(pm.level_error);
  uint64_t checksum = 1469598103934665603ull;
  for (const char c : payload)
    checksum = (checksum ^ static_cast<unsigned char>(c)) * 1099511628211ull;
  const std::string path = temp_path("v2.thkpm");
  {
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    f.write("THKPM\r\n\x1a", 8);
    const uint32_t version = 2, order = 0x01020304u;
    const uint64_t size = payload.size();
    f.write(reinterpret_cast<const char*>(&version), 4);
    f.write(reinterpret_cast<const char*>(&order), 4);
    f.write(reinterpret_cast<const char*>(&size), 8);
    f.write(reinterpret_cast<const char*>(&checksum), 8);
    f.write(payload.data(), std::streamsize(payload.size()));
  }
  std::string message;
  try {
    load_progressive_mesh(path);
  } catch (const std::runtime_error& e) {
    message = e.what();
  }
  EXPECT_NE(message.find("format version 2, this build reads 3"), std::string::npos) << message;
  bool loaded = true;
  const ProgressiveMesh rebuilt = load_or_build_progressive_mesh(in, s, path, &loaded);
  EXPECT_FALSE(loaded);
  EXPECT_EQ(rebuilt.texcoords, pm.texcoords);
  load_or_build_progressive_mesh(in, s, path, &loaded);
  EXPECT_TRUE(loaded);  // the stale file was replaced by a current one
  std::remove(path.c_str());
}

TEST(Attributes, InputVertexPlacementCopiesThemExactly) {
  const Mesh in = seamed_sphere();
  DecimationSettings s;
  s.placement = Placement::input_vertex;
  s.target_faces = in.face_count() / 10;
  const DecimationResult r = decimate(in, s);
  EXPECT_EQ(r.seam_vertices, 2u * 59 + 2u * 120);
  ASSERT_EQ(r.mesh.vertex_normals.size(), r.mesh.positions.size());
  ASSERT_EQ(r.mesh.texcoords.size(), 2 * r.mesh.vertex_count());
  for (size_t v = 0; v < r.mesh.vertex_count(); ++v) {
    const uint32_t src = r.source_vertex[v];
    for (int c = 0; c < 3; ++c)
      ASSERT_EQ(r.mesh.vertex_normals[3 * v + c], in.vertex_normals[3 * src + c]) << v;
    for (int c = 0; c < 2; ++c)
      ASSERT_EQ(r.mesh.texcoords[2 * v + c], in.texcoords[2 * src + c]) << v;
  }
  const SphereCheck c = check_sphere(in, r.mesh);
  print("seamed sphere 10 %, input_vertex", r.faces_after, c);
  EXPECT_EQ(c.open_seam, 0u);
  EXPECT_LT(c.widest_u, 0.5);
  EXPECT_EQ(c.folded_uv, 0u);  // DecimaterT has no texture-space test; measured, none here
}

TEST(Attributes, RepairKeepsThemWithTheirVertices) {
  // Two triangles sharing an edge, an isolated vertex 2 between them and a degenerate face.
  Mesh in;
  in.positions = {0, 0, 0, 1, 0, 0, 9, 9, 9, 0, 1, 0, 1, 1, 0};
  in.indices = {0, 1, 3, 1, 4, 3, 0, 0, 1};
  in.vertex_normals = {0, 0, 1, 0, 0, 2, 5, 5, 5, 0, 0, 3, 0, 0, 4};
  in.texcoords = {0, 0, 1, 0, 7, 7, 0, 1, 1, 1};
  const RepairedMesh r = repair_mesh(in);
  EXPECT_EQ(r.source_vertex, (std::vector<uint32_t>{0, 1, 3, 4}));
  EXPECT_EQ(r.mesh.vertex_normals, (std::vector<float>{0, 0, 1, 0, 0, 2, 0, 0, 3, 0, 0, 4}));
  EXPECT_EQ(r.mesh.texcoords, (std::vector<float>{0, 0, 1, 0, 0, 1, 1, 1}));
  EXPECT_TRUE(r.mesh.vertex_colors.empty());
}

TEST(Attributes, SimplifyCarriesThem) {
  const Mesh in = seamed_sphere();
  SimplifyRequest by_faces;
  by_faces.target_faces = 2000;
  const SimplifyResult f = simplify(in, by_faces);
  SimplifyRequest by_error;
  by_error.target_error = 3e-3;
  const SimplifyResult e = simplify(in, by_error);
  for (const SimplifyResult* r : {&f, &e}) {
    EXPECT_LT(r->faces_after, in.face_count());
    const SphereCheck c = check_sphere(in, r->mesh);
    print(r == &f ? "simplify --faces 2000" : "simplify --error 3e-3", r->faces_after, c);
    expect_sphere_ok(c, r == &f ? "--faces" : "--error");
  }
}

}  // namespace
}  // namespace thicket::meshlod
