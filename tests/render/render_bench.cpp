// Primary-ray throughput of render() against a bare Embree loop tracing exactly the same rays
// (the same sample pattern, sampling.h, and the same camera, CameraRays) on the same Embree scene
// (same geometry types, flags and build quality), one thread, 512 x 512 at 16 samples per pixel.
// The bare loop comes in three forms: single rays (rtcIntersect1), one 16-ray packet per pixel
// (rtcIntersect16, what the renderer does) and a coherent stream per 16 x 16 tile
// (rtcIntersect1M). Also: the build time and Embree memory of 1,000 instances of a 100k-leaf
// prototype. Results and the command: bench/render.md.
#include <benchmark/benchmark.h>
#include <embree3/rtcore.h>
#include <pmmintrin.h>
#include <xmmintrin.h>

#include <algorithm>
#include <cmath>
#include <ctime>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <stdexcept>
#include <vector>

#include "render/renderer.h"
#include "render/sampling.h"
#include "render/thin_lens_camera.h"

namespace thicket::render {
namespace {

constexpr int kSize = 512, kSamplesPerAxis = 4;

enum class Kind { kMesh, kLeaves, kCurves };

// A connected 1M-triangle heightfield filling the view.
Scene make_mesh() {
  const int nx = 708, ny = 707;  // 2 * 708 * 707 = 1,001,112 triangles
  TriangleMesh m;
  m.positions.reserve(3 * static_cast<size_t>(nx + 1) * (ny + 1) + 1);
  for (int j = 0; j <= ny; ++j) {
    for (int i = 0; i <= nx; ++i) {
      const float x = -2.2f + 4.4f * i / nx, y = -2.2f + 4.4f * j / ny;
      m.positions.insert(m.positions.end(), {x, y, 0.15f * std::sin(5 * x) * std::cos(4 * y)});
    }
  }
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const uint32_t a = j * (nx + 1) + i, b = a + 1, c = a + nx + 1, d = c + 1;
      m.indices.insert(m.indices.end(), {a, b, d, a, d, c});
    }
  }
  Scene s;
  s.meshes.push_back(std::move(m));
  return s;
}

// 1M loose leaf triangles (about 0.04 units across) in a 3 x 3 x 3 box: aggregate detail.
TriangleMesh make_leaves(int count, uint32_t seed, float half) {
  TriangleMesh m;
  m.positions.reserve(9 * static_cast<size_t>(count) + 1);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> pos(-half, half), off(-0.02f, 0.02f);
  for (int t = 0; t < count; ++t) {
    const float cx = pos(rng), cy = pos(rng), cz = pos(rng);
    for (int v = 0; v < 3; ++v) {
      m.positions.insert(m.positions.end(), {cx + off(rng), cy + off(rng), cz + off(rng)});
      m.indices.push_back(static_cast<uint32_t>(3 * t + v));
    }
  }
  return m;
}

// 1M flat cubic Bezier grass blades, 0.3 tall and 0.01 wide at the root, tapering, bent.
Scene make_curves() {
  const int count = 1000000;
  CurveSet c;
  c.basis = CurveBasis::kBezier;
  c.shape = CurveShape::kFlat;
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> pos(-2.f, 2.f), depth(-1.5f, 1.5f), bend(-0.08f, 0.08f);
  for (int b = 0; b < count; ++b) {
    const float x = pos(rng), y = pos(rng) - 0.15f, z = depth(rng), dx = bend(rng), dz = bend(rng);
    for (int k = 0; k < 4; ++k) {
      const float t = k / 3.f;
      c.points.insert(c.points.end(),
                      {x + dx * t * t, y + 0.3f * t, z + dz * t * t, 0.005f * (1.f - 0.8f * t)});
    }
    c.indices.push_back(static_cast<uint32_t>(4 * b));
  }
  Scene s;
  s.curves.push_back(std::move(c));
  return s;
}

const Scene& scene(Kind kind) {
  static std::map<Kind, std::unique_ptr<Scene>> scenes;
  auto& slot = scenes[kind];
  if (!slot) {
    slot = std::make_unique<Scene>();
    if (kind == Kind::kMesh) *slot = make_mesh();
    if (kind == Kind::kLeaves) slot->meshes.push_back(make_leaves(1000000, 1, 1.5f));
    if (kind == Kind::kCurves) *slot = make_curves();
  }
  return *slot;
}

ThinLensCamera bench_camera() {
  ThinLensCamera c;  // the default eye (0, 0, 5) looking at the origin
  c.pinhole.width = c.pinhole.height = kSize;
  return c;
}

// ---- the renderer ---------------------------------------------------------------------------

void BM_Renderer(benchmark::State& state, Kind kind) {
  const Scene& s = scene(kind);
  RenderSettings settings;
  settings.samples_per_axis = kSamplesPerAxis;
  settings.shadows = false;
  settings.sky_samples = 0;  // primary rays only: what the bare loop traces
  settings.bvh_quality = BvhQuality::kMedium;  // the bare loop's build
  settings.threads = 1;
  settings.progress = false;
  double rays = 0, seconds = 0;
  for (auto _ : state) {
    RenderStats stats;
    render(s, bench_camera(), Lighting{}, settings, &stats);
    // The BVH build is not primary-ray time. CPU time, as Google Benchmark's rates for the bare
    // loop: on shared cores wall time measures the neighbours.
    state.SetIterationTime(stats.trace_cpu_seconds);
    rays += static_cast<double>(stats.primary_rays);
    seconds += stats.trace_cpu_seconds;
  }
  state.counters["Mrays/s"] = rays / seconds * 1e-6;  // per CPU second
}

// ---- the bare Embree loop -------------------------------------------------------------------

// The same Embree scene as render() builds: robust traversal, medium build quality.
class BareScene {
 public:
  explicit BareScene(const Scene& s) {
    device_ = rtcNewDevice("threads=1,verbose=0");
    scene_ = rtcNewScene(device_);
    rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_ROBUST);
    rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_MEDIUM);
    for (const TriangleMesh& m : s.meshes) {
      RTCGeometry g = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
      rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                 m.positions.data(), 0, 12, m.positions.size() / 3);
      rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, m.indices.data(), 0,
                                 12, m.triangle_count());
      commit(g);
    }
    for (const CurveSet& c : s.curves) {
      RTCGeometry g = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_FLAT_BEZIER_CURVE);
      rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4, c.points.data(),
                                 0, 16, c.point_count());
      rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT, c.indices.data(), 0,
                                 4, c.indices.size());
      commit(g);
    }
    rtcCommitScene(scene_);
    if (rtcGetDeviceError(device_) != RTC_ERROR_NONE) throw std::runtime_error("Embree failed");
  }
  ~BareScene() {
    rtcReleaseScene(scene_);
    rtcReleaseDevice(device_);
  }
  RTCScene get() const { return scene_; }

 private:
  void commit(RTCGeometry g) {
    rtcSetGeometryBuildQuality(g, RTC_BUILD_QUALITY_MEDIUM);
    rtcCommitGeometry(g);
    rtcAttachGeometry(scene_, g);
    rtcReleaseGeometry(g);
  }
  RTCDevice device_;
  RTCScene scene_;
};

const BareScene& bare_scene(Kind kind) {
  static std::map<Kind, std::unique_ptr<BareScene>> scenes;
  auto& slot = scenes[kind];
  if (!slot) slot = std::make_unique<BareScene>(scene(kind));
  return *slot;
}

enum class Mode { kSingle, kPacket, kStream };

// The renderer's ray for sample `s` of pixel (x, y).
void make_ray(const CameraRays& rays, const PixelRandom& random, int x, int y, int s,
              RTCRayHit& rh) {
  const CameraSample cs = camera_sample(random, x, y, s, kSamplesPerAxis);
  Vec3f o, d;
  float time;
  rays.generate(cs.px, cs.py, cs.lens_u, cs.lens_v, cs.time_u, o, d, time);
  rh.ray = RTCRay{o[0], o[1], o[2], 0.f, d[0], d[1], d[2], time, INFINITY, 0xFFFFFFFFu, 0, 0};
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
}

// Traces every primary ray of the image once; returns the number of hits (kept, so the compiler
// cannot drop the work).
size_t trace_image(RTCScene scene, Mode mode, const ThinLensCamera& camera = bench_camera()) {
  const CameraRays rays(camera);
  constexpr int kSpp = kSamplesPerAxis * kSamplesPerAxis;
  static_assert(kSpp == 16, "one packet per pixel");
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  if (rays.coherent()) context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;  // as render()
  size_t hits = 0;
  std::vector<RTCRayHit> stream(16 * 16 * kSpp);
  for (int ty = 0; ty < kSize; ty += 16) {
    for (int tx = 0; tx < kSize; tx += 16) {
      size_t n = 0;
      for (int y = ty; y < ty + 16; ++y) {
        for (int x = tx; x < tx + 16; ++x) {
          const PixelRandom random(0, static_cast<uint32_t>(x), static_cast<uint32_t>(y));
          if (mode == Mode::kPacket) {
            alignas(64) RTCRayHit16 packet;
            alignas(64) int valid[16];
            for (int s = 0; s < kSpp; ++s) {
              RTCRayHit one;
              make_ray(rays, random, x, y, s, one);
              valid[s] = -1;
              packet.ray.org_x[s] = one.ray.org_x;
              packet.ray.org_y[s] = one.ray.org_y;
              packet.ray.org_z[s] = one.ray.org_z;
              packet.ray.tnear[s] = 0.f;
              packet.ray.dir_x[s] = one.ray.dir_x;
              packet.ray.dir_y[s] = one.ray.dir_y;
              packet.ray.dir_z[s] = one.ray.dir_z;
              packet.ray.time[s] = one.ray.time;
              packet.ray.tfar[s] = INFINITY;
              packet.ray.mask[s] = 0xFFFFFFFFu;
              packet.ray.id[s] = static_cast<unsigned>(s);
              packet.ray.flags[s] = 0;
              packet.hit.geomID[s] = RTC_INVALID_GEOMETRY_ID;
              packet.hit.instID[0][s] = RTC_INVALID_GEOMETRY_ID;
            }
            rtcIntersect16(valid, scene, &context, &packet);
            for (int s = 0; s < kSpp; ++s) hits += packet.hit.geomID[s] != RTC_INVALID_GEOMETRY_ID;
            continue;
          }
          for (int s = 0; s < kSpp; ++s) {
            RTCRayHit& rh = stream[n++];
            make_ray(rays, random, x, y, s, rh);
            if (mode == Mode::kSingle) {
              rtcIntersect1(scene, &context, &rh);
              hits += rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
              --n;
            }
          }
        }
      }
      if (mode == Mode::kStream && n > 0) {
        rtcIntersect1M(scene, &context, stream.data(), static_cast<unsigned>(n), sizeof(RTCRayHit));
        for (size_t i = 0; i < n; ++i) hits += stream[i].hit.geomID != RTC_INVALID_GEOMETRY_ID;
      }
    }
  }
  return hits;
}

void BM_BareEmbree(benchmark::State& state, Kind kind, Mode mode) {
  const RTCScene s = bare_scene(kind).get();
  _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
  _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
  double rays = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(trace_image(s, mode));
    rays += static_cast<double>(kSize) * kSize * kSamplesPerAxis * kSamplesPerAxis;
  }
  state.counters["Mrays/s"] =
      benchmark::Counter(rays * 1e-6, benchmark::Counter::kIsRate);  // per CPU second
}

// ---- the ratio, measured interleaved ---------------------------------------------------------

double process_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// Each iteration traces the image once with render() and once with each bare packet and stream
// loop, back to back, so that the neighbours' load on the shared cores hits all three alike; the
// counter "renderer/bare" is the renderer's primary-ray rate over the faster bare loop's, from the
// CPU time of the same iterations.
// Depth of field: a lens of radius 0.05 focused at depth 4.5 (the heightfield is at 5): a circle
// of confusion of about 1.2 pixels, rays no longer from one point.
ThinLensCamera lens_camera() {
  ThinLensCamera c = bench_camera();
  c.lens_radius = 0.05f;
  c.focus_distance = 4.5f;
  return c;
}

void BM_PrimaryRatio(benchmark::State& state, Kind kind, bool lens) {
  const Scene& s = scene(kind);
  const ThinLensCamera camera = lens ? lens_camera() : bench_camera();
  const RTCScene bare = bare_scene(kind).get();
  RenderSettings settings;
  settings.samples_per_axis = kSamplesPerAxis;
  settings.shadows = false;
  settings.sky_samples = 0;
  settings.bvh_quality = BvhQuality::kMedium;  // the bare loop's build: the ratio is per sample
  settings.threads = 1;
  settings.progress = false;
  _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
  _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
  double renderer = 0, packet = 0, stream = 0;
  for (auto _ : state) {
    RenderStats stats;
    render(s, camera, Lighting{}, settings, &stats);
    renderer += stats.trace_cpu_seconds;
    double t0 = process_cpu_seconds();
    benchmark::DoNotOptimize(trace_image(bare, Mode::kPacket, camera));
    packet += process_cpu_seconds() - t0;
    t0 = process_cpu_seconds();
    benchmark::DoNotOptimize(trace_image(bare, Mode::kStream, camera));
    stream += process_cpu_seconds() - t0;
  }
  const double rays =
      static_cast<double>(state.iterations()) * kSize * kSize * kSamplesPerAxis * kSamplesPerAxis;
  state.counters["renderer_Mrays/s"] = rays / renderer * 1e-6;
  state.counters["packet_Mrays/s"] = rays / packet * 1e-6;
  state.counters["stream_Mrays/s"] = rays / stream * 1e-6;
  state.counters["renderer/bare"] = std::min(packet, stream) / renderer;
}

// ---- motion blur ----------------------------------------------------------------------------

enum class Motion { kNone, kDeforming, kMovingInstance, kMovingCamera };

// The renderer alone on the 1M-triangle mesh with a full-frame shutter and 0.05 units of motion
// (1.4 pixels): vertices at two time steps, or the mesh as a prototype under a moving instance
// transform, or a moving camera.
void BM_RendererMotion(benchmark::State& state, Motion motion) {
  static const Scene moving = [] {
    Scene m = scene(Kind::kMesh);
    TriangleMesh& mesh = m.meshes[0];
    mesh.positions_end = mesh.positions;
    mesh.positions_end.reserve(mesh.positions.size() + 1);
    for (size_t i = 0; i < mesh.positions_end.size(); i += 3) mesh.positions_end[i] += 0.05f;
    return m;
  }();
  static const Scene instanced = [] {
    Scene m;
    m.prototypes.push_back(Prototype{{scene(Kind::kMesh).meshes[0]}, {}, {}});
    Instance inst;
    Transform3x4 end = kIdentityTransform;
    end[3] = 0.05f;
    inst.transform_end = end;
    m.instances.push_back(inst);
    return m;
  }();
  const Scene& s = motion == Motion::kDeforming        ? moving
                   : motion == Motion::kMovingInstance ? instanced
                                                       : scene(Kind::kMesh);
  ThinLensCamera camera = bench_camera();
  if (motion != Motion::kNone) camera.shutter_close = 1.f;
  if (motion == Motion::kMovingCamera) camera.velocity = {-0.05f, 0.f, 0.f};
  RenderSettings settings;
  settings.samples_per_axis = kSamplesPerAxis;
  settings.shadows = false;
  settings.sky_samples = 0;
  settings.threads = 1;
  settings.progress = false;
  double rays = 0, seconds = 0;
  for (auto _ : state) {
    RenderStats stats;
    render(s, camera, Lighting{}, settings, &stats);
    state.SetIterationTime(stats.trace_cpu_seconds);
    rays += static_cast<double>(stats.primary_rays);
    seconds += stats.trace_cpu_seconds;
  }
  state.counters["Mrays/s"] = rays / seconds * 1e-6;  // per CPU second
}

BENCHMARK_CAPTURE(BM_RendererMotion, none, Motion::kNone)->UseManualTime()->Iterations(2);
BENCHMARK_CAPTURE(BM_RendererMotion, deforming, Motion::kDeforming)->UseManualTime()->Iterations(2);
BENCHMARK_CAPTURE(BM_RendererMotion, moving_instance, Motion::kMovingInstance)
    ->UseManualTime()
    ->Iterations(2);
BENCHMARK_CAPTURE(BM_RendererMotion, moving_camera, Motion::kMovingCamera)
    ->UseManualTime()
    ->Iterations(2);

// ---- instancing -----------------------------------------------------------------------------

// 1,000 instances of a 100k-leaf prototype (or the prototype once): build time and Embree's peak
// memory (device memory monitor), on all cores (threads = 0) and on one.
void BM_InstancedBuild(benchmark::State& state) {
  const int instances = static_cast<int>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  static const TriangleMesh plant = make_leaves(100000, 7, 0.5f);
  Scene s;
  s.prototypes.push_back(Prototype{{plant}, {}, {}});
  for (int i = 0; i < instances; ++i) {
    Instance inst;
    inst.transform[3] = static_cast<float>(i % 40) * 1.2f - 24.f;
    inst.transform[11] = -static_cast<float>(i / 40) * 1.2f;
    s.instances.push_back(inst);
  }
  ThinLensCamera camera = bench_camera();
  camera.pinhole.width = camera.pinhole.height = 4;  // the build is measured, not the trace
  RenderSettings settings;
  settings.samples_per_axis = 1;
  settings.bvh_quality = BvhQuality::kMedium;  // the build this benchmark's records measured
  settings.threads = threads;
  settings.progress = false;
  RenderStats stats;
  for (auto _ : state) {
    render(s, camera, Lighting{}, settings, &stats);
    state.SetIterationTime(stats.build_seconds);
  }
  state.counters["embree_MB"] = static_cast<double>(stats.embree_peak_bytes) * 1e-6;
  state.counters["geometry_MB"] = static_cast<double>(stats.geometry_bytes) * 1e-6;
  state.counters["triangles_traced"] = static_cast<double>(instances) * plant.triangle_count();
}

// ---- BVH build quality ------------------------------------------------------------------------

// Which build makes the cheaper frame, by the rays each primitive gets: the 1M-primitive scenes
// rendered whole (build and trace, CPU time, one thread) at LOW, MEDIUM and HIGH back to back in
// each iteration, with the sun's shadow and one sky ray per hit, 256 x 256 at 1 to 256 samples
// per pixel. "rays/primitive" is the frame's rays (camera, shadow and sky, as traced) over its
// primitives; "low/medium" and "high/medium" are the frame CPU times' ratios; *_build_s and
// *_trace_s the parts. kLowBreakEvenConnected (the mesh) and kLowBreakEvenLoose (the leaves) in
// render/bvh_quality.h are the crossovers read from these rows (bench/render.md, "BVH build
// quality").
void BM_BvhQuality(benchmark::State& state, Kind kind) {
  const Scene& s = scene(kind);
  ThinLensCamera camera = bench_camera();
  camera.pinhole.width = camera.pinhole.height = 256;
  Lighting light;
  light.sun_direction = {0.4f, 0.5f, 0.77f};
  RenderSettings settings;
  settings.samples_per_axis = static_cast<int>(state.range(0));
  settings.threads = 1;
  settings.progress = false;
  const BvhQuality qualities[3] = {BvhQuality::kLow, BvhQuality::kMedium, BvhQuality::kHigh};
  double frame[3] = {0, 0, 0}, build[3] = {0, 0, 0}, trace[3] = {0, 0, 0};
  double rays = 0, primitives = 0;
  for (auto _ : state) {
    for (int q = 0; q < 3; ++q) {
      settings.bvh_quality = qualities[q];
      RenderStats stats;
      const double t0 = process_cpu_seconds();
      render(s, camera, light, settings, &stats);
      const double cpu = process_cpu_seconds() - t0;
      frame[q] += cpu;
      trace[q] += stats.trace_cpu_seconds;
      build[q] += cpu - stats.trace_cpu_seconds;
      rays = static_cast<double>(stats.rays);
      primitives = static_cast<double>(stats.triangles + stats.quads + stats.curve_segments);
    }
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["rays/primitive"] = rays / primitives;
  state.counters["low/medium"] = frame[0] / frame[1];
  state.counters["high/medium"] = frame[2] / frame[1];
  const char* names[3] = {"low", "medium", "high"};
  for (int q = 0; q < 3; ++q) {
    state.counters[std::string(names[q]) + "_build_s"] = build[q] / n;
    state.counters[std::string(names[q]) + "_trace_s"] = trace[q] / n;
  }
}

BENCHMARK_CAPTURE(BM_Renderer, mesh_1M, Kind::kMesh)->UseManualTime()->Iterations(3);
BENCHMARK_CAPTURE(BM_BareEmbree, mesh_1M_single, Kind::kMesh, Mode::kSingle)->Iterations(3);
BENCHMARK_CAPTURE(BM_BareEmbree, mesh_1M_packet16, Kind::kMesh, Mode::kPacket)->Iterations(3);
BENCHMARK_CAPTURE(BM_BareEmbree, mesh_1M_stream, Kind::kMesh, Mode::kStream)->Iterations(3);
BENCHMARK_CAPTURE(BM_Renderer, leaves_1M, Kind::kLeaves)->UseManualTime()->Iterations(2);
BENCHMARK_CAPTURE(BM_BareEmbree, leaves_1M_single, Kind::kLeaves, Mode::kSingle)->Iterations(2);
BENCHMARK_CAPTURE(BM_BareEmbree, leaves_1M_packet16, Kind::kLeaves, Mode::kPacket)->Iterations(2);
BENCHMARK_CAPTURE(BM_BareEmbree, leaves_1M_stream, Kind::kLeaves, Mode::kStream)->Iterations(2);
BENCHMARK_CAPTURE(BM_Renderer, curves_1M, Kind::kCurves)->UseManualTime()->Iterations(1);
BENCHMARK_CAPTURE(BM_BareEmbree, curves_1M_single, Kind::kCurves, Mode::kSingle)->Iterations(1);
BENCHMARK_CAPTURE(BM_BareEmbree, curves_1M_packet16, Kind::kCurves, Mode::kPacket)->Iterations(1);
BENCHMARK_CAPTURE(BM_BareEmbree, curves_1M_stream, Kind::kCurves, Mode::kStream)->Iterations(1);
// ---- refitting against rebuilding, for frames whose topology does not change --------------

// The one-thread device every MovingMesh builds on (a device's creation is not a build's cost).
RTCDevice moving_device() {
  static const RTCDevice device = rtcNewDevice("threads=1,verbose=0");
  return device;
}

// One triangle geometry at a scene build quality and a geometry build quality, over positions
// (padded with one float for Embree's 16-byte vertex reads) this object owns and Embree reads in
// place; commit() builds again or, with RTC_BUILD_QUALITY_REFIT (honoured only under a LOW
// scene, Embree's two-level build), refits after the positions change.
class MovingMesh {
 public:
  MovingMesh(std::vector<float> padded_positions, const std::vector<uint32_t>& indices,
             RTCBuildQuality scene_quality, RTCBuildQuality geometry_quality)
      : positions_(std::move(padded_positions)) {
    device_ = moving_device();
    scene_ = rtcNewScene(device_);
    rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_ROBUST);
    rtcSetSceneBuildQuality(scene_, scene_quality);
    geometry_ = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
    rtcSetSharedGeometryBuffer(geometry_, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                               positions_.data(), 0, 12, (positions_.size() - 1) / 3);
    rtcSetSharedGeometryBuffer(geometry_, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                               indices.data(), 0, 12, indices.size() / 3);
    rtcSetGeometryBuildQuality(geometry_, geometry_quality);
    rtcCommitGeometry(geometry_);
    rtcAttachGeometry(scene_, geometry_);
    rtcCommitScene(scene_);
    if (rtcGetDeviceError(device_) != RTC_ERROR_NONE) throw std::runtime_error("Embree failed");
  }
  ~MovingMesh() {
    rtcReleaseGeometry(geometry_);
    rtcReleaseScene(scene_);
  }
  std::vector<float>& positions() { return positions_; }
  void commit() {
    rtcUpdateGeometryBuffer(geometry_, RTC_BUFFER_TYPE_VERTEX, 0);
    rtcCommitGeometry(geometry_);
    rtcCommitScene(scene_);
  }
  RTCScene get() const { return scene_; }

 private:
  std::vector<float> positions_;
  RTCDevice device_;
  RTCScene scene_;
  RTCGeometry geometry_;
};

// What a frame of an animation changes without changing its topology: every triangle scaled
// about its centroid by `factor` (the transition band's enlargement as lambda moves, Eq 3), for
// the heightfield its heights (a surface that deforms).
void move(std::vector<float>& p, Kind kind, float factor) {
  const size_t n = (p.size() - 1) / 3;  // without the padding float
  if (kind == Kind::kMesh) {
    for (size_t v = 0; v < n; ++v) p[3 * v + 2] *= factor;
    return;
  }
  for (size_t t = 0; t < n / 3; ++t) {
    float* q = &p[9 * t];
    for (int a = 0; a < 3; ++a) {
      const float c = (q[a] + q[3 + a] + q[6 + a]) / 3.f;
      for (int v = 0; v < 3; ++v) q[3 * v + a] = c + factor * (q[3 * v + a] - c);
    }
  }
}

// Each iteration moves the geometry one frame (state.range(0) per mille of enlargement, then
// back the next iteration, so the refitted BVH keeps the same shape over the run) and, back to
// back on the same positions: refits the LOW two-level scene built at frame 0, rebuilds it at LOW
// quality (what render.bvh_quality low builds), and rebuilds a MEDIUM scene; each then traces the
// image's primary rays (16-ray packets, as the renderer). Counters: CPU seconds of each build and
// trace per frame, and the frame (build + trace) of refit and LOW over MEDIUM.
void BM_RefitAgainstRebuild(benchmark::State& state, Kind kind) {
  const TriangleMesh& mesh = scene(kind).meshes.at(0);
  std::vector<float> positions = mesh.positions;
  positions.push_back(0.f);
  MovingMesh refit(positions, mesh.indices, RTC_BUILD_QUALITY_LOW, RTC_BUILD_QUALITY_REFIT);
  const float factor = 1.f + 1e-3f * static_cast<float>(state.range(0));
  _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
  _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
  double build[3] = {0, 0, 0}, trace[3] = {0, 0, 0};
  size_t hits[3] = {0, 0, 0};
  bool out = true;
  for (auto _ : state) {
    move(positions, kind, out ? factor : 1.f / factor);
    out = !out;
    refit.positions() = positions;  // the same buffer address: Embree keeps reading it
    double t0 = process_cpu_seconds();
    refit.commit();
    build[0] += process_cpu_seconds() - t0;
    t0 = process_cpu_seconds();
    hits[0] = trace_image(refit.get(), Mode::kPacket);
    trace[0] += process_cpu_seconds() - t0;
    const RTCBuildQuality rebuilt[2][2] = {{RTC_BUILD_QUALITY_LOW, RTC_BUILD_QUALITY_LOW},
                                           {RTC_BUILD_QUALITY_MEDIUM, RTC_BUILD_QUALITY_MEDIUM}};
    for (int q = 0; q < 2; ++q) {
      std::vector<float> copy = positions;
      t0 = process_cpu_seconds();
      const MovingMesh built(std::move(copy), mesh.indices, rebuilt[q][0], rebuilt[q][1]);
      build[q + 1] += process_cpu_seconds() - t0;
      t0 = process_cpu_seconds();
      hits[q + 1] = trace_image(built.get(), Mode::kPacket);
      trace[q + 1] += process_cpu_seconds() - t0;
    }
    // The same surfaces whichever way the BVH was made: the same number of primary hits.
    if (hits[0] != hits[2] || hits[1] != hits[2]) state.SkipWithError("the BVHs disagree");
  }
  const double n = static_cast<double>(state.iterations());
  const char* names[3] = {"refit", "low", "medium"};
  for (int q = 0; q < 3; ++q) {
    state.counters[std::string(names[q]) + "_build_s"] = build[q] / n;
    state.counters[std::string(names[q]) + "_trace_s"] = trace[q] / n;
  }
  state.counters["refit/medium"] = (build[0] + trace[0]) / (build[2] + trace[2]);
  state.counters["low/medium"] = (build[1] + trace[1]) / (build[2] + trace[2]);
  state.counters["refit_trace/medium"] = trace[0] / trace[2];
}
BENCHMARK_CAPTURE(BM_RefitAgainstRebuild, mesh_1M, Kind::kMesh)
    ->Arg(10)->Arg(100)->Iterations(4)->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(BM_RefitAgainstRebuild, leaves_1M, Kind::kLeaves)
    ->Arg(10)->Arg(100)->Iterations(4)->Unit(benchmark::kSecond);

BENCHMARK_CAPTURE(BM_PrimaryRatio, mesh_1M, Kind::kMesh, false)
    ->Iterations(5)
    ->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(BM_PrimaryRatio, leaves_1M, Kind::kLeaves, false)
    ->Iterations(3)
    ->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(BM_PrimaryRatio, mesh_1M_depth_of_field, Kind::kMesh, true)
    ->Iterations(3)
    ->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(BM_PrimaryRatio, curves_1M, Kind::kCurves, false)
    ->Iterations(1)
    ->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(BM_BvhQuality, mesh_1M, Kind::kMesh)
    ->DenseRange(1, 4, 1)->Arg(8)->Arg(16)->Iterations(2)->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(BM_BvhQuality, leaves_1M, Kind::kLeaves)
    ->DenseRange(1, 4, 1)->Arg(8)->Arg(16)->Iterations(2)->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(BM_BvhQuality, curves_1M, Kind::kCurves)
    ->DenseRange(1, 4, 1)->Arg(8)->Arg(16)->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK(BM_InstancedBuild)
    ->Args({1, 0})
    ->Args({1000, 0})
    ->Args({1000, 1})
    ->UseManualTime()
    ->Iterations(3)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace thicket::render

BENCHMARK_MAIN();
