// The Embree 3 tracer: one device and one scene per render() call, single rays (rtcIntersect1 /
// rtcOccluded1) traced tile by tile. The per-sample work lives in trace_sample() so that packet or
// stream tracing can replace it later without touching sampling, accumulation or tiling.
//
// Determinism: every random number is a hash of (seed, pixel x, pixel y, sample index,
// dimension), never drawn from a shared generator, and each pixel accumulates its samples in a
// fixed order, so the image is bit-identical for any thread count and tile order.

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
#include <limits>
#include <mutex>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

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

// Secondary rays start this far (relative to the magnitude of the hit point plus the hit
// distance, which bounds the float error of the hit point) along the normal facing the ray, so a
// surface never shadows itself. 1e-4 is ~1000x the single-precision error of the hit point.
constexpr float kRayOffset = 1e-4f;

// ---- random numbers ------------------------------------------------------------------------

// splitmix64's finaliser (Steele, Lea, Flood 2014): a bijective 64-bit mix with full avalanche.
inline uint64_t mix64(uint64_t z) {
  z += 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// The per-pixel random stream: a uniform number in [0, 1) for one (sample, dimension).
class PixelRandom {
 public:
  PixelRandom(uint64_t seed, uint32_t x, uint32_t y)
      : key_(mix64(mix64(seed) ^ ((uint64_t{x} << 32) | y))) {}
  float uniform(uint32_t sample, uint32_t dimension) const {
    const uint64_t h = mix64(key_ ^ mix64((uint64_t{sample} << 32) | dimension));
    return static_cast<float>(h >> 40) * 0x1p-24f;  // 24 bits: exactly representable, < 1
  }

 private:
  uint64_t key_;
};

// Random dimensions of one camera sample.
constexpr uint32_t kDimJitterX = 0, kDimJitterY = 1, kDimSkyFirst = 2;  // sky ray k: 2+2k, 3+2k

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

// Owns the device and scene; releases them in the right order on every exit path.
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
  size_t peak_bytes() const {
    return static_cast<size_t>(std::max<int64_t>(0, monitor_.peak_bytes));
  }

 private:
  DeviceMonitor monitor_;
  RTCDevice device_ = nullptr;
  RTCScene scene_ = nullptr;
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

bool finite3(const Vec3f& v) {
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}

void validate(const Scene& scene, const PinholeCamera& camera, const Lighting& lighting,
              const RenderSettings& settings) {
  auto fail = [](const std::string& message) { throw std::invalid_argument("render: " + message); };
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
  if (!finite3(lighting.sun_direction) || detail::length(lighting.sun_direction) == 0.f) {
    fail("lighting sun_direction must be finite and non-zero");
  }
  for (size_t i = 0; i < scene.meshes.size(); ++i) {
    const TriangleMesh& m = scene.meshes[i];
    const std::string name = "mesh " + std::to_string(i) + ": ";
    if (m.positions.size() % 3 != 0) fail(name + "positions.size() is not a multiple of 3");
    if (m.indices.size() % 3 != 0) fail(name + "indices.size() is not a multiple of 3");
    const size_t vertices = m.positions.size() / 3;
    if (vertices > std::numeric_limits<uint32_t>::max()) fail(name + "too many vertices");
    if (!m.face_colors.empty() && m.face_colors.size() != m.indices.size()) {
      fail(name + "face_colors must hold 3 floats per triangle");
    }
    if (!m.vertex_colors.empty() && m.vertex_colors.size() != m.positions.size()) {
      fail(name + "vertex_colors must hold 3 floats per vertex");
    }
    for (size_t k = 0; k < m.indices.size(); ++k) {
      if (m.indices[k] >= vertices) {
        fail(name + "index " + std::to_string(k) + " = " + std::to_string(m.indices[k]) +
             " is out of range (" + std::to_string(vertices) + " vertices)");
      }
    }
  }
}

// ---- scene build ---------------------------------------------------------------------------

struct BuildResult {
  size_t geometry_bytes = 0, copied_bytes = 0, triangles = 0;
};

BuildResult build_scene(EmbreeContext& embree, const Scene& scene) {
  BuildResult result;
  embree.scene() = rtcNewScene(embree.device());
  embree.check("rtcNewScene");
  RTCScene rtc_scene = embree.scene();
  // Robust: watertight traversal, so meshes that tile the view leave no cracks on shared edges.
  rtcSetSceneFlags(rtc_scene, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(rtc_scene, RTC_BUILD_QUALITY_MEDIUM);
  for (size_t i = 0; i < scene.meshes.size(); ++i) {
    const TriangleMesh& mesh = scene.meshes[i];
    if (mesh.triangle_count() == 0) continue;  // geometry id i stays free
    const size_t vertices = mesh.positions.size() / 3;
    RTCGeometry geometry = rtcNewGeometry(embree.device(), RTC_GEOMETRY_TYPE_TRIANGLE);
    embree.check("rtcNewGeometry");
    const size_t vertex_bytes = mesh.positions.size() * sizeof(float);
    if (mesh.positions.capacity() > mesh.positions.size()) {
      // The spare capacity makes the 16-byte read of the last vertex stay inside the allocation.
      rtcSetSharedGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                 mesh.positions.data(), 0, 3 * sizeof(float), vertices);
    } else {
      void* copy = rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                           3 * sizeof(float), vertices);
      if (copy) std::memcpy(copy, mesh.positions.data(), vertex_bytes);
      result.copied_bytes += vertex_bytes;
    }
    rtcSetSharedGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                               mesh.indices.data(), 0, 3 * sizeof(uint32_t), mesh.triangle_count());
    rtcSetGeometryBuildQuality(geometry, RTC_BUILD_QUALITY_MEDIUM);
    rtcCommitGeometry(geometry);
    rtcAttachGeometryByID(rtc_scene, geometry, static_cast<unsigned>(i));
    rtcReleaseGeometry(geometry);  // the scene holds the reference now
    embree.check("creating the geometry of mesh " + std::to_string(i));
    result.geometry_bytes += vertex_bytes + mesh.indices.size() * sizeof(uint32_t);
    result.triangles += mesh.triangle_count();
  }
  rtcCommitScene(rtc_scene);
  embree.check("rtcCommitScene");
  return result;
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

struct Tracer {
  RTCScene scene;
  const Scene* meshes;
  Vec3f sun_l;  // unit, towards the sun
  Lighting lighting;
  RenderSettings settings;
};

bool occluded(const Tracer& tracer, const Vec3f& origin, const Vec3f& direction) {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRay ray;
  ray.org_x = origin[0];
  ray.org_y = origin[1];
  ray.org_z = origin[2];
  ray.tnear = 0.f;
  ray.dir_x = direction[0];
  ray.dir_y = direction[1];
  ray.dir_z = direction[2];
  ray.time = 0.f;
  ray.tfar = kInf;
  ray.mask = 0xFFFFFFFFu;
  ray.id = 0;
  ray.flags = 0;
  rtcOccluded1(tracer.scene, &context, &ray);
  return ray.tfar < 0.f;  // Embree sets tfar to -inf on a hit
}

Vec3f albedo(const TriangleMesh& mesh, unsigned prim, float u, float v) {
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

// What one camera sample contributes to its pixel.
struct SampleResult {
  Vec3f radiance;
  bool hit = false;
  float distance = kInf;
  uint32_t object_id = kNoObject;
  uint64_t rays = 0;
};

SampleResult trace_sample(const Tracer& tracer, const Vec3f& origin, const Vec3f& direction,
                          const PixelRandom& random, uint32_t sample) {
  SampleResult out;
  out.rays = 1;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh;
  rh.ray.org_x = origin[0];
  rh.ray.org_y = origin[1];
  rh.ray.org_z = origin[2];
  rh.ray.tnear = 0.f;
  rh.ray.dir_x = direction[0];
  rh.ray.dir_y = direction[1];
  rh.ray.dir_z = direction[2];
  rh.ray.time = 0.f;
  rh.ray.tfar = kInf;
  rh.ray.mask = 0xFFFFFFFFu;
  rh.ray.id = 0;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(tracer.scene, &context, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) {
    out.radiance = tracer.lighting.sky_radiance;
    return out;
  }
  const TriangleMesh& mesh = tracer.meshes->meshes[rh.hit.geomID];
  out.hit = true;
  out.distance = rh.ray.tfar;
  out.object_id = mesh.object_id;

  // Two-sided: the normal faces the incoming ray.
  Vec3f n = normalize({rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z});
  if (dot(n, direction) > 0.f) n = -1.f * n;
  const Vec3f rho = albedo(mesh, rh.hit.primID, rh.hit.u, rh.hit.v);
  const Vec3f p = origin + rh.ray.tfar * direction;
  const float scale = std::max({std::fabs(p[0]), std::fabs(p[1]), std::fabs(p[2])}) + rh.ray.tfar;
  const Vec3f p_offset = p + (kRayOffset * scale) * n;

  // Sun: rho/pi * E_sun * max(0, n.l) * V_sun.
  Vec3f sun{0.f, 0.f, 0.f};
  const float cos_sun = dot(n, tracer.sun_l);
  if (cos_sun > 0.f) {
    bool visible = true;
    if (tracer.settings.shadows) {
      visible = !occluded(tracer, p_offset, tracer.sun_l);
      ++out.rays;
    }
    if (visible) sun = (cos_sun / kPi) * tracer.lighting.sun_irradiance;
  }

  // Sky: rho * L_sky * V_sky, V_sky estimated with cosine-weighted rays (the cosine and the pdf
  // cancel, so the estimate is the unoccluded fraction).
  float sky_visibility = 1.f;
  const int sky_samples = tracer.settings.sky_samples;
  if (sky_samples > 0) {
    int unoccluded = 0;
    for (int k = 0; k < sky_samples; ++k) {
      const uint32_t dim = kDimSkyFirst + 2u * static_cast<uint32_t>(k);
      const Vec3f d =
          cosine_direction(n, random.uniform(sample, dim), random.uniform(sample, dim + 1));
      if (!occluded(tracer, p_offset, d)) ++unoccluded;
    }
    out.rays += static_cast<uint64_t>(sky_samples);
    sky_visibility = static_cast<float>(unoccluded) / static_cast<float>(sky_samples);
  }
  for (int c = 0; c < 3; ++c) {
    out.radiance[c] = rho[c] * (sun[c] + tracer.lighting.sky_radiance[c] * sky_visibility);
  }
  return out;
}

// ---- tiles ---------------------------------------------------------------------------------

uint64_t render_tile(const Tracer& tracer, const PinholeCamera& camera, int x0, int y0, int x1,
                     int y1, Image& image) {
  const int n = tracer.settings.samples_per_axis;
  const float inv_n = 1.f / static_cast<float>(n);
  std::vector<std::pair<uint32_t, int>> id_counts;  // (object id, hits) for one pixel
  uint64_t rays = 0;
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) {
      const PixelRandom random(tracer.settings.seed, static_cast<uint32_t>(x),
                               static_cast<uint32_t>(y));
      double rgb[3] = {0, 0, 0};
      double distance_sum = 0;
      int hits = 0;
      id_counts.clear();
      for (int sy = 0; sy < n; ++sy) {
        for (int sx = 0; sx < n; ++sx) {
          const uint32_t sample = static_cast<uint32_t>(sy * n + sx);
          // Stratified jitter: one uniform point in each of the N x N sub-cells.
          const float px = static_cast<float>(x) +
                           (static_cast<float>(sx) + random.uniform(sample, kDimJitterX)) * inv_n;
          const float py = static_cast<float>(y) +
                           (static_cast<float>(sy) + random.uniform(sample, kDimJitterY)) * inv_n;
          Vec3f origin, direction;
          camera.generate_ray(px, py, origin, direction);
          const SampleResult s = trace_sample(tracer, origin, direction, random, sample);
          rays += s.rays;
          for (int c = 0; c < 3; ++c) rgb[c] += s.radiance[c];
          if (s.hit) {
            ++hits;
            distance_sum += s.distance;
            auto it = std::find_if(id_counts.begin(), id_counts.end(),
                                   [&](const auto& e) { return e.first == s.object_id; });
            if (it == id_counts.end()) {
              id_counts.emplace_back(s.object_id, 1);
            } else {
              ++it->second;
            }
          }
        }
      }
      const size_t pixel = static_cast<size_t>(y) * static_cast<size_t>(camera.width) + x;
      const double inv_samples = 1.0 / (static_cast<double>(n) * n);
      for (int c = 0; c < 3; ++c)
        image.rgb[3 * pixel + c] = static_cast<float>(rgb[c] * inv_samples);
      image.alpha[pixel] = static_cast<float>(hits * inv_samples);
      image.depth[pixel] = hits > 0 ? static_cast<float>(distance_sum / hits) : kInf;
      uint32_t best_id = kNoObject;
      int best_count = 0;
      for (const auto& [id, count] : id_counts) {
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

}  // namespace

Image render(const Scene& scene, const PinholeCamera& camera, const Lighting& lighting,
             const RenderSettings& settings, RenderStats* stats) {
  validate(scene, camera, lighting, settings);

  Image image;
  image.width = camera.width;
  image.height = camera.height;
  const size_t pixels = static_cast<size_t>(camera.width) * static_cast<size_t>(camera.height);
  image.rgb.assign(3 * pixels, 0.f);
  image.alpha.assign(pixels, 0.f);
  image.depth.assign(pixels, kInf);
  image.object_id.assign(pixels, kNoObject);

  tbb::task_arena arena(settings.threads > 0 ? settings.threads : tbb::task_arena::automatic);
  RenderStats local;
  arena.execute([&] {
    FlushDenormalsScope denormals;  // this thread builds the BVH and also runs tiles
    const auto build_start = std::chrono::steady_clock::now();
    EmbreeContext embree;
    const BuildResult built = build_scene(embree, scene);
    local.build_seconds = seconds_since(build_start);
    local.geometry_bytes = built.geometry_bytes;
    local.copied_geometry_bytes = built.copied_bytes;
    local.triangles = built.triangles;

    const Tracer tracer{embree.scene(), &scene, normalize(lighting.sun_direction), lighting,
                        settings};
    const int ts = settings.tile_size;
    const int tiles_x = (camera.width + ts - 1) / ts;
    const int tiles_y = (camera.height + ts - 1) / ts;
    std::atomic<uint64_t> rays{0};
    const auto trace_start = std::chrono::steady_clock::now();
    tbb::parallel_for(tbb::blocked_range<int>(0, tiles_x * tiles_y), [&](const auto& range) {
      FlushDenormalsScope tile_denormals;
      for (int t = range.begin(); t != range.end(); ++t) {
        const int x0 = (t % tiles_x) * ts, y0 = (t / tiles_x) * ts;
        rays += render_tile(tracer, camera, x0, y0, std::min(x0 + ts, camera.width),
                            std::min(y0 + ts, camera.height), image);
      }
    });
    local.trace_seconds = seconds_since(trace_start);
    embree.check("tracing");
    local.rays = rays.load();
    local.rays_per_second = local.trace_seconds > 0 ? local.rays / local.trace_seconds : 0;
    local.embree_peak_bytes = embree.peak_bytes();
  });
  if (stats) *stats = local;
  return image;
}

}  // namespace thicket::render
