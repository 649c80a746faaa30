#include "hybrid/cli/frame_tiles.h"

#include <cstdio>
#include <filesystem>

#include "hybrid/input_error.h"

namespace thicket::hybrid::cli {

std::string frame_path(const std::string& pattern, long frame) {
  const size_t first = pattern.find('#');
  char number[32];
  if (first == std::string::npos) {
    std::snprintf(number, sizeof number, ".%04ld", frame);
    const std::filesystem::path p(pattern);
    return (p.parent_path() / (p.stem().string() + number + p.extension().string())).string();
  }
  size_t last = first;
  while (last + 1 < pattern.size() && pattern[last + 1] == '#') ++last;
  std::snprintf(number, sizeof number, "%0*ld", static_cast<int>(last - first + 1), frame);
  return pattern.substr(0, first) + number + pattern.substr(last + 1);
}

std::pair<long, long> parse_frames(const std::string& text) {
  const size_t colon = text.find(':');
  try {
    size_t used = 0;
    const long a = std::stol(text.substr(0, colon), &used);
    if (colon == std::string::npos) return {a, a};
    const long b = std::stol(text.substr(colon + 1));
    if (b < a) throw std::invalid_argument("empty range");
    return {a, b};
  } catch (const std::exception&) {
    throw InputError("--frames " + text + ": expected A:B with integers A <= B");
  }
}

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
