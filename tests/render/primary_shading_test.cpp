// The renderer's shortcuts for primary-only renders must give exactly what the general path
// gives: shade_primary() against shade_hit() on the same hits, and CameraRays' fixed pinhole
// rays against generate().

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "render/camera_rays_inline.h"
#include "render/embree_device.h"
#include "render/scene_build.h"
#include "render/shading.h"
#include "test_scenes.h"

namespace thicket::render {
namespace {

bool same_bits(const Vec3f& a, const Vec3f& b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TriangleMesh leaf_mesh(bool face_colors, uint32_t object_id) {
  TriangleMesh m;
  testing::add_quad(m, {-1.f, 0.f, -1.f}, {1.f, 0.2f, -1.f}, {1.f, 0.f, 1.f}, {-1.f, 0.1f, 1.f});
  if (face_colors) m.face_colors = {0.9f, 0.1f, 0.2f, 0.3f, 0.8f, 0.4f};
  m.color = {0.25f, 0.5f, 0.75f};
  m.object_id = object_id;
  m.lambda = 0.375f;
  return m;
}

CurveSet one_curve() {
  CurveSet c;
  c.points = {0.f, 0.f, 0.f, 0.1f, 0.f, 1.f, 0.f, 0.05f};
  c.indices = {0};
  c.segment_colors = {0.6f, 0.5f, 0.4f};
  c.object_id = 11;
  c.lambda = 0.5f;
  return c;
}

// Every geometry the shortcut takes (plain and face-coloured triangles, quads, curves, at the
// top level and under a static instance with its own object id or none) and one it leaves to
// shade_hit() (a moving instance).
Scene shortcut_scene() {
  Scene s;
  s.meshes.push_back(leaf_mesh(false, 1));
  s.meshes.push_back(leaf_mesh(true, 2));
  QuadMesh q;
  q.positions = {-1.f, 0.f, -1.f, 1.f, 0.f, -1.f, 1.f, 0.3f, 1.f, -1.f, 0.f, 1.f};
  q.indices = {0, 1, 2, 3};
  q.face_colors = {0.2f, 0.7f, 0.3f};
  q.object_id = 3;
  s.quads.push_back(q);
  s.curves.push_back(one_curve());
  s.prototypes.push_back(Prototype{{leaf_mesh(true, 4), leaf_mesh(false, 5)}, {}, {one_curve()}});
  Instance a;
  a.transform = {0.3f, 0.2f, 0.f, 1.f, -0.1f, 0.9f, 0.4f, 2.f, 0.f, -0.5f, 1.7f, 3.f};
  a.object_id = 40;
  Instance b = a;
  b.transform[0] = -2.f;  // mirrored
  b.object_id = kNoObject;
  Instance moving = a;
  moving.transform_end = b.transform;
  s.instances = {a, b, moving};
  return s;
}

TEST(PrimaryShading, ShortcutShadesAsShadeHitBitForBit) {
  const Scene scene = shortcut_scene();
  detail::EmbreeContext embree;
  const detail::BuiltScene built = detail::build_scene(embree, scene);
  RenderSettings settings;
  settings.shadows = false;
  settings.sky_samples = 0;
  ThinLensCamera camera;
  const detail::Tracer tracer{embree.scene(), &built, CameraRays(camera), {0.f, 1.f, 0.f},
                              Lighting{},     settings, false, false, false, 1e-3f};
  // (geometry, instance) pairs as Embree reports hits: top-level geometries 0-3, the prototype's
  // 0-2 under instances 4-6.
  std::vector<std::pair<unsigned, unsigned>> hits;
  for (unsigned g = 0; g < 4; ++g) hits.push_back({g, RTC_INVALID_GEOMETRY_ID});
  for (unsigned inst = 4; inst < 7; ++inst) {
    for (unsigned g = 0; g < 3; ++g) hits.push_back({g, inst});
  }
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> unit(0.f, 1.f), signed_unit(-1.f, 1.f);
  int shortcuts = 0, general = 0;
  for (const auto& [geom, inst] : hits) {
    const detail::PrimaryGeometry g = detail::primary_geometry(tracer, geom, inst);
    if (!g.simple) {
      ++general;
      continue;
    }
    ++shortcuts;
    for (int trial = 0; trial < 200; ++trial) {
      const unsigned prim = geom < 2 ? trial % 2u : 0u;  // meshes have two triangles
      const Vec3f origin{signed_unit(rng), signed_unit(rng), 5.f};
      const Vec3f direction =
          detail::normalize(Vec3f{signed_unit(rng), signed_unit(rng), signed_unit(rng)});
      const Vec3f ng{signed_unit(rng), signed_unit(rng), signed_unit(rng)};
      const float u = 0.5f * unit(rng), v = 0.5f * unit(rng), tfar = 1.f + unit(rng);
      const detail::Shading s =
          detail::shade_hit(tracer, origin, direction, tfar, 0.f, ng, geom, prim, inst, u, v);
      Vec3f rho, n;
      detail::shade_primary(g, direction, ng, prim, rho, n);
      ASSERT_TRUE(same_bits(rho, s.rho)) << "geometry " << geom << " instance " << inst;
      ASSERT_TRUE(same_bits(n, s.n)) << "geometry " << geom << " instance " << inst;
      ASSERT_EQ(g.object_id, s.object_id) << "geometry " << geom << " instance " << inst;
      ASSERT_EQ(g.lambda, s.lambda);
    }
  }
  EXPECT_EQ(shortcuts, 4 + 2 * 3);
  EXPECT_EQ(general, 3);  // the moving instance
}

TEST(PrimaryShading, FixedPinholeRaysAreGenerateBitForBit) {
  ThinLensCamera c;
  c.pinhole.width = 64;
  c.pinhole.height = 48;
  c.pinhole.eye = {0.5f, -1.25f, 4.f};
  for (float shutter : {0.f, 0.5f}) {
    c.shutter_open = c.shutter_close = shutter;
    c.velocity = {0.25f, 0.f, -1.f};
    const CameraRays rays(c);
    ASSERT_TRUE(rays.fixed());
    for (float px : {0.f, 3.25f, 31.9f, 63.99f}) {
      for (float py : {0.f, 12.5f, 47.99f}) {
        Vec3f o, d;
        float time;
        rays.generate(px, py, 0.3f, 0.6f, 0.7f, o, d, time);
        EXPECT_TRUE(same_bits(o, rays.fixed_origin()));
        EXPECT_TRUE(same_bits(d, rays.pinhole_direction(px, py)));
        const float fixed_time = rays.fixed_time();
        EXPECT_EQ(std::memcmp(&time, &fixed_time, sizeof time), 0);
      }
    }
  }
  c.shutter_close = 1.f;  // an open shutter: the time varies
  EXPECT_FALSE(CameraRays(c).fixed());
  c.shutter_close = c.shutter_open;
  c.lens_radius = 0.01f;
  EXPECT_FALSE(CameraRays(c).fixed());
}

// The sun's weight without a branch: max(0, x) as the general path's `x > 0 ? x : 0`, a NaN and
// -0 included.
TEST(PrimaryShading, PositivePartIsTheGeneralPathsClamp) {
  const float inf = std::numeric_limits<float>::infinity();
  for (float x : {-1.f, -0.f, 0.f, 1e-30f, 2.f, inf, -inf, std::nanf("")}) {
    const float expected = x > 0.f ? x : 0.f, got = detail::positive_part(x);
    EXPECT_EQ(std::memcmp(&expected, &got, sizeof got), 0) << x;
  }
}

}  // namespace
}  // namespace thicket::render
