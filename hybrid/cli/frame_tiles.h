// Splitting a frame into tiles that separate processes render (thicket render --tile I/N or
// --region) and thicket assemble joins again.
//
// The tiling of --tile I/N: N horizontal bands, each a run of whole rows of the renderer's
// 16-pixel tiles (RenderSettings::tile_size), as even as rows allow: with R = ceil(height / 16)
// rows, band I holds rows [floor(I R / N), floor((I + 1) R / N)), the last band ending at the
// frame's bottom. Bands keep each process's work in the renderer's own tiles, need no more than
// R processes (N <= R), and cover every pixel exactly once for any N, whether or not it divides
// the height.
#pragma once

#include <string>
#include <utility>

#include "render/renderer.h"

namespace thicket::hybrid::cli {

// The rows of 16 pixels a band is made of.
inline constexpr int kTileRow = 16;

struct TileIndex {
  int index = 0, count = 1;  // tile I of N, 0 <= I < N
};

// The output path of one frame of an animation (render --frames): a run of '#' in the name
// becomes the frame number, zero-padded to its length ("f####.png" -> "f0012.png"); without one,
// ".NNNN" goes before the extension.
std::string frame_path(const std::string& pattern, long frame);

// "A:B" (or "A") with integers A <= B: the first and last frame; throws InputError naming --frames.
std::pair<long, long> parse_frames(const std::string& text);

// "I/N" with 0 <= I < N; throws InputError naming --tile.
TileIndex parse_tile(const std::string& text);

// Band I of N of a width x height frame (the tiling above); throws InputError naming --tile when
// the frame has fewer than N rows of 16 pixels.
render::PixelRegion tile_region(const TileIndex& tile, int width, int height);

// "x0,y0,x1,y1": pixels [x0, x1) x [y0, y1), checked against the frame; throws InputError naming
// --region.
render::PixelRegion parse_region(const std::string& text, int width, int height);

}  // namespace thicket::hybrid::cli
