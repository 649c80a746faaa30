// Reading and writing Images with OpenImageIO.
#pragma once

#include <string>

#include "render/image.h"

namespace thicket::render {

// The format follows the extension:
//   .exr: 32-bit float R,G,B plus A, Z (depth), id (32-bit unsigned) and lambda (float) for each
//         channel the image has (non-empty); lossless (zip), so floats round-trip exactly.
//   .png: 8-bit sRGB RGB (standard sRGB transfer curve; values clamped to [0, 1], NaN -> 0).
//   anything else OpenImageIO can write: float RGB.
// The image is written to a temporary file in the same folder and renamed into place, so a failed
// write never leaves a partial image and never touches an existing file at `path`.
// Throws std::invalid_argument if the image's channel sizes are inconsistent and
// std::runtime_error naming the path and the problem if writing fails.
void write_image(const std::string& path, const Image& image);

// Reads any format OpenImageIO reads. rgb is linear (8/16-bit PNGs are decoded from sRGB; one
// channel is replicated to grey); alpha, depth, object_id and lambda are filled when the file has
// channels A, Z, id and lambda, otherwise left empty. Throws std::runtime_error naming the path and
// the problem.
Image read_image(const std::string& path);

}  // namespace thicket::render
