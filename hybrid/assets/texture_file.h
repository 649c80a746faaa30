// The image files behind cards' textures, read and written through OpenImageIO. The only place
// hybrid/assets/ calls it: a program that never needs a texture (thicket-simplify, hybrid/lean/)
// links deferring replacements of these two functions instead, and so loads none of
// OpenImageIO's ~260 shared libraries.
#pragma once

#include <string>
#include <vector>

namespace thicket::hybrid {

struct TextureTexels {
  int width = 0, height = 0, channels = 0;
  bool srgb = false;       // 8- or 16-bit integer texels without another colour space, or sRGB
  int alpha_channel = -1;  // the file's own alpha channel, -1 if it names none
  std::vector<float> data;  // row by row from the top, `channels` floats a texel
};

// Reads `path` as the renderer's TextureSystem reads it: floats, alpha associated
// (premultiplied). Throws InputError naming the file when it cannot be read.
TextureTexels read_texture_texels(const std::string& path);

// Writes a width x height image of linear RGBA (premultiplied, 4 floats a texel, row by row from
// the top) to `path` as half floats with alpha channel 3. Returns "" or OpenImageIO's error.
std::string write_linear_rgba_half(const std::string& path, int width, int height,
                                   const std::vector<float>& rgba);

}  // namespace thicket::hybrid
