#include "hybrid/cli/frame_tiles.h"

#include <cstdio>

#include "hybrid/input_error.h"

namespace thicket::hybrid::cli {

TileIndex parse_tile(const std::string& text) {
  TileIndex tile;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%d/%d%c", &tile.index, &tile.count, &tail) != 2 ||
      tile.count < 1 || tile.index < 0 || tile.index >= tile.count) {
    throw InputError("--tile " + text + ": expected I/N, tile I of N with 0 <= I < N (e.g. 0/4)");
  }
  return tile;
}

render::PixelRegion tile_region(const TileIndex& tile, int width, int height) {
  const long rows = (height + kTileRow - 1) / kTileRow;
  if (tile.count > rows) {
    throw InputError("--tile " + std::to_string(tile.index) + "/" + std::to_string(tile.count) +
                     ": a frame " + std::to_string(height) + " pixels high has " +
                     std::to_string(rows) + " rows of " + std::to_string(kTileRow) +
                     " pixels, so at most " + std::to_string(rows) + " tiles");
  }
  const long first = tile.index * rows / tile.count, end = (tile.index + 1) * rows / tile.count;
  render::PixelRegion region;
  region.x1 = width;
  region.y0 = static_cast<int>(first * kTileRow);
  region.y1 = tile.index + 1 == tile.count ? height : static_cast<int>(end * kTileRow);
  return region;
}

render::PixelRegion parse_region(const std::string& text, int width, int height) {
  render::PixelRegion r;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%d,%d,%d,%d%c", &r.x0, &r.y0, &r.x1, &r.y1, &tail) != 4) {
    throw InputError("--region " + text + ": expected x0,y0,x1,y1 (pixels [x0, x1) x [y0, y1))");
  }
  if (r.x0 < 0 || r.y0 < 0 || r.x1 > width || r.y1 > height || r.empty()) {
    throw InputError("--region " + text + ": must be a non-empty part of the " +
                     std::to_string(width) + " x " + std::to_string(height) +
                     " frame, 0 <= x0 < x1 <= " + std::to_string(width) +
                     ", 0 <= y0 < y1 <= " + std::to_string(height));
  }
  return r;
}

}  // namespace thicket::hybrid::cli
