// Texture files through OpenImageIO (see texture_file.h).
#include "hybrid/assets/texture_file.h"

#include <OpenImageIO/imagebuf.h>

#include "hybrid/input_error.h"

namespace thicket::hybrid {

TextureTexels read_texture_texels(const std::string& path) {
  OIIO::ImageBuf buf(path);
  if (!buf.read(0, 0, true, OIIO::TypeDesc::FLOAT)) {
    throw InputError(path + ": cannot read the texture: " + buf.geterror());
  }
  TextureTexels t;
  const OIIO::ImageSpec& spec = buf.spec();
  t.width = spec.width;
  t.height = spec.height;
  t.channels = spec.nchannels;
  t.alpha_channel = spec.alpha_channel;
  const std::string space = buf.nativespec().get_string_attribute("oiio:ColorSpace");
  const auto base = buf.nativespec().format.basetype;
  const bool integer = base == OIIO::TypeDesc::UINT8 || base == OIIO::TypeDesc::UINT16;
  t.srgb = OIIO::Strutil::iequals(space, "sRGB") || (space.empty() && integer);
  t.data.resize(static_cast<size_t>(t.width) * t.height * t.channels);
  buf.get_pixels(OIIO::ROI::All(), OIIO::TypeDesc::FLOAT, t.data.data());
  return t;
}

std::string write_linear_rgba_half(const std::string& path, int width, int height,
                                   const std::vector<float>& rgba) {
  OIIO::ImageSpec spec(width, height, 4, OIIO::TypeDesc::HALF);
  spec.alpha_channel = 3;
  spec.attribute("oiio:ColorSpace", "Linear");
  OIIO::ImageBuf buf(spec);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      buf.setpixel(x, y, &rgba[4 * (static_cast<size_t>(y) * width + x)]);
    }
  }
  if (!buf.write(path)) return buf.geterror();
  return "";
}

}  // namespace thicket::hybrid
