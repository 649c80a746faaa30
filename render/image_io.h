// Reading and writing Images with OpenImageIO.
#pragma once

#include <string>

#include "render/image.h"

namespace thicket::render {

// The format follows the extension:
//   .exr: 32-bit float R,G,B plus A, Z (depth), id (32-bit unsigned) and lambda (float) for each
//         channel the image has (non-empty); lossless (zip), so floats round-trip exactly. A part
//         of a frame (is_part_of_frame, image.h) is stored as its data window (x, y, width,
//         height) inside the display window (full_width x full_height).
//   .png and every other display format OpenImageIO writes (.jpg, .bmp, .tga, ...): 8-bit sRGB
//        RGB (standard sRGB transfer curve; values clamped to [0, 1], NaN -> 0).
//   .hdr, .tif/.tiff, .pfm, .fits: float RGB, linear.
// Extensions are case-insensitive (.PNG is a PNG).
// The image is encoded in memory and written by files::write_file_atomically (every write
// checked, fsynced, renamed into place), so a failed write, a full disk or a kill never leaves a
// partial image and never touches an existing file at `path`.
// Throws std::invalid_argument if the image's channel sizes are inconsistent or a part of a frame
// is to be written in another format than EXR, and
// std::runtime_error naming the path and the problem if writing fails.
void write_image(const std::string& path, const Image& image);

// Whether OpenImageIO has a writer for the file type `path`'s extension names (case-insensitive).
bool image_format_writable(const std::string& path);

// The image as a display shows it: rgb clamped to [0, 1] and sRGB-encoded (the values an 8-bit
// PNG stores, as floats), for metrics comparable with tools that compare encoded values (idiff).
Image display_encoded(Image image);

// Reads any format OpenImageIO reads. rgb is linear (8/16-bit PNGs are decoded from sRGB; one
// channel is replicated to grey); alpha, depth, object_id and lambda are filled when the file has
// channels A, Z, id and lambda, otherwise left empty. x, y, full_width and full_height are the data
// window within the display window (a tile's place in its frame; 0, 0 and the size otherwise). Throws std::runtime_error naming the path and
// the problem.
Image read_image(const std::string& path);

}  // namespace thicket::render
