// The functions of thicket-engine that thicket-render (render_main.cpp) does not link, in place of
// the definitions in render/image_io.cpp, render/texture_sampler.cpp and
// hybrid/assets/texture_file.cpp (OpenImageIO), which are then not linked: a part of a frame is
// written as exr_part.h writes it; anything else (another image, a texture to read or write)
// hands the whole run over to the engine when reached, before any output is written. (If
// another of those files' functions were needed, the link would fail on duplicate definitions.)
#include <string>
#include <vector>

#include "files/atomic_file.h"
#include "hybrid/assets/texture_file.h"
#include "hybrid/cli/cli_conventions.h"
#include "hybrid/cli/texture_support.h"
#include "hybrid/lean/exr_part.h"
#include "hybrid/lean/hand_over.h"
#include "render/image_io.h"
#include "render/texture_sampler.h"

namespace thicket::hybrid {

TextureTexels read_texture_texels(const std::string& /*path*/) { lean::hand_over_to_engine(); }

std::string write_linear_rgba_half(const std::string& /*path*/, int /*width*/, int /*height*/,
                                   const std::vector<float>& /*rgba*/) {
  lean::hand_over_to_engine();
}

namespace cli {

// A textured object is the engine's to render (render/texture_sampler.h, OpenImageIO), told
// before any frame is planned.
void require_texture_support(const std::vector<PreparedObject>& objects) {
  for (const PreparedObject& o : objects) {
    if (!o.texture.empty() || !o.aggregate_texture.empty()) lean::hand_over_to_engine();
  }
}

}  // namespace cli
}  // namespace thicket::hybrid

namespace thicket::render {

bool image_format_writable(const std::string& path) {
  if (hybrid::cli::lower_extension(path) == ".exr") return true;
  hybrid::lean::hand_over_to_engine();
}

void write_image(const std::string& path, const Image& image) {
  if (!is_part_of_frame(image) || hybrid::cli::lower_extension(path) != ".exr") {
    hybrid::lean::hand_over_to_engine();
  }
  files::write_file_atomically(path, hybrid::lean::exr_part_bytes(image));
}

}  // namespace thicket::render

// The renderer's textures: a sampler is made only for a textured mesh, which
// require_texture_support has handed to the engine already; none of these is reached.
namespace thicket::render::detail {

TextureSampler::TextureSampler() { hybrid::lean::hand_over_to_engine(); }
TextureSampler::~TextureSampler() = default;

const TextureBinding* TextureSampler::bind(const SurfaceTexture& /*texture*/,
                                           const std::vector<float>& /*positions*/,
                                           const std::vector<float>& /*texcoords*/,
                                           const std::vector<uint32_t>& /*indices*/,
                                           bool /*quads*/, const std::string& /*name*/) {
  hybrid::lean::hand_over_to_engine();
}

void TextureSampler::lookup_failed(const TextureBinding& /*binding*/, bool /*albedo*/) const {
  hybrid::lean::hand_over_to_engine();
}

HitCorners texture_corners(const TextureBinding& /*b*/, unsigned /*prim*/, float /*u*/,
                           float /*v*/) {
  hybrid::lean::hand_over_to_engine();
}

Vec3f texture_albedo(const TextureBinding& /*b*/, unsigned /*prim*/, float /*u*/, float /*v*/,
                     float /*footprint*/) {
  hybrid::lean::hand_over_to_engine();
}

bool alpha_hole(const TextureBinding& /*b*/, unsigned /*prim*/, float /*u*/, float /*v*/) {
  hybrid::lean::hand_over_to_engine();
}

void alpha_filter(const RTCFilterFunctionNArguments* /*args*/) {
  hybrid::lean::hand_over_to_engine();
}

}  // namespace thicket::render::detail
