// Tiny hand-made scenes shared by the render tests.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "render/camera.h"
#include "render/lighting.h"
#include "render/mesh.h"
#include "render/renderer.h"

namespace thicket::render::testing {

// Appends the quad p0 p1 p2 p3 (in order around its boundary) as triangles (p0 p1 p2), (p0 p2 p3).
//   p3 ---- p2
//   |     / |
//   |   /   |
//   | /     |
//   p0 ---- p1
inline void add_quad(TriangleMesh& mesh, const Vec3f& p0, const Vec3f& p1, const Vec3f& p2,
                     const Vec3f& p3) {
  const uint32_t base = static_cast<uint32_t>(mesh.positions.size() / 3);
  for (const Vec3f& p : {p0, p1, p2, p3})
    mesh.positions.insert(mesh.positions.end(), p.begin(), p.end());
  for (uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) mesh.indices.push_back(base + i);
}

// A vertical sun of irradiance pi and no sky: a lit surface of albedo rho has radiance rho, a
// shadowed one 0.
inline Lighting overhead_sun() {
  Lighting lighting;
  lighting.sun_direction = {0.f, 1.f, 0.f};
  const float pi = 3.14159265358979323846f;
  lighting.sun_irradiance = {pi, pi, pi};
  lighting.sky_radiance = {0.f, 0.f, 0.f};
  return lighting;
}

// Settings without sky rays (only the sun's shadow ray per sample), n x n samples per pixel.
inline RenderSettings no_sky(int samples_per_axis) {
  RenderSettings settings;
  settings.sky_samples = 0;
  settings.samples_per_axis = samples_per_axis;
  return settings;
}

// A horizontal square at height y spanning [x0, x1] x [z0, z1].
inline TriangleMesh horizontal_quad(float x0, float x1, float z0, float z1, float y) {
  TriangleMesh mesh;
  add_quad(mesh, {x0, y, z0}, {x1, y, z0}, {x1, y, z1}, {x0, y, z1});
  return mesh;
}

// A camera at height `height` above the origin looking straight down (image up = -z).
inline PinholeCamera looking_down(float height, int size, float fov_degrees) {
  PinholeCamera camera;
  camera.eye = {0.f, height, 0.f};
  camera.look_at = {0.f, 0.f, 0.f};
  camera.up = {0.f, 0.f, -1.f};
  camera.vertical_fov_degrees = fov_degrees;
  camera.width = camera.height = size;
  return camera;
}

// Where the camera ray through image position (px, py) meets the plane y = plane_y.
inline Vec3f on_plane_y(const PinholeCamera& camera, float px, float py, float plane_y) {
  Vec3f o, d;
  camera.generate_ray(px, py, o, d);
  const float t = (plane_y - o[1]) / d[1];
  return {o[0] + t * d[0], plane_y, o[2] + t * d[2]};
}

// Where the camera ray through image position (px, py) meets the plane z = plane_z.
inline Vec3f on_plane_z(const PinholeCamera& camera, float px, float py, float plane_z) {
  Vec3f o, d;
  camera.generate_ray(px, py, o, d);
  const float t = (plane_z - o[2]) / d[2];
  return {o[0] + t * d[0], o[1] + t * d[1], plane_z};
}

}  // namespace thicket::render::testing
