// render()'s textures through OpenImageIO's TextureSystem (see texture_sampler.h).
#include "render/texture_sampler.h"

#include <OpenImageIO/texture.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <stdexcept>

#include "render/vec_math.h"

namespace thicket::render::detail {
namespace {

using OIIO::TextureOpt;
using OIIO::TextureSystem;

std::atomic<uint64_t> next_serial{1};

TextureSystem* ts(const TextureBinding& b) {
  return static_cast<TextureSystem*>(b.sampler->system());
}

// The calling thread's Perthread for this sampler: fetched once per thread and sampler (the
// TextureSystem keeps it thread-specific; the serial tells a new sampler at a reused address).
TextureSystem::Perthread* perthread(const TextureBinding& b) {
  thread_local uint64_t serial = 0;
  thread_local TextureSystem::Perthread* info = nullptr;
  if (serial != b.sampler->serial()) {
    info = ts(b)->get_perthread_info();
    serial = b.sampler->serial();
  }
  return info;
}

float srgb_to_linear(float c) {
  c = std::clamp(c, 0.f, 1.f);
  return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

// Whether an albedo image's values are sRGB-encoded: an 8- or 16-bit image is, unless its colour
// space names a linear one ("linear", "scene_linear", "lin_srgb", ...). Untagged, "sRGB" and
// the "GammaX.Y" that OpenImageIO gives a PNG with only a gAMA chunk (what most painting tools
// write) are all decoded with the sRGB curve. Float and half images are linear (texture.h).
bool srgb_encoded(const OIIO::ImageSpec& spec) {
  const bool integer = spec.format.basetype == OIIO::TypeDesc::UINT8 ||
                       spec.format.basetype == OIIO::TypeDesc::UINT16;
  if (!integer) return false;
  const std::string space = OIIO::Strutil::lower(spec.get_string_attribute("oiio:ColorSpace"));
  return space.find("linear") == std::string::npos && !OIIO::Strutil::starts_with(space, "lin_");
}

TextureOpt options(int first_channel) {
  TextureOpt opt;
  opt.firstchannel = first_channel;
  opt.swrap = opt.twrap = TextureOpt::WrapPeriodic;
  return opt;
}

// The st of the three corners of the hit's triangle and its barycentric weights.
struct StHit {
  HitCorners corners;
  float s[3], t[3];
  float st_s, st_t;  // at the hit
};

StHit st_hit(const TextureBinding& b, unsigned prim, float u, float v) {
  StHit h;
  h.corners =
      b.quads ? quad_corners(*b.indices, prim, u, v) : triangle_corners(*b.indices, prim, u, v);
  h.st_s = h.st_t = 0.f;
  for (int i = 0; i < 3; ++i) {
    const float* uv = &(*b.texcoords)[2 * size_t{h.corners.corner[i]}];
    h.s[i] = uv[0];
    h.t[i] = 1.f - uv[1];  // OBJ's v runs up the image, OpenImageIO's t down
    h.st_s += h.corners.w[i] * h.s[i];
    h.st_t += h.corners.w[i] * h.t[i];
  }
  return h;
}

}  // namespace

TextureSampler::TextureSampler() : serial_(next_serial++) {
  TextureSystem* system = TextureSystem::create(/*shared=*/false);
  // Untiled, unmipped images (PNG, JPEG) are mipmapped on the fly: the same levels every time.
  system->attribute("automip", 1);
  system->attribute("max_memory_MB", 512.f);
  system_ = system;
}

TextureSampler::~TextureSampler() { TextureSystem::destroy(static_cast<TextureSystem*>(system_)); }

void TextureSampler::lookup_failed(const TextureBinding& b, bool albedo) const {
  // The calling thread's error message (taking it also clears it: errors do not pile up over
  // the frame's other failing lookups).
  const std::string error = static_cast<TextureSystem*>(system_)->geterror();
  if (failures_->failed()) return;
  const std::string& file = albedo ? b.albedo_file : b.alpha_file;
  failures_->record(std::make_exception_ptr(
      TextureError("render: " + b.name + ": cannot read the " + (albedo ? "albedo" : "alpha") +
                   " texture '" + file + "'" + (error.empty() ? "" : ": " + error))));
}

const TextureBinding* TextureSampler::bind(const SurfaceTexture& texture,
                                           const std::vector<float>& positions,
                                           const std::vector<float>& texcoords,
                                           const std::vector<uint32_t>& indices, bool quads,
                                           const std::string& name) {
  auto* system = static_cast<TextureSystem*>(system_);
  TextureBinding b;
  b.sampler = this;
  b.quads = quads;
  b.positions = &positions;
  b.texcoords = &texcoords;
  b.indices = &indices;
  b.alpha_cutoff = texture.alpha_cutoff;
  b.name = name;
  b.albedo_file = texture.albedo;
  b.alpha_file = texture.alpha;
  auto open = [&](const std::string& file, const char* what) {
    TextureSystem::TextureHandle* handle = system->get_texture_handle(OIIO::ustring(file));
    const OIIO::ImageSpec* spec =
        handle && system->good(handle) ? system->imagespec(handle) : nullptr;
    if (!spec) {
      std::string error = system->geterror();
      throw TextureError("render: " + name + ": cannot read the " + what + " texture '" + file +
                         "'" + (error.empty() ? "" : ": " + error));
    }
    return std::make_pair(handle, spec);
  };
  if (!texture.albedo.empty()) {
    const auto [handle, spec] = open(texture.albedo, "albedo");
    b.albedo = handle;
    b.albedo_channels = spec->nchannels >= 3 ? 3 : 1;
    b.albedo_srgb = srgb_encoded(*spec);
    // An albedo with its own alpha is filtered premultiplied (OpenImageIO associates the alpha
    // of PNG and TGA files on reading; EXR and TIFF store it so): the colour is the filtered
    // colour over the filtered alpha, the alpha-weighted mean of the texels in the footprint,
    // never the colour of transparent texels that coarser levels would otherwise mix in.
    if (spec->nchannels == 4 && (spec->alpha_channel == 3 || spec->alpha_channel < 0)) {
      b.albedo_channels = 4;
    }
  }
  if (!texture.alpha.empty()) {
    const auto [handle, spec] = open(texture.alpha, "alpha");
    b.alpha = handle;
    if (spec->alpha_channel >= 0) {
      b.alpha_channel = spec->alpha_channel;
    } else if (spec->nchannels == 2 || spec->nchannels == 4) {
      b.alpha_channel = spec->nchannels - 1;
    } else {
      b.alpha_channel = 0;
    }
  }
  bindings_.push_back(b);
  return &bindings_.back();
}

HitCorners texture_corners(const TextureBinding& b, unsigned prim, float u, float v) {
  return st_hit(b, prim, u, v).corners;
}

Vec3f texture_albedo(const TextureBinding& b, unsigned prim, float u, float v, float footprint) {
  if (!b.albedo) return {1.f, 1.f, 1.f};
  const StHit h = st_hit(b, prim, u, v);
  // The footprint in texture space: the world footprint times the texture's scale on this
  // triangle, sqrt(st area / world area) (isotropic: the pixel filter is a box of one sample).
  const Vec3f p0 = vertex_at(*b.positions, {}, h.corners.corner[0], 0.f);
  const Vec3f p1 = vertex_at(*b.positions, {}, h.corners.corner[1], 0.f);
  const Vec3f p2 = vertex_at(*b.positions, {}, h.corners.corner[2], 0.f);
  const float world_area = length(cross(p1 - p0, p2 - p0));
  const float st_area =
      std::fabs((h.s[1] - h.s[0]) * (h.t[2] - h.t[0]) - (h.s[2] - h.s[0]) * (h.t[1] - h.t[0]));
  const float scale = world_area > 0.f ? std::sqrt(st_area / world_area) : 0.f;
  const float d = std::isfinite(footprint * scale) ? footprint * scale : 0.f;
  TextureOpt opt = options(0);
  float rgb[4] = {0.f, 0.f, 0.f, 1.f};
  if (!ts(b)->texture(static_cast<TextureSystem::TextureHandle*>(b.albedo), perthread(b), opt,
                      h.st_s, h.st_t, d, 0.f, 0.f, d, b.albedo_channels, rgb)) {
    b.sampler->lookup_failed(b, true);
    return {1.f, 1.f, 1.f};  // the frame fails (TextureSampler's constructor)
  }
  if (b.albedo_channels == 1) rgb[1] = rgb[2] = rgb[0];
  // A float image may hold NaN, infinities or negative values (an EXR from a simulation or a
  // bad bake): they read as 0, and the colour is a reflectance, [0, 1], so that no texel can
  // make a pixel non-finite or brighter than white.
  for (float& c : rgb) c = std::isfinite(c) ? c : 0.f;
  if (b.albedo_channels == 4) {  // premultiplied: the alpha-weighted mean colour
    // Below kMinAlpha the footprint is all but transparent and the quotient only noise (or,
    // for colour not premultiplied in the file, unbounded): black, as for alpha 0.
    constexpr float kMinAlpha = 1e-6f;
    const float inv = rgb[3] > kMinAlpha ? 1.f / rgb[3] : 0.f;
    for (int c = 0; c < 3; ++c) rgb[c] *= inv;
  }
  for (float& c : rgb) c = std::clamp(c, 0.f, 1.f);
  if (b.albedo_srgb) {
    for (float& c : rgb) c = srgb_to_linear(c);
  }
  return {rgb[0], rgb[1], rgb[2]};
}

bool alpha_hole(const TextureBinding& b, unsigned prim, float u, float v) {
  if (!b.alpha) return false;
  const StHit h = st_hit(b, prim, u, v);
  TextureOpt opt = options(b.alpha_channel);
  opt.mipmode = TextureOpt::MipModeNoMIP;
  opt.interpmode = TextureOpt::InterpBilinear;
  float a = 1.f;
  if (!ts(b)->texture(static_cast<TextureSystem::TextureHandle*>(b.alpha), perthread(b), opt,
                      h.st_s, h.st_t, 0.f, 0.f, 0.f, 0.f, 1, &a)) {
    b.sampler->lookup_failed(b, false);
    return false;  // the frame fails (TextureSampler's constructor)
  }
  if (!std::isfinite(a)) a = 0.f;  // a NaN or infinite texel is a hole, as alpha 0
  return a < b.alpha_cutoff;
}

void alpha_filter(const RTCFilterFunctionNArguments* args) {
  const auto* b = static_cast<const TextureBinding*>(args->geometryUserPtr);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] != -1) continue;
    if (alpha_hole(*b, RTCHitN_primID(args->hit, args->N, i), RTCHitN_u(args->hit, args->N, i),
                   RTCHitN_v(args->hit, args->N, i))) {
      args->valid[i] = 0;
    }
  }
}

}  // namespace thicket::render::detail
