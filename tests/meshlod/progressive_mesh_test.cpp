#include "meshlod/progressive_mesh.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <array>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "meshlod/decimate.h"
#include "meshlod/error.h"
#include "meshlod/screen_budget.h"
#include "test_meshes.h"

namespace thicket::meshlod {
namespace {

using test_meshes::uv_sphere;

// 40 rings x 80 segments: 6240 faces, small enough to build many times.
Mesh painted_sphere() {
  Mesh m = uv_sphere(1.0, 40, 80);
  test_meshes::paint_by_position(m);
  return m;
}

const ProgressiveMesh& sphere_pm() {
  static const ProgressiveMesh pm = [] {
    ProgressiveSettings s;
    s.measure_errors = false;
    return build_progressive_mesh(painted_sphere(), s);
  }();
  return pm;
}

// A triangle as its three corners' positions and colours, rotated so the smallest corner comes
// first (keeps the winding): meshes equal up to vertex and face order have equal sorted lists.
using Corner = std::array<float, 6>;
using Triangle = std::array<Corner, 3>;
std::vector<Triangle> triangles(const Mesh& m) {
  std::vector<Triangle> out;
  for (size_t f = 0; f < m.face_count(); ++f) {
    Triangle t;
    for (int k = 0; k < 3; ++k) {
      const uint32_t v = m.indices[3 * f + k];
      for (int c = 0; c < 3; ++c) {
        t[k][c] = m.positions[3 * v + c];
        t[k][3 + c] = m.vertex_colors.empty() ? 0.f : m.vertex_colors[3 * v + c];
      }
    }
    std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
    out.push_back(t);
  }
  std::sort(out.begin(), out.end());
  return out;
}

// Closed oriented 2-manifold: every directed edge occurs once and so does its reverse.
size_t bad_directed_edges(const Mesh& m) {
  std::map<std::pair<uint32_t, uint32_t>, int> directed;
  for (size_t t = 0; t < m.face_count(); ++t)
    for (int k = 0; k < 3; ++k) ++directed[{m.indices[3 * t + k], m.indices[3 * t + (k + 1) % 3]}];
  size_t bad = 0;
  for (const auto& [edge, count] : directed)
    if (count != 1 || directed.count({edge.second, edge.first}) != 1) ++bad;
  return bad;
}

TEST(ProgressiveMesh, ExtractionEqualsDecimatingToTheSameCount) {
  const Mesh in = painted_sphere();
  const ProgressiveMesh& pm = sphere_pm();
  for (const double fraction : {0.5, 0.1, 0.01}) {
    const size_t target = static_cast<size_t>(fraction * double(in.face_count()));
    const Mesh level = extract_for_faces(pm, target);
    DecimationSettings s;
    s.target_faces = target;
    const DecimationResult direct = decimate(in, s);
    std::printf("%4.1f %%: level %zu faces, decimate %zu faces\n", 100 * fraction,
                level.face_count(), direct.faces_after);
    ASSERT_EQ(level.face_count(), direct.faces_after);
    // The same collapse sequence, so bit-identical positions and colours.
    EXPECT_TRUE(triangles(level) == triangles(direct.mesh)) << fraction;
  }
}

TEST(ProgressiveMesh, LastLevelIsTheInput) {
  const Mesh in = painted_sphere();
  const ProgressiveMesh& pm = sphere_pm();
  const Mesh full = extract_level(pm, pm.split_count());
  EXPECT_EQ(full.vertex_count(), in.vertex_count());
  EXPECT_TRUE(triangles(full) == triangles(in));
}

TEST(ProgressiveMesh, EveryLevelIsAClosedManifoldPrefix) {
  const ProgressiveMesh& pm = sphere_pm();
  ASSERT_GT(pm.split_count(), 3000u);  // 3120 vertices: nearly all removable
  // A sphere collapses to a tetrahedron at best (4 faces); is_collapse_ok stops there.
  EXPECT_LE(pm.base_face_count, 8u);
  for (size_t level = 0; level <= pm.split_count(); level += 97) {
    const Mesh m = extract_level(pm, level);
    ASSERT_EQ(m.face_count(), pm.face_count(level));
    ASSERT_EQ(m.vertex_count(), pm.vertex_count(level));
    ASSERT_NO_THROW(validate_mesh(m));
    std::vector<char> used(m.vertex_count(), 0);
    for (uint32_t v : m.indices) used[v] = 1;
    EXPECT_EQ(std::count(used.begin(), used.end(), 0), 0) << "unreferenced vertex at " << level;
    EXPECT_EQ(bad_directed_edges(m), 0u) << level;
    EXPECT_EQ(m.face_count(), 2 * m.vertex_count() - 4) << "Euler, genus 0, level " << level;
  }
}

TEST(ProgressiveMesh, LevelForFacesIsTheFinestWithinBudget) {
  const ProgressiveMesh& pm = sphere_pm();
  for (const size_t budget : {size_t(0), size_t(4), size_t(100), size_t(1001), size_t(6240),
                              size_t(100000)}) {
    const size_t level = level_for_faces(pm, budget);
    if (level > 0) {
      EXPECT_LE(pm.face_count(level), budget) << budget;
    }
    if (level < pm.split_count()) {
      EXPECT_GT(pm.face_count(level + 1), budget) << budget;
    }
  }
  EXPECT_EQ(level_for_faces(pm, 100000), pm.split_count());
  EXPECT_EQ(level_for_faces(pm, 0), 0u);
  EXPECT_THROW(extract_level(pm, pm.split_count() + 1), std::out_of_range);
}

TEST(ProgressiveMesh, MeasuredLevelErrorsBoundTheChosenLevel) {
  ProgressiveSettings s;  // measure_errors = true
  const Mesh in = uv_sphere(1.0, 40, 80);
  const ProgressiveMesh pm = build_progressive_mesh(in, s);
  ASSERT_EQ(pm.level_error.size(), pm.level_count());
  EXPECT_EQ(pm.level_error.back(), 0.0);
  for (size_t k = 0; k + 1 < pm.level_count(); ++k)
    ASSERT_GE(pm.level_error[k], pm.level_error[k + 1]) << k;
  EXPECT_NEAR(pm.diagonal, 2 * std::sqrt(3.0), 1e-5);  // bbox [-1, 1]^3 (80 segments)
  // Bounds from 1e-4 to 3e-2 of the diagonal: the sphere's levels span that range.
  for (const double relative : {1e-4, 1e-3, 3e-3, 1e-2, 3e-2}) {
    const double bound = relative * pm.diagonal;
    const size_t level = level_for_error(pm, bound);
    EXPECT_LE(pm.level_error[level], bound);
    if (level > 0) {
      EXPECT_GT(pm.level_error[level - 1], bound);  // the coarsest such level
    }
    const MeshError e = measure_error(in, extract_level(pm, level));
    std::printf("bound %.0e: level %zu (%zu faces), recorded %.3e, measured %.3e (relative)\n",
                relative, level, pm.face_count(level), pm.level_error[level] / pm.diagonal,
                e.hausdorff);
    // Between checkpoints the recorded error is the coarser checkpoint's: an upper bound as long
    // as error does not fall when faces are removed. Measured, it held with margin; 5 % allows
    // sampling differences between the two extractions (different sample grids).
    EXPECT_LE(e.hausdorff, 1.05 * relative) << relative;
  }
  EXPECT_THROW(level_for_error(pm, -1.0), std::invalid_argument);
  EXPECT_EQ(level_for_error(pm, 1e9), 0u);  // anything goes: the base mesh
  EXPECT_EQ(level_for_error(pm, 0.0), pm.split_count());
}

TEST(ProgressiveMesh, MeasuringCheckpointsUpToTheAnswerChoosesTheSameLevel) {
  // thicket simplify --error measures checkpoints from fine to coarse and stops at the first
  // above the bound; it must pick the level (and report the error) that measuring every
  // checkpoint gives, on a mesh of unmeasured errors.
  const Mesh in = uv_sphere(1.0, 20, 40);
  ProgressiveSettings measured, unmeasured;
  unmeasured.measure_errors = false;
  const ProgressiveMesh all = build_progressive_mesh(in, measured);
  const ProgressiveMesh lazy = build_progressive_mesh(in, unmeasured);
  // No error (the input), a middle level, anything (the base).
  for (const double relative : {0.0, 1e-2, 1e9}) {
    const double bound = relative * all.diagonal;
    const LevelForError r = level_for_error_measured(lazy, bound);
    EXPECT_EQ(r.level, level_for_error(all, bound)) << relative;
    EXPECT_EQ(r.error, all.level_error[r.level]) << relative;
  }
  EXPECT_THROW(level_for_error_measured(lazy, -1.0), std::invalid_argument);
}

// A pixel tolerance becomes an object-space bound from the distance; farther means coarser, and
// the chosen level stays within the bound.
TEST(ProgressiveMesh, ScreenSpaceToleranceChoosesCoarserLevelsFartherAway) {
  ProgressiveSettings s;
  const Mesh in = uv_sphere(1.0, 40, 80);
  const ProgressiveMesh pm = build_progressive_mesh(in, s);
  const double fov = 0.8;  // radians
  size_t previous_faces = in.face_count() + 1;
  for (const double distance : {2.0, 8.0, 32.0, 128.0}) {
    const double bound = object_space_tolerance(1.0, distance, fov, 1080);
    const size_t level = level_for_error(pm, bound);
    const Mesh m = extract_level(pm, level);
    const MeshError e = measure_error(in, m);
    std::printf("distance %5.0f: 1 px = %.2e, %zu faces, measured %.2e\n", distance, bound,
                m.face_count(), e.hausdorff * e.diagonal);
    EXPECT_LE(m.face_count(), previous_faces);
    previous_faces = m.face_count();
    EXPECT_LE(e.hausdorff * e.diagonal, 1.05 * bound);  // 5 %: two measurements' samples differ
  }
  EXPECT_LT(previous_faces, in.face_count() / 10);  // far away, far fewer faces
}

std::string temp_path(const std::string& name) {
  return ::testing::TempDir() + "thicket_meshlod_" + name;
}

void expect_same(const ProgressiveMesh& a, const ProgressiveMesh& b) {
  EXPECT_EQ(a.positions, b.positions);
  EXPECT_EQ(a.colors, b.colors);
  EXPECT_EQ(a.indices, b.indices);
  EXPECT_EQ(a.base_vertex_count, b.base_vertex_count);
  EXPECT_EQ(a.base_face_count, b.base_face_count);
  EXPECT_EQ(a.split_vertex, b.split_vertex);
  EXPECT_EQ(a.split_position, b.split_position);
  EXPECT_EQ(a.split_color, b.split_color);
  EXPECT_EQ(a.face_end, b.face_end);
  EXPECT_EQ(a.change_begin, b.change_begin);
  EXPECT_EQ(a.changed_corners, b.changed_corners);
  EXPECT_EQ(a.level_error, b.level_error);
  EXPECT_EQ(a.diagonal, b.diagonal);
  EXPECT_EQ(a.source_fingerprint, b.source_fingerprint);
}

std::vector<char> read_bytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::vector<char>((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}
void write_bytes(const std::string& path, const std::vector<char>& bytes) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f.write(bytes.data(), std::streamsize(bytes.size()));
}

std::string load_error(const std::string& path) {
  try {
    load_progressive_mesh(path);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "(no exception)";
}

TEST(ProgressiveMeshCache, RoundTripsExactly) {
  const std::string path = temp_path("roundtrip.thkpm");
  save_progressive_mesh(sphere_pm(), path);
  const ProgressiveMesh loaded = load_progressive_mesh(path);
  expect_same(sphere_pm(), loaded);
  EXPECT_TRUE(read_bytes(path + ".tmp").empty()) << "temporary file left behind";
  const size_t level = level_for_faces(loaded, 1000);
  EXPECT_EQ(extract_level(loaded, level).indices, extract_level(sphere_pm(), level).indices);
  std::remove(path.c_str());
}

TEST(ProgressiveMeshCache, RejectsDamagedFilesWithAClearMessage) {
  const std::string path = temp_path("damaged.thkpm");
  save_progressive_mesh(sphere_pm(), path);
  const std::vector<char> good = read_bytes(path);
  ASSERT_GT(good.size(), 1000u);

  auto message_for = [&](std::vector<char> bytes) {
    write_bytes(path, bytes);
    return load_error(path);
  };
  std::vector<char> flipped = good;
  flipped[good.size() / 2] ^= 0x10;
  EXPECT_NE(message_for(flipped).find("checksum"), std::string::npos) << message_for(flipped);
  std::vector<char> truncated(good.begin(), good.end() - 100);
  EXPECT_NE(message_for(truncated).find("truncated"), std::string::npos);
  std::vector<char> version = good;
  version[8] = 99;  // the format version follows the 8-byte magic
  EXPECT_NE(message_for(version).find("format version 99"), std::string::npos);
  EXPECT_NE(message_for({'O', 'F', 'F', '\n', '3', ' ', '1', ' ', '0'}).find("bad magic"),
            std::string::npos);
  EXPECT_NE(message_for({}).find("too short"), std::string::npos);
  EXPECT_NE(load_error(temp_path("does_not_exist.thkpm")).find("cannot open"), std::string::npos);
  std::remove(path.c_str());
}

// A payload that passes the checksum but describes an impossible mesh (a split referring to a
// vertex it has not created yet) is refused before any extraction can read out of bounds.
TEST(ProgressiveMeshCache, RejectsInconsistentContents) {
  ProgressiveMesh pm = sphere_pm();
  pm.split_vertex[0] = uint32_t(pm.base_vertex_count + 5);
  const std::string path = temp_path("inconsistent.thkpm");
  save_progressive_mesh(pm, path);
  EXPECT_NE(load_error(path).find("split of an absent vertex"), std::string::npos)
      << load_error(path);
  std::remove(path.c_str());
}

TEST(ProgressiveMeshCache, LoadOrBuildReusesAMatchingCacheOnly) {
  const std::string path = temp_path("load_or_build.thkpm");
  std::remove(path.c_str());
  ProgressiveSettings s;
  s.measure_errors = false;
  const Mesh in = painted_sphere();
  bool loaded = true;
  const ProgressiveMesh first = load_or_build_progressive_mesh(in, s, path, &loaded);
  EXPECT_FALSE(loaded);
  const ProgressiveMesh second = load_or_build_progressive_mesh(in, s, path, &loaded);
  EXPECT_TRUE(loaded);
  expect_same(first, second);
  // Another mesh (one vertex moved) or other settings: the cache is stale and rebuilt.
  Mesh moved = in;
  moved.positions[0] += 0.01f;
  load_or_build_progressive_mesh(moved, s, path, &loaded);
  EXPECT_FALSE(loaded);
  ProgressiveSettings other = s;
  other.decimation.max_aspect_ratio = 10;
  load_or_build_progressive_mesh(moved, other, path, &loaded);
  EXPECT_FALSE(loaded);
  load_or_build_progressive_mesh(moved, other, path, &loaded);
  EXPECT_TRUE(loaded);
  std::remove(path.c_str());
  EXPECT_EQ(progressive_cache_path("assets/statue.ply"), "assets/statue.ply.thkpm");
}

TEST(ProgressiveMesh, RequiresOptimalPlacement) {
  ProgressiveSettings s;
  s.decimation.placement = Placement::input_vertex;
  EXPECT_THROW(build_progressive_mesh(painted_sphere(), s), std::invalid_argument);
}

}  // namespace
}  // namespace thicket::meshlod
