// The checks on render()'s arguments (see scene_validation.h).
#include "render/scene_validation.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "render/vec_math.h"

namespace thicket::render::detail {
namespace {

[[noreturn]] void fail(const std::string& message) {
  throw std::invalid_argument("render: " + message);
}

bool finite3(const Vec3f& v) {
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}

bool all_finite(const std::vector<float>& values) {
  return std::all_of(values.begin(), values.end(), [](float v) { return std::isfinite(v); });
}

// Checks the parts every kind of geometry shares; returns the vertex count.
size_t check_vertices(const std::string& name, const std::vector<float>& positions,
                      const std::vector<float>& positions_end, float lambda) {
  if (positions.size() % 3 != 0) fail(name + "positions.size() is not a multiple of 3");
  const size_t vertices = positions.size() / 3;
  if (vertices > std::numeric_limits<uint32_t>::max()) fail(name + "too many vertices");
  if (!positions_end.empty() && positions_end.size() != positions.size()) {
    fail(name + "positions_end must be empty or hold as many floats as positions");
  }
  if (!std::isfinite(lambda)) fail(name + "lambda must be finite");
  return vertices;
}

// Vertex normals (smooth shading): empty, or 3 finite floats per vertex; their time-1 copy only
// beside them and beside positions_end.
void check_normals(const std::string& name, const std::vector<float>& positions,
                   const std::vector<float>& positions_end, const std::vector<float>& normals,
                   const std::vector<float>& normals_end) {
  if (!normals.empty() && normals.size() != positions.size()) {
    fail(name + "vertex_normals must be empty or hold 3 floats per vertex");
  }
  if (!normals_end.empty() && (normals_end.size() != normals.size() || positions_end.empty())) {
    fail(name + "vertex_normals_end needs vertex_normals and positions_end, 3 floats per vertex");
  }
  if (!all_finite(normals) || !all_finite(normals_end)) {
    fail(name + "vertex_normals must be finite");
  }
}

void check_visibility(const std::string& name, const RayVisibility& v) {
  if (!(v.secondary_begin >= 0.f && v.secondary_begin <= v.secondary_end && v.secondary_end <= 1.f)) {
    fail(name + "visibility needs 0 <= secondary_begin <= secondary_end <= 1");
  }
}

// A textured mesh needs its texture coordinates, 2 finite floats per vertex.
void check_texture(const std::string& name, const SurfaceTexture& texture,
                   const std::vector<float>& texcoords, size_t vertices,
                   const std::vector<float>& face_offsets, size_t faces) {
  if (!face_offsets.empty() && (face_offsets.size() != 3 * faces || !all_finite(face_offsets))) {
    fail(name + "face_offsets must be empty or hold 3 finite floats per face");
  }
  if (texture.empty()) return;
  if (texcoords.size() != 2 * vertices) {
    fail(name + "a textured mesh needs texcoords, 2 floats per vertex");
  }
  if (!all_finite(texcoords)) fail(name + "texcoords must be finite");
  if (!texture.alpha.empty() && !(texture.alpha_cutoff > 0.f && texture.alpha_cutoff <= 1.f)) {
    fail(name + "texture alpha_cutoff must be in (0, 1]");
  }
}

void check_indices(const std::string& name, const std::vector<uint32_t>& indices, size_t vertices,
                   uint32_t reach) {
  for (size_t k = 0; k < indices.size(); ++k) {
    // indices[k] + reach must be < vertices (reach = 3 for a Bezier segment's first point).
    if (indices[k] >= vertices || vertices - indices[k] <= reach) {
      fail(name + "index " + std::to_string(k) + " = " + std::to_string(indices[k]) +
           " is out of range (" + std::to_string(vertices) + " vertices)");
    }
  }
}

void validate(const TriangleMesh& m, const std::string& name) {
  const size_t vertices = check_vertices(name, m.positions, m.positions_end, m.lambda);
  if (m.indices.size() % 3 != 0) fail(name + "indices.size() is not a multiple of 3");
  if (!m.face_colors.empty() && m.face_colors.size() != m.indices.size()) {
    fail(name + "face_colors must hold 3 floats per triangle");
  }
  if (!m.vertex_colors.empty() && m.vertex_colors.size() != m.positions.size()) {
    fail(name + "vertex_colors must hold 3 floats per vertex");
  }
  check_normals(name, m.positions, m.positions_end, m.vertex_normals, m.vertex_normals_end);
  check_indices(name, m.indices, vertices, 0);
  check_visibility(name, m.visibility);
  check_texture(name, m.texture, m.texcoords, vertices, m.face_offsets, m.triangle_count());
}

void validate(const QuadMesh& m, const std::string& name) {
  const size_t vertices = check_vertices(name, m.positions, m.positions_end, m.lambda);
  if (m.indices.size() % 4 != 0) fail(name + "indices.size() is not a multiple of 4");
  if (!m.face_colors.empty() && m.face_colors.size() != 3 * m.quad_count()) {
    fail(name + "face_colors must hold 3 floats per quad");
  }
  check_normals(name, m.positions, m.positions_end, m.vertex_normals, m.vertex_normals_end);
  check_indices(name, m.indices, vertices, 0);
  check_visibility(name, m.visibility);
  check_texture(name, m.texture, m.texcoords, vertices, m.face_offsets, m.quad_count());
}

void validate(const CurveSet& c, const std::string& name) {
  if (c.points.size() % 4 != 0) fail(name + "points.size() is not a multiple of 4");
  const size_t vertices = c.point_count();
  if (vertices > std::numeric_limits<uint32_t>::max()) fail(name + "too many control points");
  if (!c.points_end.empty() && c.points_end.size() != c.points.size()) {
    fail(name + "points_end must be empty or hold as many floats as points");
  }
  if (!std::isfinite(c.lambda)) fail(name + "lambda must be finite");
  check_visibility(name, c.visibility);
  for (const std::vector<float>* points : {&c.points, &c.points_end}) {
    for (size_t k = 3; k < points->size(); k += 4) {
      const float r = (*points)[k];
      if (!(r >= 0.f) || !std::isfinite(r)) fail(name + "radii must be finite and >= 0");
    }
  }
  if (!c.segment_colors.empty() && c.segment_colors.size() != 3 * c.segment_count()) {
    fail(name + "segment_colors must hold 3 floats per segment");
  }
  if (!all_finite(c.points) || !all_finite(c.points_end)) {
    fail(name + "points must be finite");  // Embree's curve bounds turn NaN into a bad BVH
  }
  check_indices(name, c.indices, vertices, c.basis == CurveBasis::kBezier ? 3u : 1u);
}

template <class Geometry>
void validate_all(const std::vector<Geometry>& items, const std::string& prefix, const char* kind) {
  for (size_t i = 0; i < items.size(); ++i) {
    validate(items[i], prefix + kind + " " + std::to_string(i) + ": ");
  }
}

}  // namespace

void validate(const Scene& scene, const ThinLensCamera& lens, const Lighting& lighting,
              const RenderSettings& settings) {
  const PinholeCamera& camera = lens.pinhole;
  if (settings.samples_per_axis < 1) fail("samples_per_axis must be >= 1");
  if (settings.tile_size < 1) fail("tile_size must be >= 1");
  if (settings.sky_samples < 0) fail("sky_samples must be >= 0");
  if (settings.threads < 0) fail("threads must be >= 0 (0 = all cores)");
  if (camera.width < 1 || camera.height < 1) fail("camera width and height must be >= 1");
  const PixelRegion& r = settings.region;
  if (!r.empty() && (r.x0 < 0 || r.y0 < 0 || r.x1 > camera.width || r.y1 > camera.height)) {
    fail("region must lie inside the camera's frame");
  }
  if (!(camera.vertical_fov_degrees > 0.f && camera.vertical_fov_degrees < 180.f)) {
    fail("camera vertical_fov_degrees must be in (0, 180)");
  }
  if (!finite3(camera.eye) || !finite3(camera.look_at) || !finite3(camera.up) ||
      detail::length(camera.look_at - camera.eye) == 0.f || detail::length(camera.up) == 0.f) {
    fail("camera eye, look_at and up must be finite, with eye != look_at and up != 0");
  }
  if (!(lens.lens_radius >= 0.f) || !std::isfinite(lens.lens_radius)) {
    fail("camera lens_radius must be finite and >= 0");
  }
  if (!(lens.focus_distance >= 0.f) || !std::isfinite(lens.focus_distance)) {
    fail("camera focus_distance must be finite and >= 0 (0 = the depth of look_at)");
  }
  if (lens.lens_radius > 0.f && !(lens.focus() > 0.f)) {
    fail("camera focus distance must be > 0 (look_at behind the eye?)");
  }
  if (!(lens.shutter_open >= 0.f && lens.shutter_open <= lens.shutter_close &&
        lens.shutter_close <= 1.f)) {
    fail("camera shutter must satisfy 0 <= shutter_open <= shutter_close <= 1");
  }
  if (!finite3(lens.velocity)) fail("camera velocity must be finite");
  if (!finite3(lighting.sun_direction) || detail::length(lighting.sun_direction) == 0.f) {
    fail("lighting sun_direction must be finite and non-zero");
  }
  validate_all(scene.meshes, "", "mesh");
  validate_all(scene.quads, "", "quad mesh");
  validate_all(scene.curves, "", "curve set");
  for (size_t p = 0; p < scene.prototypes.size(); ++p) {
    const std::string prefix = "prototype " + std::to_string(p) + ", ";
    validate_all(scene.prototypes[p].meshes, prefix, "mesh");
    validate_all(scene.prototypes[p].quads, prefix, "quad mesh");
    validate_all(scene.prototypes[p].curves, prefix, "curve set");
  }
  for (size_t i = 0; i < scene.instances.size(); ++i) {
    const Instance& inst = scene.instances[i];
    const std::string name = "instance " + std::to_string(i) + ": ";
    if (inst.prototype >= scene.prototypes.size()) {
      fail(name + "prototype " + std::to_string(inst.prototype) + " is out of range (" +
           std::to_string(scene.prototypes.size()) + " prototypes)");
    }
    auto finite12 = [](const Transform3x4& t) {
      return std::all_of(t.begin(), t.end(), [](float v) { return std::isfinite(v); });
    };
    if (!finite12(inst.transform) || (inst.transform_end && !finite12(*inst.transform_end))) {
      fail(name + "transforms must be finite");
    }
  }
}

}  // namespace thicket::render::detail
