// Smooth shading: vertex normals interpolated over triangles and quads, through instances and
// deformation motion, the shadow terminator of a coarse sphere, and flat meshes unchanged.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "render/renderer.h"
#include "test_scenes.h"

namespace thicket::render {
namespace {

constexpr float kPi = 3.14159265358979323846f;

// A latitude-longitude unit sphere, `stacks` bands of 2 * stacks sectors, its exact normals as
// vertex normals when `normals`.
TriangleMesh uv_sphere(int stacks, bool normals) {
  TriangleMesh m;
  const int sectors = 2 * stacks;
  auto add = [&](float x, float y, float z) {
    m.positions.insert(m.positions.end(), {x, y, z});
    if (normals) m.vertex_normals.insert(m.vertex_normals.end(), {x, y, z});
  };
  add(0, 1, 0);
  add(0, -1, 0);
  for (int i = 1; i < stacks; ++i) {
    const float theta = kPi * static_cast<float>(i) / static_cast<float>(stacks);
    for (int j = 0; j < sectors; ++j) {
      const float phi = 2 * kPi * static_cast<float>(j) / static_cast<float>(sectors);
      add(std::sin(theta) * std::cos(phi), std::cos(theta), -std::sin(theta) * std::sin(phi));
    }
  }
  auto ring = [&](int i, int j) {
    return static_cast<uint32_t>(2 + (i - 1) * sectors + j % sectors);
  };
  for (int j = 0; j < sectors; ++j) {
    m.indices.insert(m.indices.end(), {0u, ring(1, j), ring(1, j + 1)});
    m.indices.insert(m.indices.end(), {1u, ring(stacks - 1, j + 1), ring(stacks - 1, j)});
    for (int i = 1; i + 1 < stacks; ++i) {
      m.indices.insert(m.indices.end(), {ring(i, j), ring(i + 1, j), ring(i + 1, j + 1)});
      m.indices.insert(m.indices.end(), {ring(i, j), ring(i + 1, j + 1), ring(i, j + 1)});
    }
  }
  m.positions.reserve(m.positions.size() + 1);
  m.color = {0.7f, 0.7f, 0.7f};
  return m;
}

PinholeCamera front_camera(int size) {
  PinholeCamera camera;
  camera.eye = {0.f, 0.f, 3.2f};
  camera.look_at = {0.f, 0.f, 0.f};
  camera.vertical_fov_degrees = 45.f;
  camera.width = camera.height = size;
  return camera;
}

// A sun from the side: the terminator crosses the view.
Lighting side_sun() {
  Lighting lighting;
  lighting.sun_direction = {1.f, 0.4f, 0.35f};
  lighting.sun_irradiance = {3.f, 3.f, 3.f};
  lighting.sky_radiance = {0.25f, 0.25f, 0.25f};
  return lighting;
}

float max_difference(const Image& a, const Image& b) {
  float d = 0.f;
  for (size_t i = 0; i < a.rgb.size(); ++i) d = std::max(d, std::fabs(a.rgb[i] - b.rgb[i]));
  return d;
}

// A unit square in the plane y = 0 whose corners' normals lean four different ways, as one quad
// (v0 v1 v2 v3) and as Embree's split of it, the triangles (v0 v1 v3) and (v2 v3 v1).
//   v3 ---- v2
//   |  \    |
//   |    \  |
//   v0 ---- v1
TEST(SmoothShading, AQuadShadesLikeItsTwoTriangles) {
  const std::vector<float> positions{-1, 0, -1, 1, 0, -1, 1, 0, 1, -1, 0, 1};
  const std::vector<float> normals{-0.5f, 1, -0.3f, 0.6f, 1, -0.2f, 0.4f, 1, 0.7f, -0.3f, 1, 0.5f};
  QuadMesh quad;
  quad.positions = positions;
  quad.indices = {0, 1, 2, 3};
  quad.vertex_normals = normals;
  TriangleMesh triangles;
  triangles.positions = positions;
  triangles.indices = {0, 1, 3, 2, 3, 1};
  triangles.vertex_normals = normals;
  Scene as_quad, as_triangles;
  as_quad.quads.push_back(quad);
  as_triangles.meshes.push_back(triangles);
  RenderSettings settings;
  settings.sky_samples = 0;  // no noise: each pixel is the shading formula of its samples
  const PinholeCamera camera = testing::looking_down(3.f, 32, 40.f);
  const Image a = render(as_quad, camera, side_sun(), settings);
  const Image b = render(as_triangles, camera, side_sun(), settings);
  // The two interpolate the same normals at the same points; only the rounding of Embree's hit
  // coordinates differs (~1e-7 of a value ~1). A wrong corner order or weight moves the normal
  // by tens of degrees: differences of 0.1 and more.
  EXPECT_LT(max_difference(a, b), 1e-4f);
  // And the normals are used: the flat quad reads one value everywhere, the smooth one does not.
  float lo = 1e9f, hi = -1e9f;
  for (size_t p = 0; p < a.alpha.size(); ++p) {
    if (a.alpha[p] < 1.f) continue;
    lo = std::min(lo, a.rgb[3 * p]);
    hi = std::max(hi, a.rgb[3 * p]);
  }
  EXPECT_GT(hi - lo, 0.1f);
}

// A smooth mesh placed by an instance (rotated, scaled, mirrored) renders as the same mesh
// transformed into world space (positions by the transform, normals by its inverse transpose).
TEST(SmoothShading, AnInstanceShadesLikeItsFlattenedMesh) {
  const TriangleMesh sphere = uv_sphere(8, true);
  // Rotation of 30 degrees about y, scale (0.8, -1.1, 0.9) (a mirror), moved by (0.2, 0.1, 0).
  const float c = std::cos(kPi / 6), s = std::sin(kPi / 6);
  const Transform3x4 m{0.8f * c, 0, 0.9f * s, 0.2f, 0, -1.1f, 0, 0.1f, -0.8f * s, 0, 0.9f * c, 0};
  TriangleMesh world = sphere;
  for (size_t v = 0; v < sphere.positions.size() / 3; ++v) {
    const auto p = transform_point(m, &sphere.positions[3 * v]);
    const float* n = &sphere.vertex_normals[3 * v];
    // The inverse transpose of (R S) is R S^-1.
    const float ns[3] = {n[0] / 0.8f, n[1] / -1.1f, n[2] / 0.9f};
    const float wn[3] = {c * ns[0] + s * ns[2], ns[1], -s * ns[0] + c * ns[2]};
    std::copy(p.begin(), p.end(), &world.positions[3 * v]);
    std::copy(wn, wn + 3, &world.vertex_normals[3 * v]);
  }
  Scene flattened, instanced;
  flattened.meshes.push_back(world);
  instanced.prototypes.push_back({});
  instanced.prototypes[0].meshes.push_back(sphere);
  instanced.instances.push_back({0, m, std::nullopt, 0, {}});
  RenderSettings settings;
  settings.sky_samples = 0;
  const Image a = render(flattened, front_camera(48), side_sun(), settings);
  const Image b = render(instanced, front_camera(48), side_sun(), settings);
  // Embree intersects the instance in object space: hit points and coordinates round
  // differently, ~1e-6 relative; a normal transformed wrongly (forward, or not at all) is off by
  // 0.1 and more where the scale is not uniform.
  EXPECT_LT(max_difference(a, b), 2e-3f);
}

// Deformation motion: at frame time 1 the mesh has its end positions and end normals. A sphere
// turned 90 degrees about y over the frame, the shutter open at time 1 only, renders as the
// turned sphere at rest.
TEST(SmoothShading, MotionInterpolatesTheNormals) {
  TriangleMesh start = uv_sphere(8, true), turned = uv_sphere(8, true);
  for (size_t v = 0; v < start.positions.size() / 3; ++v) {
    for (std::vector<float>* a : {&turned.positions, &turned.vertex_normals}) {
      const float x = (*a)[3 * v], z = (*a)[3 * v + 2];
      (*a)[3 * v] = z;  // (x, z) -> (z, -x): 90 degrees about y
      (*a)[3 * v + 2] = -x;
    }
  }
  TriangleMesh moving = start;
  moving.positions_end = turned.positions;
  moving.vertex_normals_end = turned.vertex_normals;
  Scene at_rest, in_motion;
  at_rest.meshes.push_back(turned);
  in_motion.meshes.push_back(moving);
  ThinLensCamera still, at_end;
  still.pinhole = at_end.pinhole = front_camera(48);
  at_end.shutter_open = at_end.shutter_close = 1.f;
  RenderSettings settings;
  settings.sky_samples = 0;
  const Image a = render(at_rest, still, side_sun(), settings);
  const Image b = render(in_motion, at_end, side_sun(), settings);
  // Interpolated at t = 1 the positions and normals are the end arrays exactly, up to the float
  // rounding of Embree's motion interpolation (~1e-7); normals left at time 0 would be 90
  // degrees off.
  EXPECT_LT(max_difference(a, b), 1e-4f);
}

// A convex object cannot shadow itself where its smooth surface faces the sun, but a coarse
// mesh's faces do shadow their neighbours near the terminator when shadow rays leave the flat
// face (stair steps along the terminator). With the terminator offset (shading_normal.h), a
// 528-triangle sphere's shadowed render stays close to its render without shadows.
TEST(SmoothShading, ACoarseSphereHasNoSteppedTerminator) {
  Scene scene;
  scene.meshes.push_back(uv_sphere(12, true));
  RenderSettings settings;
  settings.sky_samples = 0;
  const Image unshadowed = [&] {
    RenderSettings s = settings;
    s.shadows = false;
    return render(scene, front_camera(96), side_sun(), s);
  }();
  const Image shadowed = render(scene, front_camera(96), side_sun(), settings);
  double sum = 0;
  size_t n = 0, darkened = 0;
  for (size_t p = 0; p < shadowed.alpha.size(); ++p) {
    if (shadowed.alpha[p] < 1.f) continue;
    const double d = shadowed.rgb[3 * p] - unshadowed.rgb[3 * p];
    sum += d * d;
    ++n;
    darkened += d < -0.01;
  }
  const double rmse = std::sqrt(sum / static_cast<double>(n));
  std::printf(
      "528-triangle sphere, shadowed vs unshadowed: RMSE %.5f, %zu of %zu pixels darker "
      "by more than 0.01\n",
      rmse, darkened, n);
  // Measured: shadow rays leaving the flat faces give RMSE 0.0036 (a band of stepped pixels
  // along the terminator); from the offset origin, 0 to the printed precision.
  EXPECT_LT(rmse, 0.001);
}

// Two renders of a smooth mesh under an instance, on 1 and 2 threads, are bit-identical.
TEST(SmoothShading, BitIdenticalAcrossThreadCounts) {
  Scene scene;
  scene.meshes.push_back(uv_sphere(12, true));
  scene.prototypes.push_back({});
  scene.prototypes[0].meshes.push_back(uv_sphere(6, true));
  scene.instances.push_back(
      {0, {0.4f, 0, 0, 1.2f, 0, 0.4f, 0, 0.8f, 0, 0, 0.4f, 1.f}, std::nullopt, 1, {}});
  RenderSettings settings;
  settings.threads = 1;
  const Image a = render(scene, front_camera(40), side_sun(), settings);
  settings.threads = 2;
  settings.tile_size = 7;
  const Image b = render(scene, front_camera(40), side_sun(), settings);
  EXPECT_EQ(a.rgb, b.rgb);
}

TEST(SmoothShading, MalformedNormalsAreRejected) {
  const PinholeCamera camera = front_camera(8);
  auto fails = [&](const TriangleMesh& m) {
    Scene scene;
    scene.meshes.push_back(m);
    try {
      render(scene, camera, side_sun(), RenderSettings{});
    } catch (const std::invalid_argument& e) {
      return std::string(e.what()).find("vertex_normals") != std::string::npos;
    }
    return false;
  };
  TriangleMesh short_normals = uv_sphere(4, true);
  short_normals.vertex_normals.pop_back();
  EXPECT_TRUE(fails(short_normals));
  TriangleMesh infinite = uv_sphere(4, true);
  infinite.vertex_normals[4] = std::numeric_limits<float>::infinity();
  EXPECT_TRUE(fails(infinite));
  TriangleMesh end_without_motion = uv_sphere(4, true);
  end_without_motion.vertex_normals_end = end_without_motion.vertex_normals;
  EXPECT_TRUE(fails(end_without_motion));
}

}  // namespace
}  // namespace thicket::render
