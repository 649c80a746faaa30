// A part of a frame (render::is_part_of_frame) as an OpenEXR file, written with OpenEXR's own
// library rather than OpenImageIO (whose plugins cost a process 0.3-0.4 CPU s to load):
// what thicket-render (render_main.cpp) writes for `thicket render --tile` and `--region`, for
// thicket assemble to read. The channels and windows are render::write_image's (R, G, B 32-bit
// float, then A, Z, id (32-bit unsigned) and lambda for each channel the image has; the data
// window inside the display window of the frame), the pixels stored uncompressed, so every value
// reads back bit for bit; only the compression differs from thicket-engine's zip, a part being a
// file for assemble, not for keeping.
#pragma once

#include <string>

#include "render/image.h"

namespace thicket::hybrid::lean {

// The file's bytes: a single-part scanline OpenEXR file (Imf::OutputFile into memory), the
// channels above. Throws std::invalid_argument when the image's channel sizes do not match its
// width and height.
std::string exr_part_bytes(const render::Image& image);

}  // namespace thicket::hybrid::lean
