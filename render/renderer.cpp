// The Embree 3 tracer: one device per render() call, one Embree scene for the top level and one per
// prototype that an instance uses (two-level instancing), traced pixel by pixel in packets of up to
// 16 rays (rtcIntersect16 / rtcOccluded16): a pixel's camera rays, then its shadow rays, then each
// round of its sky rays.
//
// Why packets of one pixel: a pixel's camera samples are the most coherent rays there are (Embree
// traverses them together, 2-4x faster than single rays on large meshes), and the packet's content
// depends only on the pixel, never on the tile size or thread, so the image stays bit-identical
// for any tiling and thread count. Rays with depth of field or motion blur, and secondary rays,
// gain less from packets but lose nothing.
//
// Determinism: every random number is a hash of (seed, pixel x, pixel y, sample index,
// dimension) (sampling.h), and each pixel accumulates its samples in a fixed order.

#include "render/renderer.h"

#include <embree3/rtcore.h>
#include <pmmintrin.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <xmmintrin.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <ctime>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "render/progress.h"
#include "render/sampling.h"
#include "render/vec_math.h"

namespace thicket::render {
namespace {

using detail::cross;
using detail::dot;
using detail::normalize;
using detail::operator+;
using detail::operator-;
using detail::operator*;

constexpr float kPi = 3.14159265358979323846f;
constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr int kPacket = 16;  // rays per Embree packet (RTCRayHit16)

// Secondary rays start this far (relative to the magnitude of the hit point plus the hit
// distance, which bounds the float error of the hit point) along the normal facing the ray, so a
// surface never shadows itself. 1e-4 is ~1000x the single-precision error of the hit point.
constexpr float kRayOffset = 1e-4f;

// A curve is thick: a secondary ray leaving its surface can cross the same ribbon or tube again
// within its width (a flat ribbon turns to face every ray, so the new ray meets it at once).
// Secondary rays from a curve hit skip this many radii of the curve before they count hits.
constexpr float kCurveSkipRadii = 4.f;

// ---- Embree plumbing -----------------------------------------------------------------------

// State shared with Embree's callbacks. The error callback may run on any build thread.
struct DeviceMonitor {
  std::mutex mutex;
  std::string first_error;
  std::atomic<int64_t> current_bytes{0};
  std::atomic<int64_t> peak_bytes{0};
};

void on_embree_error(void* user, RTCError code, const char* message) {
  auto* monitor = static_cast<DeviceMonitor*>(user);
  std::lock_guard<std::mutex> lock(monitor->mutex);
  if (monitor->first_error.empty()) {
    monitor->first_error = "Embree error " + std::to_string(static_cast<int>(code)) + ": " +
                           (message ? message : "(no message)");
  }
}

bool on_embree_memory(void* user, ssize_t bytes, bool /*post*/) {
  auto* monitor = static_cast<DeviceMonitor*>(user);
  const int64_t now = monitor->current_bytes.fetch_add(bytes) + bytes;
  int64_t peak = monitor->peak_bytes.load();
  while (now > peak && !monitor->peak_bytes.compare_exchange_weak(peak, now)) {
  }
  return true;  // never refuse an allocation
}

// Owns the device and scenes; releases them in the right order on every exit path.
class EmbreeContext {
 public:
  EmbreeContext() {
    device_ = rtcNewDevice("verbose=0");
    if (!device_) {
      throw std::runtime_error("render: rtcNewDevice failed (Embree error " +
                               std::to_string(static_cast<int>(rtcGetDeviceError(nullptr))) + ")");
    }
    rtcSetDeviceErrorFunction(device_, on_embree_error, &monitor_);
    rtcSetDeviceMemoryMonitorFunction(device_, on_embree_memory, &monitor_);
  }
  ~EmbreeContext() {
    if (scene_) rtcReleaseScene(scene_);
    for (RTCScene s : prototypes_) {
      if (s) rtcReleaseScene(s);
    }
    rtcReleaseDevice(device_);
  }
  EmbreeContext(const EmbreeContext&) = delete;
  EmbreeContext& operator=(const EmbreeContext&) = delete;

  // Throws if any Embree call since the last check reported an error.
  void check(const std::string& what) {
    std::lock_guard<std::mutex> lock(monitor_.mutex);
    if (!monitor_.first_error.empty()) {
      throw std::runtime_error("render: " + what + ": " + monitor_.first_error);
    }
  }

  RTCDevice device() const { return device_; }
  RTCScene& scene() { return scene_; }
  std::vector<RTCScene>& prototypes() { return prototypes_; }  // null = unused prototype
  size_t peak_bytes() const {
    return static_cast<size_t>(std::max<int64_t>(0, monitor_.peak_bytes));
  }

 private:
  DeviceMonitor monitor_;
  RTCDevice device_ = nullptr;
  RTCScene scene_ = nullptr;
  std::vector<RTCScene> prototypes_;
};

// Embree wants flush-to-zero and denormals-are-zero in every thread that traces or builds. The
// previous MXCSR is restored so TBB worker threads go back to other work unchanged.
class FlushDenormalsScope {
 public:
  FlushDenormalsScope() : saved_(_mm_getcsr()) {
    _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
    _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
  }
  ~FlushDenormalsScope() { _mm_setcsr(saved_); }
  FlushDenormalsScope(const FlushDenormalsScope&) = delete;
  FlushDenormalsScope& operator=(const FlushDenormalsScope&) = delete;

 private:
  unsigned int saved_;
};

// ---- validation ----------------------------------------------------------------------------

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
  check_indices(name, m.indices, vertices, 0);
}

void validate(const QuadMesh& m, const std::string& name) {
  const size_t vertices = check_vertices(name, m.positions, m.positions_end, m.lambda);
  if (m.indices.size() % 4 != 0) fail(name + "indices.size() is not a multiple of 4");
  if (!m.face_colors.empty() && m.face_colors.size() != 3 * m.quad_count()) {
    fail(name + "face_colors must hold 3 floats per quad");
  }
  check_indices(name, m.indices, vertices, 0);
}

void validate(const CurveSet& c, const std::string& name) {
  const size_t vertices = check_vertices(name, c.positions, c.positions_end, c.lambda);
  if (c.widths.size() != vertices) fail(name + "widths must hold one value per control point");
  for (float w : c.widths) {
    if (!(w >= 0.f) || !std::isfinite(w)) fail(name + "widths must be finite and >= 0");
  }
  if (!c.segment_colors.empty() && c.segment_colors.size() != 3 * c.segment_count()) {
    fail(name + "segment_colors must hold 3 floats per segment");
  }
  if (!all_finite(c.positions) || !all_finite(c.positions_end)) {
    fail(name + "positions must be finite");  // Embree's curve bounds turn NaN into a bad BVH
  }
  check_indices(name, c.indices, vertices, c.basis == CurveBasis::kBezier ? 3u : 1u);
}

template <class Geometry>
void validate_all(const std::vector<Geometry>& items, const std::string& prefix, const char* kind) {
  for (size_t i = 0; i < items.size(); ++i) {
    validate(items[i], prefix + kind + " " + std::to_string(i) + ": ");
  }
}

void validate(const Scene& scene, const ThinLensCamera& lens, const Lighting& lighting,
              const RenderSettings& settings) {
  const PinholeCamera& camera = lens.pinhole;
  if (settings.samples_per_axis < 1) fail("samples_per_axis must be >= 1");
  if (settings.tile_size < 1) fail("tile_size must be >= 1");
  if (settings.sky_samples < 0) fail("sky_samples must be >= 0");
  if (settings.threads < 0) fail("threads must be >= 0 (0 = all cores)");
  if (camera.width < 1 || camera.height < 1) fail("camera width and height must be >= 1");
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

// ---- scene build ---------------------------------------------------------------------------

// What a hit needs to know about the geometry it hit.
struct GeometryRef {
  enum class Kind { kNone, kTriangles, kQuads, kCurves, kInstance } kind = Kind::kNone;
  const TriangleMesh* triangles = nullptr;
  const QuadMesh* quads = nullptr;
  const CurveSet* curves = nullptr;
  const Instance* instance = nullptr;
};

// Geometry of one Embree scene, indexed by geometry id.
using GeometryTable = std::vector<GeometryRef>;

struct BuildResult {
  size_t geometry_bytes = 0, copied_bytes = 0, triangles = 0, quads = 0, curve_segments = 0,
         instances = 0;
};

// Shares a float3 vertex array with Embree, or copies it when it has no spare capacity for
// Embree's 16-byte read of the last vertex (see triangle_mesh.h).
void set_vertices(RTCGeometry geometry, unsigned slot, const std::vector<float>& positions,
                  BuildResult& result) {
  const size_t vertices = positions.size() / 3;
  const size_t bytes = positions.size() * sizeof(float);
  if (positions.capacity() > positions.size()) {
    rtcSetSharedGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, slot, RTC_FORMAT_FLOAT3,
                               positions.data(), 0, 3 * sizeof(float), vertices);
  } else {
    void* copy = rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, slot, RTC_FORMAT_FLOAT3,
                                         3 * sizeof(float), vertices);
    if (copy) std::memcpy(copy, positions.data(), bytes);
    result.copied_bytes += bytes;
  }
  result.geometry_bytes += bytes;
}

void set_motion_vertices(RTCGeometry geometry, const std::vector<float>& positions,
                         const std::vector<float>& positions_end, BuildResult& result) {
  if (!positions_end.empty()) rtcSetGeometryTimeStepCount(geometry, 2);
  set_vertices(geometry, 0, positions, result);
  if (!positions_end.empty()) set_vertices(geometry, 1, positions_end, result);
}

void attach(EmbreeContext& embree, RTCScene scene, RTCGeometry geometry, unsigned id,
            const std::string& name) {
  rtcSetGeometryBuildQuality(geometry, RTC_BUILD_QUALITY_MEDIUM);
  rtcCommitGeometry(geometry);
  rtcAttachGeometryByID(scene, geometry, id);
  rtcReleaseGeometry(geometry);  // the scene holds the reference now
  embree.check("creating the geometry of " + name);
}

RTCGeometry new_geometry(EmbreeContext& embree, RTCGeometryType type) {
  RTCGeometry geometry = rtcNewGeometry(embree.device(), type);
  embree.check("rtcNewGeometry");
  return geometry;
}

void add_triangles(EmbreeContext& embree, RTCScene scene, const TriangleMesh& mesh, unsigned id,
                   BuildResult& result) {
  RTCGeometry geometry = new_geometry(embree, RTC_GEOMETRY_TYPE_TRIANGLE);
  set_motion_vertices(geometry, mesh.positions, mesh.positions_end, result);
  rtcSetSharedGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                             mesh.indices.data(), 0, 3 * sizeof(uint32_t), mesh.triangle_count());
  attach(embree, scene, geometry, id, "mesh " + std::to_string(id));
  result.geometry_bytes += mesh.indices.size() * sizeof(uint32_t);
  result.triangles += mesh.triangle_count();
}

void add_quads(EmbreeContext& embree, RTCScene scene, const QuadMesh& mesh, unsigned id,
               BuildResult& result) {
  RTCGeometry geometry = new_geometry(embree, RTC_GEOMETRY_TYPE_QUAD);
  set_motion_vertices(geometry, mesh.positions, mesh.positions_end, result);
  rtcSetSharedGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT4,
                             mesh.indices.data(), 0, 4 * sizeof(uint32_t), mesh.quad_count());
  attach(embree, scene, geometry, id, "quad mesh at geometry id " + std::to_string(id));
  result.geometry_bytes += mesh.indices.size() * sizeof(uint32_t);
  result.quads += mesh.quad_count();
}

RTCGeometryType curve_type(const CurveSet& c) {
  const bool flat = c.shape == CurveShape::kFlat;
  if (c.basis == CurveBasis::kLinear) {
    // Round linear curves are cones joined by spheres, so a polyline has no gaps at its joints.
    return flat ? RTC_GEOMETRY_TYPE_FLAT_LINEAR_CURVE : RTC_GEOMETRY_TYPE_ROUND_LINEAR_CURVE;
  }
  return flat ? RTC_GEOMETRY_TYPE_FLAT_BEZIER_CURVE : RTC_GEOMETRY_TYPE_ROUND_BEZIER_CURVE;
}

void add_curves(EmbreeContext& embree, RTCScene scene, const CurveSet& curves, unsigned id,
                BuildResult& result) {
  RTCGeometry geometry = new_geometry(embree, curve_type(curves));
  const size_t points = curves.positions.size() / 3;
  const int steps = curves.positions_end.empty() ? 1 : 2;
  if (steps == 2) rtcSetGeometryTimeStepCount(geometry, 2);
  for (int step = 0; step < steps; ++step) {
    const std::vector<float>& p = step == 0 ? curves.positions : curves.positions_end;
    // Embree wants (x, y, z, radius) interleaved: always a copy.
    auto* out = static_cast<float*>(
        rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, static_cast<unsigned>(step),
                                RTC_FORMAT_FLOAT4, 4 * sizeof(float), points));
    if (out) {
      for (size_t i = 0; i < points; ++i) {
        out[4 * i + 0] = p[3 * i + 0];
        out[4 * i + 1] = p[3 * i + 1];
        out[4 * i + 2] = p[3 * i + 2];
        out[4 * i + 3] = 0.5f * curves.widths[i];
      }
    }
    result.copied_bytes += 4 * sizeof(float) * points;
    result.geometry_bytes += 4 * sizeof(float) * points;
  }
  rtcSetSharedGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT,
                             curves.indices.data(), 0, sizeof(uint32_t), curves.segment_count());
  attach(embree, scene, geometry, id, "curve set at geometry id " + std::to_string(id));
  result.geometry_bytes += curves.indices.size() * sizeof(uint32_t);
  result.curve_segments += curves.segment_count();
}

RTCScene new_scene(EmbreeContext& embree) {
  RTCScene scene = rtcNewScene(embree.device());
  embree.check("rtcNewScene");
  // Robust: watertight traversal, so meshes that tile the view leave no cracks on shared edges.
  rtcSetSceneFlags(scene, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(scene, RTC_BUILD_QUALITY_MEDIUM);
  return scene;
}

// Adds meshes, quads and curves with consecutive geometry ids from 0; returns the next free id.
template <class Source>
unsigned add_geometry(EmbreeContext& embree, RTCScene scene, const Source& source,
                      GeometryTable& table, BuildResult& result) {
  unsigned id = 0;
  for (const TriangleMesh& m : source.meshes) {
    GeometryRef ref;
    if (m.triangle_count() > 0) {
      add_triangles(embree, scene, m, id, result);
      ref.kind = GeometryRef::Kind::kTriangles;
      ref.triangles = &m;
    }
    table.push_back(ref);
    ++id;
  }
  for (const QuadMesh& q : source.quads) {
    GeometryRef ref;
    if (q.quad_count() > 0) {
      add_quads(embree, scene, q, id, result);
      ref.kind = GeometryRef::Kind::kQuads;
      ref.quads = &q;
    }
    table.push_back(ref);
    ++id;
  }
  for (const CurveSet& c : source.curves) {
    GeometryRef ref;
    if (c.segment_count() > 0) {
      add_curves(embree, scene, c, id, result);
      ref.kind = GeometryRef::Kind::kCurves;
      ref.curves = &c;
    }
    table.push_back(ref);
    ++id;
  }
  return id;
}

struct BuiltScene {
  GeometryTable top;
  std::vector<GeometryTable> prototypes;  // empty table = prototype not used
  BuildResult result;
};

BuiltScene build_scene(EmbreeContext& embree, const Scene& scene) {
  BuiltScene built;
  BuildResult& result = built.result;
  // Prototypes first, and only those an instance uses: a scene never pays for an unused asset.
  std::vector<bool> used(scene.prototypes.size(), false);
  for (const Instance& inst : scene.instances) used[inst.prototype] = true;
  embree.prototypes().assign(scene.prototypes.size(), nullptr);
  built.prototypes.resize(scene.prototypes.size());
  for (size_t p = 0; p < scene.prototypes.size(); ++p) {
    if (!used[p]) continue;
    RTCScene proto = new_scene(embree);
    embree.prototypes()[p] = proto;
    add_geometry(embree, proto, scene.prototypes[p], built.prototypes[p], result);
    rtcCommitScene(proto);
    embree.check("building prototype " + std::to_string(p));
  }

  embree.scene() = new_scene(embree);
  RTCScene top = embree.scene();
  unsigned id = add_geometry(embree, top, scene, built.top, result);
  for (const Instance& inst : scene.instances) {
    RTCGeometry geometry = new_geometry(embree, RTC_GEOMETRY_TYPE_INSTANCE);
    rtcSetGeometryInstancedScene(geometry, embree.prototypes()[inst.prototype]);
    if (inst.transform_end) {
      rtcSetGeometryTimeStepCount(geometry, 2);
      rtcSetGeometryTransform(geometry, 1, RTC_FORMAT_FLOAT3X4_ROW_MAJOR,
                              inst.transform_end->data());
    }
    rtcSetGeometryTransform(geometry, 0, RTC_FORMAT_FLOAT3X4_ROW_MAJOR, inst.transform.data());
    attach(embree, top, geometry, id, "instance at geometry id " + std::to_string(id));
    GeometryRef ref;
    ref.kind = GeometryRef::Kind::kInstance;
    ref.instance = &inst;
    built.top.push_back(ref);
    ++id;
    ++result.instances;
  }
  rtcCommitScene(top);
  embree.check("rtcCommitScene");
  return built;
}

// ---- shading -------------------------------------------------------------------------------

// An orthonormal basis around unit n (Duff et al. 2017, "Building an Orthonormal Basis,
// Revisited"): branch-free and continuous except at n.z = 0 sign flips.
void orthonormal_basis(const Vec3f& n, Vec3f& t, Vec3f& b) {
  const float sign = std::copysign(1.f, n[2]);
  const float a = -1.f / (sign + n[2]);
  const float c = n[0] * n[1] * a;
  t = {1.f + sign * n[0] * n[0] * a, sign * c, -sign * n[0]};
  b = {c, sign + n[1] * n[1] * a, -n[1]};
}

// Cosine-weighted direction about unit n from two uniforms (Malley's method: uniform disk,
// projected up to the hemisphere), pdf = cos(theta) / pi.
Vec3f cosine_direction(const Vec3f& n, float u1, float u2) {
  const float r = std::sqrt(u1);
  const float phi = 2.f * kPi * u2;
  const float z = std::sqrt(std::max(0.f, 1.f - u1));
  Vec3f t, b;
  orthonormal_basis(n, t, b);
  return r * std::cos(phi) * t + r * std::sin(phi) * b + z * n;
}

Vec3f triangle_albedo(const TriangleMesh& mesh, unsigned prim, float u, float v) {
  if (!mesh.face_colors.empty()) {
    const float* c = &mesh.face_colors[3 * size_t{prim}];
    return {c[0], c[1], c[2]};
  }
  if (!mesh.vertex_colors.empty()) {
    const uint32_t* tri = &mesh.indices[3 * size_t{prim}];
    const float w0 = 1.f - u - v;
    Vec3f c;
    for (int k = 0; k < 3; ++k) {
      c[k] = w0 * mesh.vertex_colors[3 * size_t{tri[0]} + k] +
             u * mesh.vertex_colors[3 * size_t{tri[1]} + k] +
             v * mesh.vertex_colors[3 * size_t{tri[2]} + k];
    }
    return c;
  }
  return mesh.color;
}

Vec3f face_albedo(const std::vector<float>& colors, const Vec3f& fallback, unsigned prim) {
  if (colors.empty()) return fallback;
  const float* c = &colors[3 * size_t{prim}];
  return {c[0], c[1], c[2]};
}

// The instance transform at frame time t, as Embree interpolates it (linearly, entry by entry).
Transform3x4 transform_at(const Instance& inst, float t) {
  if (!inst.transform_end || t == 0.f) return inst.transform;
  Transform3x4 m;
  for (int i = 0; i < 12; ++i) m[i] = (1.f - t) * inst.transform[i] + t * (*inst.transform_end)[i];
  return m;
}

// An object-space normal (Embree reports instance hits' Ng in the prototype's space) to world
// space: the cofactor matrix of the linear part, det(M) M^-T, which needs no division and keeps
// the direction (up to sign, which two-sided shading ignores). With rows r0, r1, r2 of M, the
// rows of det(M) M^-T are r1 x r2, r2 x r0 and r0 x r1.
Vec3f transform_normal(const Transform3x4& m, const Vec3f& n) {
  const Vec3f r0{m[0], m[1], m[2]}, r1{m[4], m[5], m[6]}, r2{m[8], m[9], m[10]};
  return {dot(cross(r1, r2), n), dot(cross(r2, r0), n), dot(cross(r0, r1), n)};
}

// How much the transform scales a curve's radius: the largest stretch of a unit axis (the largest
// column norm of M), exact for rotations with uniform scale, an estimate for shears.
float max_scale(const Transform3x4& m) {
  float s = 0.f;
  for (int c = 0; c < 3; ++c) {
    s = std::max(s, std::sqrt(m[c] * m[c] + m[4 + c] * m[4 + c] + m[8 + c] * m[8 + c]));
  }
  return s;
}

struct Tracer {
  RTCScene scene;
  const BuiltScene* built;
  CameraRays camera;
  Vec3f sun_l;  // unit, towards the sun
  Lighting lighting;
  RenderSettings settings;
  bool secondary_rays;  // shadows or sky rays: hits need a secondary-ray origin
};

// What a camera sample's hit needs for shading and the extra channels.
struct Shading {
  bool hit = false;
  Vec3f n, rho, origin;  // unit normal facing the camera ray; albedo; secondary-ray origin
  float tnear = 0.f;     // secondary rays skip this much (curves), see kCurveSkipRadii
  float distance = kInf;
  uint32_t object_id = kNoObject;
  float lambda = 0.f;
};

Shading shade_hit(const Tracer& tracer, const Vec3f& origin, const Vec3f& direction, float tfar,
                  float time, const Vec3f& ng, unsigned geom_id, unsigned prim_id, unsigned inst_id,
                  float u, float v) {
  Shading s;
  const Instance* inst = nullptr;
  const GeometryRef* ref;
  if (inst_id != RTC_INVALID_GEOMETRY_ID) {
    inst = tracer.built->top[inst_id].instance;
    ref = &tracer.built->prototypes[inst->prototype][geom_id];
  } else {
    ref = &tracer.built->top[geom_id];
  }
  Vec3f n = ng;
  float radius = 0.f;
  uint32_t object_id = 0;
  switch (ref->kind) {
    case GeometryRef::Kind::kTriangles:
      s.rho = triangle_albedo(*ref->triangles, prim_id, u, v);
      object_id = ref->triangles->object_id;
      s.lambda = ref->triangles->lambda;
      break;
    case GeometryRef::Kind::kQuads:
      s.rho = face_albedo(ref->quads->face_colors, ref->quads->color, prim_id);
      object_id = ref->quads->object_id;
      s.lambda = ref->quads->lambda;
      break;
    case GeometryRef::Kind::kCurves: {
      const CurveSet& c = *ref->curves;
      s.rho = face_albedo(c.segment_colors, c.color, prim_id);
      object_id = c.object_id;
      s.lambda = c.lambda;
      const uint32_t first = c.indices[prim_id];
      const uint32_t count = c.basis == CurveBasis::kBezier ? 4u : 2u;
      for (uint32_t k = 0; k < count; ++k) radius = std::max(radius, 0.5f * c.widths[first + k]);
      break;
    }
    case GeometryRef::Kind::kInstance:
    case GeometryRef::Kind::kNone:
      break;  // Embree never reports these as the hit geometry
  }
  if (inst) {
    const Transform3x4 m = transform_at(*inst, time);
    n = transform_normal(m, n);
    radius *= max_scale(m);
    if (inst->object_id != kNoObject) object_id = inst->object_id;
  }
  s.hit = true;
  s.distance = tfar;
  s.object_id = object_id;
  // Two-sided: the normal faces the incoming ray.
  n = normalize(n);
  if (dot(n, direction) > 0.f) n = -1.f * n;
  s.n = n;
  if (tracer.secondary_rays) {  // primary-only renders skip this
    const Vec3f p = origin + tfar * direction;
    const float scale = std::max({std::fabs(p[0]), std::fabs(p[1]), std::fabs(p[2])}) + tfar;
    s.origin = p + (kRayOffset * scale) * n;
    s.tnear = kCurveSkipRadii * radius;
  }
  return s;
}

void set_ray(RTCRay16& r, int k, const Vec3f& origin, const Vec3f& direction, float tnear,
             float time) {
  r.org_x[k] = origin[0];
  r.org_y[k] = origin[1];
  r.org_z[k] = origin[2];
  r.tnear[k] = tnear;
  r.dir_x[k] = direction[0];
  r.dir_y[k] = direction[1];
  r.dir_z[k] = direction[2];
  r.time[k] = time;
  r.tfar[k] = kInf;
  r.mask[k] = 0xFFFFFFFFu;
  r.id[k] = static_cast<unsigned>(k);
  r.flags[k] = 0;
}

// One pixel's running sums, in sample order.
struct PixelSums {
  double rgb[3] = {0, 0, 0};
  double distance = 0, lambda = 0;
  int hits = 0;
  std::vector<std::pair<uint32_t, int>> id_counts;  // (object id, hits)
  void reset() {  // keeps id_counts' capacity: no allocation per pixel
    rgb[0] = rgb[1] = rgb[2] = 0;
    distance = lambda = 0;
    hits = 0;
    id_counts.clear();
  }
};

// Traces samples [first, first + count) of pixel (x, y), count <= kPacket, as packets.
uint64_t trace_packet(const Tracer& tracer, const PixelRandom& random, int x, int y, int first,
                      int count, PixelSums& sums) {
  const int n = tracer.settings.samples_per_axis;
  alignas(64) int valid[kPacket];
  alignas(64) RTCRayHit16 rh;
  Vec3f origins[kPacket], directions[kPacket];
  float times[kPacket];
  for (int k = 0; k < kPacket; ++k) {
    valid[k] = k < count ? -1 : 0;
    if (k >= count) continue;
    const CameraSample cs = camera_sample(random, x, y, first + k, n);
    tracer.camera.generate(cs.px, cs.py, cs.lens_u, cs.lens_v, cs.time_u, origins[k], directions[k],
                           times[k]);
    set_ray(rh.ray, k, origins[k], directions[k], 0.f, times[k]);
    rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
  }
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  if (tracer.camera.coherent()) context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  rtcIntersect16(valid, tracer.scene, &context, &rh);
  uint64_t rays = static_cast<uint64_t>(count);

  Shading hits[kPacket];
  for (int k = 0; k < count; ++k) {
    if (rh.hit.geomID[k] == RTC_INVALID_GEOMETRY_ID) continue;
    hits[k] = shade_hit(tracer, origins[k], directions[k], rh.ray.tfar[k], times[k],
                        {rh.hit.Ng_x[k], rh.hit.Ng_y[k], rh.hit.Ng_z[k]}, rh.hit.geomID[k],
                        rh.hit.primID[k], rh.hit.instID[0][k], rh.hit.u[k], rh.hit.v[k]);
  }

  // Sun: rho/pi * E_sun * max(0, n.l) * V_sun.
  float sun_weight[kPacket] = {};  // max(0, n.l) * V_sun / pi
  alignas(64) RTCRay16 shadow;
  alignas(64) int shadow_valid[kPacket];
  bool any_shadow = false;
  for (int k = 0; k < kPacket; ++k) {
    shadow_valid[k] = 0;
    if (k >= count || !hits[k].hit) continue;
    const float cos_sun = dot(hits[k].n, tracer.sun_l);
    if (!(cos_sun > 0.f)) continue;
    sun_weight[k] = cos_sun / kPi;
    if (tracer.settings.shadows) {
      set_ray(shadow, k, hits[k].origin, tracer.sun_l, hits[k].tnear, times[k]);
      shadow_valid[k] = -1;
      any_shadow = true;
    }
  }
  if (any_shadow) {
    RTCIntersectContext shadow_context;
    rtcInitIntersectContext(&shadow_context);
    rtcOccluded16(shadow_valid, tracer.scene, &shadow_context, &shadow);
    for (int k = 0; k < count; ++k) {
      if (!shadow_valid[k]) continue;
      ++rays;
      if (shadow.tfar[k] < 0.f) sun_weight[k] = 0.f;  // Embree sets tfar to -inf on a hit
    }
  }

  // Sky: rho * L_sky * V_sky, V_sky estimated with cosine-weighted rays (the cosine and the pdf
  // cancel, so the estimate is the unoccluded fraction).
  const int sky_samples = tracer.settings.sky_samples;
  int unoccluded[kPacket] = {};
  for (int round = 0; round < sky_samples; ++round) {
    alignas(64) RTCRay16 sky;
    alignas(64) int sky_valid[kPacket];
    bool any = false;
    const uint32_t dim = kDimSkyFirst + 2u * static_cast<uint32_t>(round);
    for (int k = 0; k < kPacket; ++k) {
      sky_valid[k] = 0;
      if (k >= count || !hits[k].hit) continue;
      const uint32_t sample = static_cast<uint32_t>(first + k);
      const Vec3f d =
          cosine_direction(hits[k].n, random.uniform(sample, dim), random.uniform(sample, dim + 1));
      set_ray(sky, k, hits[k].origin, d, hits[k].tnear, times[k]);
      sky_valid[k] = -1;
      any = true;
    }
    if (!any) break;
    RTCIntersectContext sky_context;
    rtcInitIntersectContext(&sky_context);
    rtcOccluded16(sky_valid, tracer.scene, &sky_context, &sky);
    for (int k = 0; k < count; ++k) {
      if (!sky_valid[k]) continue;
      ++rays;
      if (!(sky.tfar[k] < 0.f)) ++unoccluded[k];
    }
  }

  for (int k = 0; k < count; ++k) {
    const Shading& s = hits[k];
    if (!s.hit) {
      for (int c = 0; c < 3; ++c) sums.rgb[c] += tracer.lighting.sky_radiance[c];
      continue;
    }
    const float sky_visibility =
        sky_samples > 0 ? static_cast<float>(unoccluded[k]) / static_cast<float>(sky_samples) : 1.f;
    for (int c = 0; c < 3; ++c) {
      sums.rgb[c] += s.rho[c] * (sun_weight[k] * tracer.lighting.sun_irradiance[c] +
                                 tracer.lighting.sky_radiance[c] * sky_visibility);
    }
    ++sums.hits;
    sums.distance += s.distance;
    sums.lambda += s.lambda;
    auto it = std::find_if(sums.id_counts.begin(), sums.id_counts.end(),
                           [&](const auto& e) { return e.first == s.object_id; });
    if (it == sums.id_counts.end()) {
      sums.id_counts.emplace_back(s.object_id, 1);
    } else {
      ++it->second;
    }
  }
  return rays;
}

// ---- tiles ---------------------------------------------------------------------------------

uint64_t render_tile(const Tracer& tracer, int x0, int y0, int x1, int y1, Image& image) {
  const int n = tracer.settings.samples_per_axis;
  const int samples = n * n;
  PixelSums sums;
  uint64_t rays = 0;
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) {
      const PixelRandom random(tracer.settings.seed, static_cast<uint32_t>(x),
                               static_cast<uint32_t>(y));
      sums.reset();
      for (int first = 0; first < samples; first += kPacket) {
        rays += trace_packet(tracer, random, x, y, first, std::min(kPacket, samples - first), sums);
      }
      const size_t pixel = static_cast<size_t>(y) * static_cast<size_t>(image.width) + x;
      const double inv_samples = 1.0 / samples;
      for (int c = 0; c < 3; ++c)
        image.rgb[3 * pixel + c] = static_cast<float>(sums.rgb[c] * inv_samples);
      image.alpha[pixel] = static_cast<float>(sums.hits * inv_samples);
      image.depth[pixel] = sums.hits > 0 ? static_cast<float>(sums.distance / sums.hits) : kInf;
      image.lambda[pixel] = sums.hits > 0 ? static_cast<float>(sums.lambda / sums.hits) : 0.f;
      uint32_t best_id = kNoObject;
      int best_count = 0;
      for (const auto& [id, count] : sums.id_counts) {
        if (count > best_count || (count == best_count && id < best_id)) {
          best_id = id;
          best_count = count;
        }
      }
      image.object_id[pixel] = best_id;
    }
  }
  return rays;
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

double process_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

}  // namespace

Image render(const Scene& scene, const PinholeCamera& camera, const Lighting& lighting,
             const RenderSettings& settings, RenderStats* stats) {
  ThinLensCamera lens;
  lens.pinhole = camera;
  return render(scene, lens, lighting, settings, stats);
}

Image render(const Scene& scene, const ThinLensCamera& camera, const Lighting& lighting,
             const RenderSettings& settings, RenderStats* stats) {
  validate(scene, camera, lighting, settings);
  const int width = camera.pinhole.width, height = camera.pinhole.height;

  Image image;
  image.width = width;
  image.height = height;
  const size_t pixels = static_cast<size_t>(width) * static_cast<size_t>(height);
  image.rgb.assign(3 * pixels, 0.f);
  image.alpha.assign(pixels, 0.f);
  image.depth.assign(pixels, kInf);
  image.object_id.assign(pixels, kNoObject);
  image.lambda.assign(pixels, 0.f);

  tbb::task_arena arena(settings.threads > 0 ? settings.threads : tbb::task_arena::automatic);
  RenderStats local;
  arena.execute([&] {
    FlushDenormalsScope denormals;  // this thread builds the BVH and also runs tiles
    const auto build_start = std::chrono::steady_clock::now();
    EmbreeContext embree;
    const BuiltScene built = build_scene(embree, scene);
    local.build_seconds = seconds_since(build_start);
    local.geometry_bytes = built.result.geometry_bytes;
    local.copied_geometry_bytes = built.result.copied_bytes;
    local.triangles = built.result.triangles;
    local.quads = built.result.quads;
    local.curve_segments = built.result.curve_segments;
    local.instances = built.result.instances;

    const bool secondary = settings.shadows || settings.sky_samples > 0;
    const Tracer tracer{
        embree.scene(), &built,   CameraRays(camera), normalize(lighting.sun_direction),
        lighting,       settings, secondary};
    const int ts = settings.tile_size;
    const int tiles_x = (width + ts - 1) / ts;
    const int tiles_y = (height + ts - 1) / ts;
    std::atomic<uint64_t> rays{0};
    detail::ProgressBar progress(static_cast<size_t>(tiles_x) * tiles_y, settings.progress);
    const auto trace_start = std::chrono::steady_clock::now();
    const double cpu_start = process_cpu_seconds();
    tbb::parallel_for(tbb::blocked_range<int>(0, tiles_x * tiles_y), [&](const auto& range) {
      FlushDenormalsScope tile_denormals;
      for (int t = range.begin(); t != range.end(); ++t) {
        const int x0 = (t % tiles_x) * ts, y0 = (t / tiles_x) * ts;
        rays +=
            render_tile(tracer, x0, y0, std::min(x0 + ts, width), std::min(y0 + ts, height), image);
        progress.advance();
      }
    });
    local.trace_seconds = seconds_since(trace_start);
    local.trace_cpu_seconds = process_cpu_seconds() - cpu_start;
    embree.check("tracing");
    local.rays = rays.load();
    local.primary_rays =
        static_cast<uint64_t>(pixels) * settings.samples_per_axis * settings.samples_per_axis;
    local.rays_per_second = local.trace_seconds > 0 ? local.rays / local.trace_seconds : 0;
    local.embree_peak_bytes = embree.peak_bytes();
  });
  if (stats) *stats = local;
  return image;
}

}  // namespace thicket::render
