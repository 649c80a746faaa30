// The Embree 3 tracer: one device per render() call (embree_device.h), one Embree scene for the top
// level and one per prototype that an instance uses (scene_build.h), traced pixel by pixel in
// packets of up to 16 rays (rtcIntersect16 / rtcOccluded16): a pixel's camera rays, then its shadow
// rays, then each round of its sky rays.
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
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <ctime>
#include <limits>
#include <utility>
#include <vector>

#include "render/camera_rays_inline.h"
#include "render/embree_device.h"
#include "render/progress.h"
#include "render/sampling.h"
#include "render/scene_build.h"
#include "render/scene_validation.h"
#include "render/shading.h"
#include "render/vec_math.h"

namespace thicket::render {
namespace {

using detail::BuiltScene;
using detail::cosine_direction;
using detail::dot;
using detail::EmbreeContext;
using detail::FlushDenormalsScope;
using detail::normalize;
using detail::Shading;
using detail::Tracer;

constexpr float kPi = 3.14159265358979323846f;
constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr int kPacket = 16;  // rays per Embree packet (RTCRayHit16)

// mask: kCameraRayMask for camera rays, a secondary slot's bit (or all of them) for shadow and
// sky rays (ray_visibility.h).
void set_ray(RTCRay16& r, int k, const Vec3f& origin, const Vec3f& direction, float tnear,
             float time, uint32_t mask) {
  r.org_x[k] = origin[0];
  r.org_y[k] = origin[1];
  r.org_z[k] = origin[2];
  r.tnear[k] = tnear;
  r.dir_x[k] = direction[0];
  r.dir_y[k] = direction[1];
  r.dir_z[k] = direction[2];
  r.time[k] = time;
  r.tfar[k] = kInf;
  r.mask[k] = mask;
  r.id[k] = static_cast<unsigned>(k);
  r.flags[k] = 0;
}

// A secondary ray's mask: its slot, drawn from its own random dimension, when some geometry is
// seen by a share of the secondary rays only; otherwise every secondary bit (the same hits).
// Plus its sample's path bit.
uint32_t secondary_mask(const Tracer& tracer, const PixelRandom& random, uint32_t sample,
                        uint32_t dim, uint32_t path) {
  if (!tracer.secondary_masks) return tracer.path_masks ? kSecondaryRayMask | path : ~kCameraRayMask;
  return secondary_ray_mask(random.uniform(sample, dim)) | path;
}

// A secondary-ray packet's context: for each ray whose origin is on a curve, that curve (its
// geometry, primitive and instance) and the distance over which the filter below ignores it
// (Shading::curve_skip).
struct SecondaryContext {
  RTCIntersectContext context;  // first: Embree passes &context to the filter
  struct OwnCurve {
    unsigned geom = RTC_INVALID_GEOMETRY_ID, prim = 0, inst = RTC_INVALID_GEOMETRY_ID;
    float distance = 0.f;
    const CurveSet* curves = nullptr;  // the hit curve's set, to tell its chain's segments
  } own[kPacket];
};

void ignore_own_curve(const RTCFilterFunctionNArguments* args) {
  const auto* secondary = reinterpret_cast<const SecondaryContext*>(args->context);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] != -1) continue;
    const SecondaryContext::OwnCurve& own = secondary->own[RTCRayN_id(args->ray, args->N, i)];
    if (own.geom == RTC_INVALID_GEOMETRY_ID) continue;
    if (RTCHitN_geomID(args->hit, args->N, i) != own.geom ||
        RTCHitN_instID(args->hit, args->N, i, 0) != own.inst) {
      continue;
    }
    if (own.curves->same_or_adjacent(own.prim, RTCHitN_primID(args->hit, args->N, i)) &&
        RTCRayN_tfar(args->ray, args->N, i) < own.distance) {
      args->valid[i] = 0;
    }
  }
}

// The curve set a camera ray hit: top-level geometry, or a prototype's through its instance.
const CurveSet* hit_curves(const BuiltScene& built, unsigned geom, unsigned inst) {
  if (inst == RTC_INVALID_GEOMETRY_ID) return built.top[geom].curves;
  return built.prototypes[built.top[inst].instance->prototype][geom].curves;
}

// A context for a secondary packet from the camera rays' hits: the filter only when one of its
// rays starts on a curve.
void init_secondary(SecondaryContext& c, const BuiltScene& built, const Shading* hits,
                    const RTCHit16& camera_hits, const int* valid) {
  rtcInitIntersectContext(&c.context);
  bool any_curve = false;
  for (int k = 0; k < kPacket; ++k) {
    c.own[k] = {};
    if (!valid[k] || !(hits[k].curve_skip > 0.f)) continue;
    const unsigned geom = camera_hits.geomID[k], inst = camera_hits.instID[0][k];
    c.own[k] = {geom, camera_hits.primID[k], inst, hits[k].curve_skip,
                hit_curves(built, geom, inst)};
    any_curve = true;
  }
  c.context.filter = any_curve ? ignore_own_curve : nullptr;
}

// One pixel's running sums, in sample order.
struct PixelSums {
  double rgb[3] = {0, 0, 0};
  double distance = 0, lambda = 0;
  int hits = 0;
  std::vector<std::pair<uint32_t, int>> id_counts;  // (object id, hits)
  size_t last_id = 0;  // the entry the last hit counted: a pixel's hits are mostly one object's
  void reset() {  // keeps id_counts' capacity: no allocation per pixel
    rgb[0] = rgb[1] = rgb[2] = 0;
    distance = lambda = 0;
    hits = 0;
    id_counts.clear();
    last_id = 0;
  }
  void count_id(uint32_t id) {
    if (last_id < id_counts.size() && id_counts[last_id].first == id) {
      ++id_counts[last_id].second;
      return;
    }
    auto it = std::find_if(id_counts.begin(), id_counts.end(),
                           [&](const auto& e) { return e.first == id; });
    if (it == id_counts.end()) {
      id_counts.emplace_back(id, 1);
      last_id = id_counts.size() - 1;
    } else {
      ++it->second;
      last_id = static_cast<size_t>(it - id_counts.begin());
    }
  }
  // A hit sample: albedo rho times the sun's weight (max(0, n.l) V_sun / pi) and the sky's
  // visibility.
  void add_hit(const Tracer& tracer, const Vec3f& rho, float sun_weight, float sky_visibility,
               float hit_distance, float hit_lambda, uint32_t object_id) {
    for (int c = 0; c < 3; ++c) {
      rgb[c] += rho[c] * (sun_weight * tracer.lighting.sun_irradiance[c] +
                          tracer.lighting.sky_radiance[c] * sky_visibility);
    }
    ++hits;
    distance += hit_distance;
    lambda += hit_lambda;
    count_id(object_id);
  }
  void add_hit(const Tracer& tracer, const Shading& s, float sun_weight, float sky_visibility) {
    add_hit(tracer, s.rho, sun_weight, sky_visibility, s.distance, s.lambda, s.object_id);
  }
  void add_miss(const Tracer& tracer) {
    for (int c = 0; c < 3; ++c) rgb[c] += tracer.lighting.sky_radiance[c];
  }
};

// What a pixel's samples share with every other pixel's: each sample's stratum and the
// pixel-independent halves of its random numbers (PixelRandom::sample_key), once per render()
// instead of once per pixel and sample. camera_sample() computes the same numbers whole.
struct SamplePattern {
  struct Sample {
    float stratum_x, stratum_y;  // the sub-cell's column and row
    uint64_t jitter_x, jitter_y, lens_u, lens_v, time, path;
  };
  std::vector<Sample> samples;  // n * n, row by row
  float inv_n = 1.f;            // 1 / samples per axis, as camera_sample() computes it

  explicit SamplePattern(int n) : inv_n(1.f / static_cast<float>(n)) {
    for (int sample = 0; sample < n * n; ++sample) {
      const uint32_t s = static_cast<uint32_t>(sample);
      samples.push_back({static_cast<float>(sample % n), static_cast<float>(sample / n),
                         PixelRandom::sample_key(s, kDimJitterX),
                         PixelRandom::sample_key(s, kDimJitterY),
                         PixelRandom::sample_key(s, kDimLensU), PixelRandom::sample_key(s, kDimLensV),
                         PixelRandom::sample_key(s, kDimTime),
                         PixelRandom::sample_key(s, kDimPathSlot)});
    }
  }
};

// Traces samples [first, first + count) of pixel (x, y), count <= kPacket, as packets.
uint64_t trace_packet(const Tracer& tracer, const SamplePattern& pattern,
                      const PixelRandom& random, int x, int y, int first, int count,
                      PixelSums& sums) {
  alignas(64) int valid[kPacket];
  alignas(64) RTCRayHit16 rh;
  Vec3f origins[kPacket], directions[kPacket];
  float times[kPacket];
  uint32_t paths[kPacket] = {};  // each sample's path bit, or 0
  const CameraRays& camera = tracer.camera;
  const float fx = static_cast<float>(x), fy = static_cast<float>(y);
  for (int k = 0; k < kPacket; ++k) {
    valid[k] = k < count ? -1 : 0;
    if (k >= count) continue;
    // camera_sample() and CameraRays::generate(), bit for bit, without the lens and time numbers
    // of a pinhole with a closed shutter.
    const SamplePattern::Sample& p = pattern.samples[static_cast<size_t>(first + k)];
    const float px = fx + (p.stratum_x + random.uniform_keyed(p.jitter_x)) * pattern.inv_n;
    const float py = fy + (p.stratum_y + random.uniform_keyed(p.jitter_y)) * pattern.inv_n;
    if (camera.fixed()) {
      origins[k] = camera.fixed_origin();
      directions[k] = camera.pinhole_direction(px, py);
      times[k] = camera.fixed_time();
    } else {
      camera.generate(px, py, random.uniform_keyed(p.lens_u), random.uniform_keyed(p.lens_v),
                      random.uniform_keyed(p.time), origins[k], directions[k], times[k]);
    }
    // The sample's path bit (ray_visibility.h), carried by all of its rays, when some instance
    // is seen by a share of the paths only; otherwise none (every instance's mask is all ones).
    if (tracer.path_masks) paths[k] = path_ray_mask(random.uniform_keyed(p.path));
    set_ray(rh.ray, k, origins[k], directions[k], 0.f, times[k], kCameraRayMask | paths[k]);
    rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
  }
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  if (camera.coherent()) context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  rtcIntersect16(valid, tracer.scene, &context, &rh);
  uint64_t rays = static_cast<uint64_t>(count);

  if (!tracer.secondary_rays) {
    // Primary rays only: the sun unoccluded, the sky fully visible; each sample shaded and
    // added at once, as the general path below adds it.
    detail::PrimaryGeometry geometry;  // of the last hit: a packet's hits are mostly on one
    for (int k = 0; k < count; ++k) {
      const unsigned geom_id = rh.hit.geomID[k], inst_id = rh.hit.instID[0][k];
      if (geom_id == RTC_INVALID_GEOMETRY_ID) {
        sums.add_miss(tracer);
        continue;
      }
      if (geom_id != geometry.geom_id || inst_id != geometry.inst_id) {
        geometry = detail::primary_geometry(tracer, geom_id, inst_id);
      }
      if (geometry.simple) {
        Vec3f rho, n;
        detail::shade_primary(geometry, directions[k],
                              {rh.hit.Ng_x[k], rh.hit.Ng_y[k], rh.hit.Ng_z[k]}, rh.hit.primID[k],
                              rho, n);
        // max(0, n.l) / pi, as below (0 / pi is 0), without a branch (detail::positive_part).
        const float sun_weight = detail::positive_part(dot(n, tracer.sun_l)) / kPi;
        sums.add_hit(tracer, rho, sun_weight, 1.f, rh.ray.tfar[k], geometry.lambda,
                     geometry.object_id);
        continue;
      }
      const Shading s = detail::shade_hit(
          tracer, origins[k], directions[k], rh.ray.tfar[k], times[k],
          {rh.hit.Ng_x[k], rh.hit.Ng_y[k], rh.hit.Ng_z[k]}, rh.hit.geomID[k], rh.hit.primID[k],
          rh.hit.instID[0][k], rh.hit.u[k], rh.hit.v[k]);
      const float cos_sun = dot(s.n, tracer.sun_l);
      sums.add_hit(tracer, s, cos_sun > 0.f ? cos_sun / kPi : 0.f, 1.f);
    }
    return rays;
  }

  Shading hits[kPacket];
  for (int k = 0; k < count; ++k) {
    if (rh.hit.geomID[k] == RTC_INVALID_GEOMETRY_ID) continue;
    hits[k] = detail::shade_hit(tracer, origins[k], directions[k], rh.ray.tfar[k], times[k],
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
      set_ray(shadow, k, hits[k].origin, tracer.sun_l, 0.f, times[k],
              secondary_mask(tracer, random, static_cast<uint32_t>(first + k), kDimSunSlot,
                             paths[k]));
      shadow_valid[k] = -1;
      any_shadow = true;
    }
  }
  if (any_shadow) {
    SecondaryContext shadow_context;
    init_secondary(shadow_context, *tracer.built, hits, rh.hit, shadow_valid);
    rtcOccluded16(shadow_valid, tracer.scene, &shadow_context.context, &shadow);
    for (int k = 0; k < count; ++k) {
      if (!shadow_valid[k]) continue;
      ++rays;
      if (shadow.tfar[k] < 0.f) {
        sun_weight[k] = 0.f;  // Embree sets tfar to -inf on a hit
      } else if (hits[k].escape) {
        sun_weight[k] *=
            hits[k].escape->at(-dot(directions[k], tracer.sun_l), dot(hits[k].up, tracer.sun_l));
      }
    }
  }

  // Sky: rho * L_sky * V_sky, V_sky estimated with cosine-weighted rays (the cosine and the pdf
  // cancel, so the estimate is the unoccluded fraction).
  const int sky_samples = tracer.settings.sky_samples;
  // Escaped sky rays, each counted 1 or its escape weight (escape_weights.h). Small whole
  // numbers are exact in a float, so geometry without weights shades as it did with a count.
  float unoccluded[kPacket] = {};
  for (int round = 0; round < sky_samples; ++round) {
    alignas(64) RTCRay16 sky;
    alignas(64) int sky_valid[kPacket];
    Vec3f d_sky[kPacket];
    bool any = false;
    const uint32_t dim = kDimSkyFirst + 2u * static_cast<uint32_t>(round);
    for (int k = 0; k < kPacket; ++k) {
      sky_valid[k] = 0;
      if (k >= count || !hits[k].hit) continue;
      const uint32_t sample = static_cast<uint32_t>(first + k);
      const Vec3f d =
          cosine_direction(hits[k].n, random.uniform(sample, dim), random.uniform(sample, dim + 1));
      d_sky[k] = d;
      set_ray(sky, k, hits[k].origin, d, 0.f, times[k],
              secondary_mask(tracer, random, sample,
                             kDimSkySlotFirst + static_cast<uint32_t>(round), paths[k]));
      sky_valid[k] = -1;
      any = true;
    }
    if (!any) break;
    SecondaryContext sky_context;
    init_secondary(sky_context, *tracer.built, hits, rh.hit, sky_valid);
    rtcOccluded16(sky_valid, tracer.scene, &sky_context.context, &sky);
    for (int k = 0; k < count; ++k) {
      if (!sky_valid[k]) continue;
      ++rays;
      if (sky.tfar[k] < 0.f) continue;
      unoccluded[k] += hits[k].escape ? hits[k].escape->at(-dot(directions[k], d_sky[k]),
                                                           dot(hits[k].up, d_sky[k]))
                                      : 1.f;
    }
  }

  for (int k = 0; k < count; ++k) {
    const Shading& s = hits[k];
    if (!s.hit) {
      sums.add_miss(tracer);
      continue;
    }
    const float sky_visibility =
        sky_samples > 0 ? unoccluded[k] / static_cast<float>(sky_samples) : 1.f;
    sums.add_hit(tracer, s, sun_weight[k], sky_visibility);
  }
  return rays;
}

// ---- tiles ---------------------------------------------------------------------------------

uint64_t render_tile(const Tracer& tracer, const SamplePattern& pattern, int x0, int y0, int x1,
                     int y1, Image& image) {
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
        rays += trace_packet(tracer, pattern, random, x, y, first,
                             std::min(kPacket, samples - first), sums);
      }
      const size_t pixel =
          static_cast<size_t>(y - image.y) * static_cast<size_t>(image.width) + (x - image.x);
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

// The region's pixels before any sample: no hit anywhere.
Image blank_image(const PixelRegion& region, int frame_width, int frame_height) {
  Image image;
  image.width = region.x1 - region.x0;
  image.height = region.y1 - region.y0;
  image.x = region.x0;
  image.y = region.y0;
  image.full_width = frame_width;
  image.full_height = frame_height;
  const size_t pixels = static_cast<size_t>(image.width) * static_cast<size_t>(image.height);
  image.rgb.assign(3 * pixels, 0.f);
  image.alpha.assign(pixels, 0.f);
  image.depth.assign(pixels, kInf);
  image.object_id.assign(pixels, kNoObject);
  image.lambda.assign(pixels, 0.f);
  return image;
}

}  // namespace

Image render(const Scene& scene, const PinholeCamera& camera, const Lighting& lighting,
             const RenderSettings& settings, RenderStats* stats, Device* device) {
  ThinLensCamera lens;
  lens.pinhole = camera;
  return render(scene, lens, lighting, settings, stats, device);
}

Image render(const Scene& scene, const ThinLensCamera& camera, const Lighting& lighting,
             const RenderSettings& settings, RenderStats* stats, Device* device) {
  detail::validate(scene, camera, lighting, settings);
  const int frame_width = camera.pinhole.width, frame_height = camera.pinhole.height;
  const PixelRegion region =
      settings.region.empty() ? PixelRegion{0, 0, frame_width, frame_height} : settings.region;
  Image image = blank_image(region, frame_width, frame_height);
  const int width = image.width, height = image.height;
  const size_t pixels = static_cast<size_t>(width) * static_cast<size_t>(height);

  tbb::task_arena arena(settings.threads > 0 ? settings.threads : tbb::task_arena::automatic);
  RenderStats local;
  arena.execute([&] {
    FlushDenormalsScope denormals;  // this thread builds the BVH and also runs tiles
    const auto build_start = std::chrono::steady_clock::now();
    EmbreeContext embree(device ? &device->state() : nullptr);
    // The whole frame's rays, never the region's: every tile of a frame builds the same BVH.
    const double samples = static_cast<double>(frame_width) * frame_height *
                           settings.samples_per_axis * settings.samples_per_axis;
    const double rays_per_hit = 1.0 + (settings.shadows ? 1.0 : 0.0) + settings.sky_samples;
    const BvhQuality quality = resolve_bvh_quality(settings.bvh_quality, samples * rays_per_hit,
                                                   detail::bvh_primitives(scene));
    const BuiltScene built = detail::build_scene(embree, scene, quality);
    local.bvh_quality = quality;
    local.build_seconds = seconds_since(build_start);
    local.geometry_bytes = built.result.geometry_bytes;
    local.copied_geometry_bytes = built.result.copied_bytes;
    local.triangles = built.result.triangles;
    local.quads = built.result.quads;
    local.curve_segments = built.result.curve_segments;
    local.instances = built.result.instances;

    const bool secondary = settings.shadows || settings.sky_samples > 0;
    const float spread = 1.f / (camera_frame(camera.pinhole).focal_pixels *
                                static_cast<float>(settings.samples_per_axis));
    const Tracer tracer{embree.scene(),
                        &built,
                        CameraRays(camera),
                        normalize(lighting.sun_direction),
                        lighting,
                        settings,
                        secondary,
                        built.result.partial_visibility,
                        built.result.path_shares,
                        spread};
    const SamplePattern pattern(settings.samples_per_axis);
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
        const int x0 = region.x0 + (t % tiles_x) * ts, y0 = region.y0 + (t / tiles_x) * ts;
        rays += render_tile(tracer, pattern, x0, y0, std::min(x0 + ts, region.x1),
                            std::min(y0 + ts, region.y1), image);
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
