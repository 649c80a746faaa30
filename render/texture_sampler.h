// internal: render()'s textures. One OpenImageIO TextureSystem per render() call (its own cache,
// never the process-wide shared one, so no other user's files or settings reach the image), the
// textured geometries' bindings (handles resolved once at build time), the albedo lookup at a
// camera hit and the Embree filter function that makes alpha-masked texels holes.
//
// Determinism: a lookup's value depends only on the file and the lookup's arguments (s, t and
// the footprint, all functions of the ray), never on what the cache holds or which thread asks;
// each thread uses its own Perthread handle. Not part of the public API.
#pragma once

#include <embree3/rtcore.h>

#include <cstdint>
#include <deque>
#include <memory>
#include <string>
#include <vector>

#include "render/embree_device.h"
#include "render/shading_normal.h"
#include "render/texture.h"
#include "render/vec3.h"

namespace thicket::render::detail {

class TextureSampler;

// One textured triangle or quad mesh: what its lookups need. Handles are opaque
// (OIIO::TextureSystem::TextureHandle*) so that OpenImageIO's headers stay in one .cpp.
struct TextureBinding {
  const TextureSampler* sampler = nullptr;
  void* albedo = nullptr;   // null: no albedo texture
  void* alpha = nullptr;    // null: opaque (no filter function installed)
  int albedo_channels = 3;  // 1 (grey), 3, or 4 (RGBA: filtered premultiplied)
  int alpha_channel = 0;
  bool albedo_srgb = false;
  float alpha_cutoff = 0.5f;
  bool quads = false;  // indices hold 4 per primitive (Embree quad hit coordinates)
  const std::vector<float>* positions = nullptr;  // frame time 0, in the geometry's own space
  const std::vector<float>* texcoords = nullptr;  // 2 per vertex
  const std::vector<uint32_t>* indices = nullptr;
  std::string name, albedo_file, alpha_file;  // for the message of a failed lookup
};

class TextureSampler {
 public:
  // A lookup that fails (the file's pixels cannot be read) is recorded as a render::TextureError
  // naming the file, the first one only, and the frame goes on: in failures(), or in the frame's
  // record once report_failures_to() names it (build_scene names its EmbreeContext's, whose
  // check after tracing throws it).
  TextureSampler();
  ~TextureSampler();
  TextureSampler(const TextureSampler&) = delete;
  TextureSampler& operator=(const TextureSampler&) = delete;

  // A binding for a mesh's textures, kept at a stable address until the sampler is destroyed.
  // Throws std::invalid_argument naming `name` and the file when an image cannot be read.
  const TextureBinding* bind(const SurfaceTexture& texture, const std::vector<float>& positions,
                             const std::vector<float>& texcoords,
                             const std::vector<uint32_t>& indices, bool quads,
                             const std::string& name);

  void* system() const { return system_; }  // the OIIO::TextureSystem*
  uint64_t serial() const { return serial_; }
  // Records a failed lookup in `binding`'s albedo or alpha file (see the constructor).
  void lookup_failed(const TextureBinding& binding, bool albedo) const;
  void report_failures_to(FrameFailure& failures) { failures_ = &failures; }
  FrameFailure& failures() const { return *failures_; }

 private:
  void* system_ = nullptr;
  uint64_t serial_ = 0;  // unique per sampler: keys each thread's cached Perthread handle
  mutable FrameFailure own_failures_;
  FrameFailure* failures_ = &own_failures_;
  std::deque<TextureBinding> bindings_;
};

// The texture coordinates (s, t) of a hit, in OpenImageIO's convention (t = 1 - v: t runs down
// the image), from Embree's hit coordinates on primitive prim.
HitCorners texture_corners(const TextureBinding& b, unsigned prim, float u, float v);

// The albedo texture's linear RGB at a hit, filtered over a footprint of `footprint` world units
// (the ray's width there; 0 = the finest level). Used only on textured hits.
Vec3f texture_albedo(const TextureBinding& b, unsigned prim, float u, float v, float footprint);

// The alpha test (the finest level, bilinear: the mask's exact shape at any distance, so that
// coverage is antialiased by the pixel's samples and not by blurring the mask): true when the
// hit is a hole.
bool alpha_hole(const TextureBinding& b, unsigned prim, float u, float v);

// Embree's intersection and occlusion filter for alpha-masked geometry; its geometry user data is
// the TextureBinding.
void alpha_filter(const RTCFilterFunctionNArguments* args);

}  // namespace thicket::render::detail
