// render(): builds an Embree scene from plain geometry (triangles, quads, curves, instances of
// prototypes) and traces it with stratified jittered samples in parallel tiles. The image depends
// only on (scene, camera, lighting, settings), never on the thread count or tile order.
#pragma once

#include <cstddef>
#include <cstdint>

#include "render/bvh_quality.h"
#include "render/camera.h"
#include "render/device.h"
#include "render/image.h"
#include "render/lighting.h"
#include "render/mesh.h"
#include "render/thin_lens_camera.h"

namespace thicket::render {

// Pixels [x0, x1) x [y0, y1) of the frame, in pixels from its top-left corner.
struct PixelRegion {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool empty() const { return x1 <= x0 || y1 <= y0; }
};

struct RenderSettings {
  int samples_per_axis = 4;  // N: N x N stratified jittered samples per pixel (k_max = N*N for the
                             // paper's Eq 23); >= 1
  uint64_t seed = 0;         // every random number is a hash of (seed, pixel, sample, dimension)
  int tile_size = 16;        // pixels per tile side; >= 1; affects speed only, never the image
  bool shadows = true;       // false: the sun is never occluded
  int sky_samples = 1;   // cosine-weighted sky-visibility rays per camera sample; 0 = unoccluded
                         // sky (visibility exactly 1)
  int threads = 0;       // 0 = all cores (tbb::task_arena); affects speed only
  bool progress = true;  // a progress bar on stderr, drawn only when stderr is a terminal and the
                         // render has run for a second; never changes the image
  PixelRegion region;    // empty = the whole frame; otherwise only these pixels are traced and the
                         // image is the region alone (Image::x, y, full_width, full_height say
                         // where). Every pixel's samples are seeded by the pixel, so the region's
                         // pixels are bit-identical to the same pixels of a whole-frame render.
                         // Must lie inside the camera's frame.
  BvhQuality bvh_quality = BvhQuality::kAuto;  // Embree's build (bvh_quality.h); kAuto decides by
                                               // the whole frame's rays per primitive, never the
                                               // region's, so a tile builds the frame's BVH
};

struct RenderStats {
  double build_seconds = 0, trace_seconds = 0;
  size_t geometry_bytes = 0;     // vertex + index buffers handed to Embree
  size_t embree_peak_bytes = 0;  // peak from the Embree device memory monitor callback
  uint64_t rays = 0;             // all rays traced (camera + shadow + sky)
  double rays_per_second = 0;    // rays / trace_seconds
  size_t triangles = 0;
  size_t copied_geometry_bytes = 0;  // vertex bytes copied because positions had no spare capacity
                                     // for Embree's 16-byte reads (see triangle_mesh.h); curve
                                     // control points are always shared; 0 = all shared
  size_t quads = 0, curve_segments = 0;  // top level plus each used prototype once
  size_t instances = 0;                  // instances traced (a BVH leaf each, no geometry copy)
  uint64_t primary_rays = 0;             // camera rays alone (rays - primary_rays = shadow + sky)
  BvhQuality bvh_quality = BvhQuality::kMedium;  // the quality built (never kAuto)
  double trace_cpu_seconds = 0;  // CPU time of the whole process while tracing: on cores shared
                                 // with other work this, not trace_seconds, measures the cost
};

// Shading is Lambertian and two-sided: at a hit with albedo rho and normal n (facing the ray),
//   L = rho/pi * E_sun * max(0, n.l) * V_sun + rho * L_sky * V_sky,
// V_sun = sun visibility (1 if !shadows), V_sky = fraction of cosine-weighted sky rays unoccluded
// (1 if sky_samples == 0). Camera rays that miss return sky_radiance. Pixels average their
// samples (box filter). n is the shading normal: on a triangle or quad mesh with vertex_normals
// the normals interpolated with Embree's hit coordinates (smooth shading, through instances and
// motion alike), otherwise the face's geometric normal (flat, as a mesh without normals always
// renders). The geometric normal still decides the side (two-sided: the vertex normals are turned
// to the side of the geometric normal facing the ray) and offsets the secondary rays' origin; on a
// smooth mesh that origin is also moved out to the smooth surface through the face's corners
// (Hanika 2021, render/shading_normal.h), so a coarse mesh's shadow terminator follows the smooth
// shading instead of stepping from face to face. Every primitive is shaded alike: triangles and quads with their face (or
// vertex) colours, curves with their segment colours and Embree's normal (a flat ribbon's normal
// faces the ray), instances with their prototype's colours and normals transformed to world space.
// Secondary rays from a curve skip a few of its radii, so a ribbon never shadows itself.
// Shadow and sky rays of a sample see the scene at the sample's time. Geometry may be seen by the
// camera only, by secondary rays only, or by a share of the secondary rays (RayVisibility,
// ray_visibility.h): a simplified aggregate's occluder set (stochastic/occluders.h).
//
// Throws std::invalid_argument for invalid settings, camera or meshes (sizes, out-of-range
// indices; the message names the mesh) and std::runtime_error with Embree's message if Embree
// fails. `stats` may be null. `device`: an Embree device kept across the frames of an
// animation (device.h), or null for one of this call's own; the image is the same either way.
Image render(const Scene& scene, const PinholeCamera& camera, const Lighting& lighting,
             const RenderSettings& settings, RenderStats* stats = nullptr,
             Device* device = nullptr);

// The same with depth of field and motion blur (thin_lens_camera.h). The pinhole overload is this
// one with lens_radius 0 and a closed shutter at frame time 0, and gives the same image.
Image render(const Scene& scene, const ThinLensCamera& camera, const Lighting& lighting,
             const RenderSettings& settings, RenderStats* stats = nullptr,
             Device* device = nullptr);

}  // namespace thicket::render
