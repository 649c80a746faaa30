#include "hybrid/assets/generators.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "hybrid/assets/card_texture.h"
#include "stochastic/random.h"

namespace thicket::hybrid {
namespace {

using stochastic::Random;

struct V3 {
  float x, y, z;
};
V3 operator+(V3 a, V3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
V3 operator-(V3 a, V3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
V3 operator*(float s, V3 a) { return {s * a.x, s * a.y, s * a.z}; }
float dot(V3 a, V3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
V3 cross(V3 a, V3 b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
V3 normalize(V3 a) {
  const float l = std::sqrt(dot(a, a));
  return l > 0 ? (1.0f / l) * a : V3{0, 1, 0};
}

// A uniformly random unit vector.
V3 random_direction(Random& random) {
  const double z = random.uniform(-1, 1), phi = random.uniform(0, 2 * M_PI);
  const double s = std::sqrt(std::max(0.0, 1 - z * z));
  return {static_cast<float>(s * std::cos(phi)), static_cast<float>(z),
          static_cast<float>(s * std::sin(phi))};
}

void push_vertex(TriangleSoup& soup, V3 p) {
  soup.positions.insert(soup.positions.end(), {p.x, p.y, p.z});
}

}  // namespace

TriangleSoup generate_sagebrush(const SagebrushSettings& s) {
  if (s.leaves == 0 || s.leaves_per_twig == 0 || !(s.height > 0) || !(s.width > 0) ||
      !(s.leaf_length > 0) || !(s.leaf_width > 0)) {
    throw std::invalid_argument("sagebrush: leaves, sizes and leaves_per_twig must be positive");
  }
  Random random(s.seed);
  TriangleSoup soup;
  soup.group_names = {"leaf", "flower"};
  soup.positions.reserve(12 * size_t{s.leaves});
  soup.indices.reserve(6 * size_t{s.leaves});
  soup.face_colors.reserve(6 * size_t{s.leaves});
  soup.face_groups.reserve(2 * size_t{s.leaves});
  const V3 crown_centre{0, 0.55f * s.height, 0};
  const V3 crown_radius{0.5f * s.width, 0.45f * s.height, 0.5f * s.width};
  uint32_t placed = 0;
  while (placed < s.leaves) {
    // A twig starts inside the crown, biased toward its surface (shrubs are leafy outside),
    // and points outward and upward.
    const V3 d = random_direction(random);
    const float rf = static_cast<float>(std::pow(random.uniform(), 0.35));
    const V3 base = crown_centre + V3{rf * crown_radius.x * d.x, rf * crown_radius.y * d.y,
                                      rf * crown_radius.z * d.z};
    if (base.y < 0.05f * s.height) continue;
    const V3 axis = normalize(d + V3{0, 0.8f, 0} + 0.4f * random_direction(random));
    const float twig_length = 0.06f * s.height;
    const bool flower = base.y > 0.7f * s.height && random.uniform() < s.flower_fraction;
    // Each twig has its own tint, and each leaf varies around it: the aggregate has the colour
    // variance whose loss the contrast correction is there to prevent.
    const float twig_shade = static_cast<float>(random.uniform(0.75, 1.25));
    const uint32_t count = std::min(s.leaves_per_twig, s.leaves - placed);
    for (uint32_t i = 0; i < count; ++i, ++placed) {
      const float t = static_cast<float>(random.uniform());
      const V3 at = base + (t * twig_length) * axis + 0.012f * s.height * random_direction(random);
      V3 leaf_axis = normalize(axis + 0.9f * random_direction(random));
      V3 side = normalize(cross(leaf_axis, random_direction(random)));
      const float length = s.leaf_length * static_cast<float>(random.uniform(0.7, 1.3));
      const float half_width = 0.5f * s.leaf_width * (flower ? 1.5f : 1.0f);
      const uint32_t v = static_cast<uint32_t>(soup.vertex_count());
      if (s.cards) {
        // The diamond's bounding rectangle; uv (u across, v along) puts the mask's diamond on
        // the modelled leaf's four corners.
        push_vertex(soup, at + half_width * side);
        push_vertex(soup, at + length * leaf_axis + half_width * side);
        push_vertex(soup, at + length * leaf_axis - half_width * side);
        push_vertex(soup, at - half_width * side);
        const uint32_t tc = static_cast<uint32_t>(soup.texcoords.size() / 2);
        soup.texcoords.insert(soup.texcoords.end(), {1, 0, 1, 1, 0, 1, 0, 0});
        soup.texcoord_indices.insert(soup.texcoord_indices.end(),
                                     {tc, tc + 1, tc + 2, tc, tc + 2, tc + 3});
      } else {
        push_vertex(soup, at);
        push_vertex(soup, at + (0.5f * length) * leaf_axis + half_width * side);
        push_vertex(soup, at + length * leaf_axis);
        push_vertex(soup, at + (0.5f * length) * leaf_axis - half_width * side);
      }
      soup.indices.insert(soup.indices.end(), {v, v + 1, v + 2, v, v + 2, v + 3});
      const float shade = twig_shade * static_cast<float>(random.uniform(0.6, 1.4));
      float rgb[3];
      if (flower) {
        rgb[0] = 0.78f, rgb[1] = 0.62f, rgb[2] = 0.12f;
      } else {
        rgb[0] = 0.20f, rgb[1] = 0.33f, rgb[2] = 0.14f;
      }
      for (float& c : rgb)
        c = std::clamp(c * shade * static_cast<float>(random.uniform(0.9, 1.1)), 0.f, 1.f);
      // A card's face colour multiplies its texture (OBJ's Kd times map_Kd), whose mean is
      // kLeafCardTextureMean: divided by it, the card shows the modelled leaf's colour.
      if (s.cards) {
        for (float& c : rgb) c /= kLeafCardTextureMean;
      }
      for (int f = 0; f < 2; ++f) {
        soup.face_colors.insert(soup.face_colors.end(), rgb, rgb + 3);
        soup.face_groups.push_back(flower ? 1 : 0);
      }
    }
  }
  return soup;
}

namespace {
// Value noise on an integer lattice, smoothly interpolated; deterministic from the seed.
float lattice(uint64_t seed, int64_t i, int64_t j) {
  uint64_t state = seed ^ (static_cast<uint64_t>(i) * 0x9E3779B97F4A7C15ull) ^
                   (static_cast<uint64_t>(j) * 0xC2B2AE3D27D4EB4Full);
  return static_cast<float>(stochastic::splitmix64(state) >> 11) * 0x1.0p-53f * 2.f - 1.f;
}
float value_noise(uint64_t seed, float x, float y) {
  const float fx = std::floor(x), fy = std::floor(y);
  const int64_t i = static_cast<int64_t>(fx), j = static_cast<int64_t>(fy);
  float u = x - fx, v = y - fy;
  u = u * u * (3 - 2 * u), v = v * v * (3 - 2 * v);
  const float a = lattice(seed, i, j), b = lattice(seed, i + 1, j);
  const float c = lattice(seed, i, j + 1), d = lattice(seed, i + 1, j + 1);
  return (a + (b - a) * u) * (1 - v) + (c + (d - c) * u) * v;
}
// Trilinearly interpolated value noise in 3D.
float value_noise(uint64_t seed, float x, float y, float z) {
  const float fz = std::floor(z);
  const int64_t k = static_cast<int64_t>(fz);
  float w = z - fz;
  w = w * w * (3 - 2 * w);
  const float a = value_noise(seed ^ (static_cast<uint64_t>(k) * 0xD6E8FEB86659FD93ull), x, y);
  const float b = value_noise(seed ^ (static_cast<uint64_t>(k + 1) * 0xD6E8FEB86659FD93ull), x, y);
  return a + (b - a) * w;
}
}  // namespace

TriangleSoup generate_terrain(const TerrainSettings& s) {
  if (s.resolution < 2 || s.resolution > 20000 || !(s.size > 0)) {
    throw std::invalid_argument("terrain: resolution must be in [2, 20000] and size positive");
  }
  const uint32_t n = s.resolution;
  TriangleSoup soup;
  soup.positions.reserve(3 * size_t{n} * n);
  std::vector<float> heights(size_t{n} * n);
  for (uint32_t j = 0; j < n; ++j) {
    for (uint32_t i = 0; i < n; ++i) {
      const float x = (static_cast<float>(i) / (n - 1) - 0.5f) * s.size;
      const float z = (static_cast<float>(j) / (n - 1) - 0.5f) * s.size;
      float h = 0, amplitude = 1, frequency = 4.0f / s.size;
      for (int octave = 0; octave < 6; ++octave) {
        h += amplitude * value_noise(s.seed + octave, x * frequency, z * frequency);
        amplitude *= 0.5f, frequency *= 2.03f;
      }
      const float r = std::sqrt(x * x + z * z) / std::max(s.flat_radius, 1e-6f);
      const float flatten = r >= 1 ? 1.f : r * r * (3 - 2 * r);
      heights[size_t{j} * n + i] = s.height * h * flatten;
      push_vertex(soup, {x, heights[size_t{j} * n + i], z});
    }
  }
  soup.indices.reserve(6 * size_t{n - 1} * (n - 1));
  soup.face_colors.reserve(6 * size_t{n - 1} * (n - 1));
  for (uint32_t j = 0; j + 1 < n; ++j) {
    for (uint32_t i = 0; i + 1 < n; ++i) {
      const uint32_t v = j * n + i;
      // Counter-clockwise seen from above (+y), so normals point up.
      const uint32_t tris[2][3] = {{v, v + n, v + 1}, {v + 1, v + n, v + n + 1}};
      for (const auto& t : tris) {
        soup.indices.insert(soup.indices.end(), {t[0], t[1], t[2]});
        const float h =
            (heights[t[0]] + heights[t[1]] + heights[t[2]]) / (3 * std::max(s.height, 1e-6f));
        const float g = std::clamp(0.5f + 0.5f * h, 0.f, 1.f);
        soup.face_colors.insert(soup.face_colors.end(),
                                {0.36f - 0.12f * g, 0.30f + 0.04f * g, 0.20f - 0.06f * g});
      }
    }
  }
  return soup;
}

TriangleSoup generate_rock(const RockSettings& s) {
  if (s.segments < 3 || s.rings < 2 || s.segments > 20000 || s.rings > 20000 || !(s.radius > 0)) {
    throw std::invalid_argument("rock: segments in [3, 20000], rings in [2, 20000], radius > 0");
  }
  TriangleSoup soup;
  // Vertex rows from the north pole (ring 0) to the south pole (ring `rings`); the poles are
  // single vertices so the mesh is closed and manifold.
  auto displaced = [&](float theta, float phi) {
    const V3 n{std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi)};
    float h = 0, amplitude = 1, frequency = 1.6f;
    for (int octave = 0; octave < 5; ++octave) {
      h += amplitude * value_noise(s.seed + 17 * octave, n.x * frequency + 11.f,
                                   n.y * frequency + 23.f, n.z * frequency + 37.f);
      amplitude *= 0.5f, frequency *= 2.1f;
    }
    V3 p = (s.radius * (1 + s.roughness * 0.6f * h)) * n;
    p.y = std::max(p.y, -0.6f * s.radius);  // a flat base to rest on
    return p;
  };
  push_vertex(soup, displaced(0, 0));
  for (uint32_t r = 1; r < s.rings; ++r) {
    const float theta = static_cast<float>(M_PI) * r / s.rings;
    for (uint32_t k = 0; k < s.segments; ++k) {
      push_vertex(soup, displaced(theta, 2 * static_cast<float>(M_PI) * k / s.segments));
    }
  }
  push_vertex(soup, displaced(static_cast<float>(M_PI), 0));
  const uint32_t south = static_cast<uint32_t>(soup.vertex_count() - 1);
  auto ring_vertex = [&](uint32_t r, uint32_t k) {
    return 1 + (r - 1) * s.segments + k % s.segments;
  };
  for (uint32_t k = 0; k < s.segments; ++k) {
    soup.indices.insert(soup.indices.end(), {0, ring_vertex(1, k + 1), ring_vertex(1, k)});
  }
  for (uint32_t r = 1; r + 1 < s.rings; ++r) {
    for (uint32_t k = 0; k < s.segments; ++k) {
      const uint32_t a = ring_vertex(r, k), b = ring_vertex(r, k + 1);
      const uint32_t c = ring_vertex(r + 1, k), d = ring_vertex(r + 1, k + 1);
      soup.indices.insert(soup.indices.end(), {a, b, c, b, d, c});
    }
  }
  for (uint32_t k = 0; k < s.segments; ++k) {
    soup.indices.insert(soup.indices.end(),
                        {south, ring_vertex(s.rings - 1, k), ring_vertex(s.rings - 1, k + 1)});
  }
  // Lichen-like variation, so the decimated rock's colours are worth carrying.
  for (size_t f = 0; f < soup.face_count(); ++f) {
    const float* p = &soup.positions[3 * size_t{soup.indices[3 * f]}];
    const float v =
        0.85f + 0.3f * (0.5f + 0.5f * value_noise(s.seed + 99, 6 * p[0], 6 * p[1], 6 * p[2]));
    soup.face_colors.insert(soup.face_colors.end(),
                            {s.color[0] * v, s.color[1] * v, s.color[2] * std::min(v, 1.f)});
  }
  return soup;
}

}  // namespace thicket::hybrid
