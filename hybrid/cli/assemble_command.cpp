// thicket assemble: each tile is an EXR whose data window says where it goes in the frame
// (render/image_io.h); the tiles must come from one frame (one frame size, one set of channels)
// and cover it exactly once. Pixels are copied unchanged, so the assembled frame is bit for bit
// the whole-frame render (every pixel's samples depend only on the pixel).
#include "hybrid/cli/assemble_command.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "hybrid/cli/cli_conventions.h"
#include "hybrid/diagnostics.h"
#include "hybrid/input_error.h"
#include "render/image_io.h"

namespace thicket::hybrid::cli {
namespace {

struct AssembleOptions {
  std::vector<std::string> tiles;
  std::string out;
  CommonFlags common;
};

struct Tile {
  std::string path;
  render::Image image;
};

std::string size_text(int w, int h) { return std::to_string(w) + " x " + std::to_string(h); }

// Which optional channels an image has, as a word list ("A Z id lambda").
std::string channel_names(const render::Image& image) {
  std::string names = "R G B";
  if (!image.alpha.empty()) names += " A";
  if (!image.depth.empty()) names += " Z";
  if (!image.object_id.empty()) names += " id";
  if (!image.lambda.empty()) names += " lambda";
  return names;
}

Tile read_tile(const std::string& path) {
  if (lower_extension(path) != ".exr") {
    throw InputError(path +
                     ": not an EXR tile (thicket render --tile writes .exr, whose data "
                     "window records the tile's place in the frame)");
  }
  try {
    return {path, render::read_image(path)};
  } catch (const std::runtime_error& e) {
    throw InputError(e.what());
  }
}

// Every tile belongs to the first tile's frame: the same frame size and channels, inside it.
void check_consistent(const std::vector<Tile>& tiles) {
  const render::Image& first = tiles[0].image;
  for (const Tile& t : tiles) {
    const render::Image& i = t.image;
    if (i.full_width != first.full_width || i.full_height != first.full_height) {
      throw InputError(t.path + ": a tile of a " + size_text(i.full_width, i.full_height) +
                       " frame, but " + tiles[0].path + " is of a " +
                       size_text(first.full_width, first.full_height) + " frame");
    }
    if (channel_names(i) != channel_names(first)) {
      throw InputError(t.path + ": channels " + channel_names(i) + ", but " + tiles[0].path +
                       " has " + channel_names(first));
    }
    if (i.x < 0 || i.y < 0 || i.x + i.width > i.full_width || i.y + i.height > i.full_height) {
      throw InputError(t.path + ": its pixels lie outside its " +
                       size_text(i.full_width, i.full_height) + " frame");
    }
  }
}

// Refuses tiles that overlap or leave pixels uncovered, naming the files and a pixel.
void check_coverage(const std::vector<Tile>& tiles, int width, int height) {
  std::vector<int> owner(static_cast<size_t>(width) * height, -1);
  for (size_t k = 0; k < tiles.size(); ++k) {
    const render::Image& i = tiles[k].image;
    for (int y = i.y; y < i.y + i.height; ++y) {
      for (int x = i.x; x < i.x + i.width; ++x) {
        int& o = owner[static_cast<size_t>(y) * width + x];
        if (o >= 0) {
          throw InputError(tiles[k].path + " and " + tiles[o].path + " overlap (both hold pixel " +
                           std::to_string(x) + ", " + std::to_string(y) + ")");
        }
        o = static_cast<int>(k);
      }
    }
  }
  for (size_t p = 0; p < owner.size(); ++p) {
    if (owner[p] >= 0) continue;
    throw InputError("a tile is missing: no tile holds pixel " + std::to_string(p % width) + ", " +
                     std::to_string(p / width) + " of the " + size_text(width, height) +
                     " frame (" + std::to_string(tiles.size()) + " tiles given)");
  }
}

// One channel of `image` (`count` values a pixel of `type`) as an OpenImageIO buffer over the
// image's own memory, its pixel (0, 0) at (0, 0): paste then writes straight into the frame's
// channels, at the offset it is given.
template <typename T>
OIIO::ImageBuf channel_buffer(const render::Image& image, std::vector<T>& values, int count,
                              OIIO::TypeDesc type) {
  return OIIO::ImageBuf(OIIO::ImageSpec(image.width, image.height, count, type), values.data());
}

template <typename T>
void paste_channel(render::Image& frame, std::vector<T>& to, render::Image& tile,
                   std::vector<T>& from, int count, OIIO::TypeDesc type) {
  if (from.empty()) return;
  OIIO::ImageBuf dst = channel_buffer(frame, to, count, type);
  const OIIO::ImageBuf src = channel_buffer(tile, from, count, type);
  if (!OIIO::ImageBufAlgo::paste(dst, tile.x, tile.y, 0, 0, src)) {
    throw std::runtime_error("pasting a tile: " + dst.geterror());
  }
}

// The frame, its channels those of the tiles, every pixel pasted from the tile that holds it.
render::Image paste_tiles(std::vector<Tile>& tiles) {
  const render::Image& first = tiles[0].image;
  render::Image frame;
  frame.width = frame.full_width = first.full_width;
  frame.height = frame.full_height = first.full_height;
  const size_t pixels = static_cast<size_t>(frame.width) * frame.height;
  frame.rgb.resize(3 * pixels);
  if (!first.alpha.empty()) frame.alpha.resize(pixels);
  if (!first.depth.empty()) frame.depth.resize(pixels);
  if (!first.object_id.empty()) frame.object_id.resize(pixels);
  if (!first.lambda.empty()) frame.lambda.resize(pixels);
  const OIIO::TypeDesc f = OIIO::TypeDesc::FLOAT;
  for (Tile& t : tiles) {
    render::Image& i = t.image;
    paste_channel(frame, frame.rgb, i, i.rgb, 3, f);
    paste_channel(frame, frame.alpha, i, i.alpha, 1, f);
    paste_channel(frame, frame.depth, i, i.depth, 1, f);
    paste_channel(frame, frame.object_id, i, i.object_id, 1, OIIO::TypeDesc::UINT32);
    paste_channel(frame, frame.lambda, i, i.lambda, 1, f);
    i = render::Image{};  // each tile's memory goes as soon as it is in the frame
  }
  return frame;
}

int run(const AssembleOptions& o) {
  o.common.apply();
  check_image_output(o.out, "-o", o.tiles);
  std::vector<Tile> tiles;
  for (const std::string& path : o.tiles) tiles.push_back(read_tile(path));
  check_consistent(tiles);
  const int width = tiles[0].image.full_width, height = tiles[0].image.full_height;
  check_coverage(tiles, width, height);
  const render::Image frame = paste_tiles(tiles);
  try {
    render::write_image(o.out, frame);
  } catch (const std::runtime_error& e) {
    throw InputError(e.what());
  }
  if (verbosity() != Verbosity::quiet) {
    std::cerr << "assembled " << o.out << " (" << size_text(width, height) << ") from "
              << o.tiles.size() << " tiles\n";
  }
  return 0;
}

}  // namespace

Command add_assemble_command(CLI::App& parent) {
  auto o = std::make_shared<AssembleOptions>();
  CLI::App* app = parent.add_subcommand(
      "assemble", "Join the EXR tiles of thicket render --tile (or --region) into their frame");
  app->add_option("tiles", o->tiles,
                  "Tiles (.exr from thicket render --tile I/N), each once, covering the frame")
      ->required();
  app->add_option("-o,--output", o->out,
                  "Output frame: .exr (every channel, bit for bit the tiles' pixels), .png, or "
                  "any format thicket render -o writes")
      ->required();
  o->common.add_to(app, false);
  return {app, [o] { return run(*o); }};
}

}  // namespace thicket::hybrid::cli
