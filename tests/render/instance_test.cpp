// Two-level instancing: an instance renders as its flattened geometry would, shares the
// prototype's memory instead of copying it, and reports its own object id.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "render/renderer.h"
#include "test_scenes.h"

namespace thicket::render {
namespace {

// A small plant: random leaf triangles within a unit ball around the origin.
TriangleMesh leaves(int count, uint32_t seed) {
  TriangleMesh m;
  m.positions.reserve(9 * static_cast<size_t>(count) + 1);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> pos(-0.6f, 0.6f), off(-0.12f, 0.12f), col(0.1f, 0.9f);
  for (int t = 0; t < count; ++t) {
    const float cx = pos(rng), cy = pos(rng), cz = pos(rng);
    for (int v = 0; v < 3; ++v) {
      m.positions.insert(m.positions.end(), {cx + off(rng), cy + off(rng), cz + off(rng)});
      m.indices.push_back(static_cast<uint32_t>(3 * t + v));
    }
    m.face_colors.insert(m.face_colors.end(), {col(rng), col(rng), col(rng)});
  }
  return m;
}

// The transform applied to a copy of the positions, as the flattened reference.
TriangleMesh transformed(const TriangleMesh& m, const Transform3x4& t) {
  TriangleMesh out = m;
  for (size_t i = 0; i < m.positions.size(); i += 3) {
    const float x = m.positions[i], y = m.positions[i + 1], z = m.positions[i + 2];
    for (int r = 0; r < 3; ++r) {
      out.positions[i + r] = t[4 * r] * x + t[4 * r + 1] * y + t[4 * r + 2] * z + t[4 * r + 3];
    }
  }
  return out;
}

PinholeCamera plant_camera() {
  PinholeCamera c;
  c.eye = {0.4f, 1.5f, 6.f};
  c.width = 64;
  c.height = 48;
  return c;
}

RenderSettings plant_settings() {
  RenderSettings s;
  s.samples_per_axis = 4;
  s.sky_samples = 1;
  return s;
}

bool same_bits(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

// With an identity transform Embree's instance traversal transforms the ray by exact
// multiplications by 1 and 0, and the prototype's triangles are intersected by the same code as
// top-level ones: the image must be bit-identical, shadows and sky rays included.
TEST(Instancing, IdentityInstanceIsBitIdenticalToFlattenedGeometry) {
  Scene flat;
  flat.meshes.push_back(testing::horizontal_quad(-5.f, 5.f, -5.f, 5.f, -0.8f));
  flat.meshes.push_back(leaves(300, 1));
  Scene instanced;
  instanced.meshes.push_back(flat.meshes[0]);
  instanced.prototypes.push_back(Prototype{{flat.meshes[1]}, {}, {}});
  instanced.instances.push_back(Instance{});
  const Image a = render(flat, plant_camera(), Lighting{}, plant_settings());
  const Image b = render(instanced, plant_camera(), Lighting{}, plant_settings());
  EXPECT_TRUE(same_bits(a.rgb, b.rgb));
  EXPECT_TRUE(same_bits(a.alpha, b.alpha));
  EXPECT_TRUE(same_bits(a.depth, b.depth));
  EXPECT_EQ(a.object_id, b.object_id);
}

// Rotated, scaled and translated copies: the instance transforms rays, the reference transforms
// vertices, so results differ by float rounding only. A sample changes its hit only if it passes
// within ~1e-6 (relative) of a triangle edge: of 64 x 48 x 16 = 49k samples, a handful at most.
// The bounds: at most 0.5 % of pixels may differ in coverage, and the mean absolute colour
// difference stays under 1e-3 (one flipped sample changes a pixel by at most 1/16 of its range).
TEST(Instancing, TransformedInstancesMatchFlattenedGeometryWithinRounding) {
  const TriangleMesh plant = leaves(200, 2);
  const float c = std::cos(0.7f), s = std::sin(0.7f);
  const std::vector<Transform3x4> transforms = {
      {0.8f * c, 0.f, 0.8f * s, -1.5f, 0.f, 0.8f, 0.f, 0.1f, -0.8f * s, 0.f, 0.8f * c, 0.3f},
      {c, -s, 0.f, 1.4f, s, c, 0.f, -0.2f, 0.f, 0.f, 1.f, -0.5f},
      {1.2f, 0.f, 0.f, 0.f, 0.f, 1.2f, 0.f, 0.9f, 0.f, 0.f, 1.2f, -1.f}};
  Scene flat, instanced;
  flat.meshes.push_back(testing::horizontal_quad(-5.f, 5.f, -5.f, 5.f, -0.8f));
  instanced.meshes.push_back(flat.meshes[0]);
  instanced.prototypes.push_back(Prototype{{plant}, {}, {}});
  for (size_t i = 0; i < transforms.size(); ++i) {
    TriangleMesh copy = transformed(plant, transforms[i]);
    copy.object_id = static_cast<uint32_t>(10 + i);
    flat.meshes.push_back(copy);
    Instance inst;
    inst.transform = transforms[i];
    inst.object_id = static_cast<uint32_t>(10 + i);
    instanced.instances.push_back(inst);
  }
  const Image a = render(flat, plant_camera(), Lighting{}, plant_settings());
  const Image b = render(instanced, plant_camera(), Lighting{}, plant_settings());
  const size_t pixels = a.alpha.size();
  size_t coverage_differs = 0, ids_seen = 0;
  double colour_difference = 0;
  for (size_t p = 0; p < pixels; ++p) {
    if (a.alpha[p] != b.alpha[p]) ++coverage_differs;
    if (a.object_id[p] >= 10 && a.object_id[p] <= 12) ++ids_seen;
    for (int k = 0; k < 3; ++k) colour_difference += std::fabs(a.rgb[3 * p + k] - b.rgb[3 * p + k]);
  }
  EXPECT_LE(coverage_differs, pixels / 200);
  EXPECT_LT(colour_difference / (3 * pixels), 1e-3);
  EXPECT_GT(ids_seen, pixels / 20);  // the instances are on screen, with the instances' ids
}

// 1,000 instances of one prototype cost the prototype once plus a small node per instance:
// Embree's peak memory must grow by well under the prototype's own size, where flattening would
// multiply it by 1,000. Memory is counted by Embree's allocation callback: deterministic, not a
// timing.
TEST(Instancing, ThousandInstancesShareOnePrototype) {
  const TriangleMesh plant = leaves(20000, 3);
  Scene one, many;
  for (Scene* s : {&one, &many}) s->prototypes.push_back(Prototype{{plant}, {}, {}});
  one.instances.push_back(Instance{});
  for (int i = 0; i < 1000; ++i) {
    Instance inst;
    inst.transform[3] = static_cast<float>(i % 40) * 1.5f - 30.f;
    inst.transform[11] = -static_cast<float>(i / 40) * 1.5f;
    many.instances.push_back(inst);
  }
  PinholeCamera camera = plant_camera();
  camera.width = camera.height = 8;  // the build is what is measured
  RenderSettings settings = plant_settings();
  settings.samples_per_axis = 1;
  RenderStats s1, s1000;
  render(one, camera, Lighting{}, settings, &s1);
  render(many, camera, Lighting{}, settings, &s1000);
  EXPECT_EQ(s1000.instances, 1000u);
  EXPECT_EQ(s1000.triangles, 20000u);  // the prototype counted once
  EXPECT_EQ(s1000.geometry_bytes, s1.geometry_bytes);
  // The prototype's BVH takes megabytes (about 100 bytes per triangle); each instance adds an
  // instance primitive and a share of a top-level BVH node, about 0.5 KB: a 1,000x copy would
  // add 2,000 MB.
  EXPECT_LT(s1000.embree_peak_bytes, s1.embree_peak_bytes + 1000 * 2048);
  EXPECT_GT(s1.embree_peak_bytes, 20000u * 20);  // the measure sees the prototype at all
}

TEST(Instancing, BadPrototypeIndexIsRejected) {
  Scene scene;
  scene.prototypes.push_back(Prototype{{leaves(3, 4)}, {}, {}});
  Instance inst;
  inst.prototype = 1;
  scene.instances.push_back(inst);
  try {
    render(scene, plant_camera(), Lighting{}, plant_settings());
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("instance 0"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace thicket::render
