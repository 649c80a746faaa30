#include "hybrid/assets/curve_generators.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "render/vec_math.h"
#include "stochastic/random.h"

namespace thicket::hybrid {
namespace {

using render::Vec3f;
using namespace render::detail;  // Vec3f arithmetic
using stochastic::Random;

// One Bezier chain's control point: position and radius.
void push_point(std::vector<float>& points, const Vec3f& p, float radius) {
  points.insert(points.end(), {p[0], p[1], p[2], radius});
}

// Cubic Bezier control points that follow the quadratic path p0 + v t + g t^2 / 2 for
// t in [t0, t1]: a curve bending under constant "gravity" g, in one exact segment.
void ballistic_segment(const Vec3f& p0, const Vec3f& v, const Vec3f& g, float t0, float t1,
                       Vec3f out[4]) {
  auto at = [&](float t) { return p0 + t * v + (0.5f * t * t) * g; };
  auto velocity = [&](float t) { return v + t * g; };
  const float h = (t1 - t0) / 3.f;
  out[0] = at(t0);
  out[1] = out[0] + h * velocity(t0);
  out[3] = at(t1);
  out[2] = out[3] - h * velocity(t1);
}

stochastic::Color shade(const stochastic::Color& base, Random& random, double spread) {
  const float k = static_cast<float>(random.uniform(1.0 - spread, 1.0 + spread));
  return {std::min(1.f, base[0] * k), std::min(1.f, base[1] * k), std::min(1.f, base[2] * k)};
}

}  // namespace

GeneratedCurves generate_grass(const GrassSettings& s) {
  if (s.blades == 0 || s.patches == 0 || !(s.size > 0) || !(s.height > 0) || !(s.width > 0)) {
    throw std::invalid_argument("grass: blades, patches, size, height and width must be positive");
  }
  GeneratedCurves out;
  out.patch_count = s.patches * s.patches;
  out.group_names = {"blade", "seed head"};
  stochastic::Aggregate& a = out.curves;
  a.curve_basis = stochastic::CurveBasis::bezier;
  a.group_count = 2;
  a.colors.reserve(s.blades);
  a.curve_points.reserve(16 * size_t{s.blades});
  out.patch_of_element.reserve(s.blades);
  Random random(s.seed);
  const stochastic::Color green{0.16f, 0.34f, 0.07f}, straw{0.62f, 0.53f, 0.25f};
  std::vector<float> points;
  for (uint32_t i = 0; i < s.blades; ++i) {
    const float u = static_cast<float>(random.uniform()), w = static_cast<float>(random.uniform());
    const Vec3f root{(u - 0.5f) * s.size, 0.f, (w - 0.5f) * s.size};
    const float height = s.height * static_cast<float>(random.uniform(0.6, 1.4));
    // Up, leaning a little toward a random side; the lean grows along the blade (it bends).
    const double heading = random.uniform(0, 2 * M_PI);
    const float lean = static_cast<float>(random.uniform(0.05, 0.45));
    const Vec3f side{static_cast<float>(std::cos(heading)), 0.f, static_cast<float>(std::sin(heading))};
    const Vec3f velocity = height * (Vec3f{0.f, 1.f, 0.f} + lean * side);
    const Vec3f bend = (height * lean * 1.2f) * Vec3f{side[0], -0.6f, side[2]};
    Vec3f c[4];
    ballistic_segment(root, velocity, bend, 0.f, 1.f, c);
    const float r = 0.5f * s.width * static_cast<float>(random.uniform(0.7, 1.3));
    points.clear();
    push_point(points, c[0], r);
    push_point(points, c[1], 0.8f * r);
    push_point(points, c[2], 0.45f * r);
    push_point(points, c[3], 0.05f * r);  // a point, not a cut end
    const bool head = random.uniform() < s.seed_head_fraction;
    stochastic::append_curve_element(a, points.data(), 4, shade(head ? straw : green, random, 0.3),
                                     head ? 1u : 0u);
    const auto px = std::min(s.patches - 1, static_cast<uint32_t>(u * static_cast<float>(s.patches)));
    const auto pz = std::min(s.patches - 1, static_cast<uint32_t>(w * static_cast<float>(s.patches)));
    out.patch_of_element.push_back(pz * s.patches + px);
  }
  return out;
}

GeneratedCurves generate_furball(const FurballSettings& s) {
  if (s.hairs == 0 || s.rings == 0 || s.segments == 0 || !(s.radius > 0) ||
      !(s.hair_length > 0) || !(s.hair_width > 0)) {
    throw std::invalid_argument(
        "furball: hairs, rings, segments, radius, hair_length and hair_width must be positive");
  }
  GeneratedCurves out;
  const Vec3f radii{s.radius, 0.8f * s.radius, 1.4f * s.radius};
  const float lift = radii[1];  // the body rests on y = 0
  // The body: a lat-long ellipsoid with poles on the z axis (head and tail).
  constexpr uint32_t kAround = 64, kAlong = 40;
  TriangleSoup& body = out.surface;
  for (uint32_t i = 0; i <= kAlong; ++i) {
    const double theta = M_PI * i / kAlong;
    for (uint32_t j = 0; j < kAround; ++j) {
      const double phi = 2 * M_PI * j / kAround;
      body.positions.insert(body.positions.end(),
                            {static_cast<float>(radii[0] * std::sin(theta) * std::cos(phi)),
                             static_cast<float>(lift + radii[1] * std::sin(theta) * std::sin(phi)),
                             static_cast<float>(radii[2] * std::cos(theta))});
    }
  }
  for (uint32_t i = 0; i < kAlong; ++i) {
    for (uint32_t j = 0; j < kAround; ++j) {
      const uint32_t a = i * kAround + j, b = i * kAround + (j + 1) % kAround;
      const uint32_t c = a + kAround, d = b + kAround;
      // Outward facing (counter-clockwise seen from outside); the pole rows collapse to a point
      // and their degenerate halves are dropped on import.
      body.indices.insert(body.indices.end(), {a, b, d, a, d, c});
    }
  }
  body.face_colors.assign(body.indices.size(), 0.f);
  for (size_t t = 0; t < body.face_count(); ++t) {
    body.face_colors[3 * t] = 0.30f, body.face_colors[3 * t + 1] = 0.22f, body.face_colors[3 * t + 2] = 0.15f;
  }

  out.patch_count = s.rings * s.segments;
  out.group_names = {"fur", "belly"};
  stochastic::Aggregate& a = out.curves;
  a.curve_basis = stochastic::CurveBasis::bezier;
  a.group_count = 2;
  out.patch_of_element.reserve(s.hairs);
  Random random(s.seed);
  const stochastic::Color brown{0.36f, 0.24f, 0.13f}, cream{0.70f, 0.62f, 0.50f};
  std::vector<float> points;
  while (a.element_count() < s.hairs) {
    // Uniform on the sphere, then stretched onto the ellipsoid: the density varies by less than
    // the ellipsoid's aspect, which fur does too.
    const double z = random.uniform(-1, 1), phi = random.uniform(0, 2 * M_PI);
    const double rho = std::sqrt(std::max(0.0, 1 - z * z));
    const Vec3f unit{static_cast<float>(rho * std::cos(phi)), static_cast<float>(rho * std::sin(phi)),
                     static_cast<float>(z)};
    const Vec3f root{radii[0] * unit[0], lift + radii[1] * unit[1], radii[2] * unit[2]};
    if (root[1] < 0.05f * radii[1]) continue;  // nothing grows where it rests on the ground
    const Vec3f normal = normalize(Vec3f{unit[0] / radii[0], unit[1] / radii[1], unit[2] / radii[2]});
    // Hairs leave the skin along the normal, swept back toward the tail, and droop.
    const float length = s.hair_length * static_cast<float>(random.uniform(0.7, 1.3));
    const Vec3f sweep{0.f, 0.f, 0.7f};
    const Vec3f velocity = length * normalize(normal + sweep + 0.25f * Vec3f{
        static_cast<float>(random.uniform(-1, 1)), static_cast<float>(random.uniform(-1, 1)),
        static_cast<float>(random.uniform(-1, 1))});
    const Vec3f gravity{0.f, -0.9f * length, 0.f};
    Vec3f c0[4], c1[4];
    ballistic_segment(root, velocity, gravity, 0.f, 0.5f, c0);
    ballistic_segment(root, velocity, gravity, 0.5f, 1.f, c1);
    const float r = 0.5f * s.hair_width * static_cast<float>(random.uniform(0.8, 1.2));
    points.clear();
    const float radius[7] = {r, 0.9f * r, 0.8f * r, 0.65f * r, 0.45f * r, 0.25f * r, 0.05f * r};
    const Vec3f* chain[7] = {&c0[0], &c0[1], &c0[2], &c0[3], &c1[1], &c1[2], &c1[3]};
    for (int k = 0; k < 7; ++k) push_point(points, *chain[k], radius[k]);
    const bool belly = unit[1] < -0.35f;
    stochastic::append_curve_element(a, points.data(), 7, shade(belly ? cream : brown, random, 0.25),
                                     belly ? 1u : 0u);
    // Patch: ring along z (head to tail), segment around.
    const auto ring = std::min(s.rings - 1, static_cast<uint32_t>((1.0 - z) / 2.0 * s.rings));
    const auto around = std::min(s.segments - 1,
                                 static_cast<uint32_t>(phi / (2 * M_PI) * s.segments));
    out.patch_of_element.push_back(ring * s.segments + around);
  }
  return out;
}

}  // namespace thicket::hybrid
