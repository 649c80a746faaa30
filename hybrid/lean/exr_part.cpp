#include "hybrid/lean/exr_part.h"

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <vector>

namespace thicket::hybrid::lean {
namespace {

// Little-endian, as the format is (and this machine: static_assert below).
static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "OpenEXR is little-endian");

template <typename T>
void put(std::string& out, T value) {
  out.append(reinterpret_cast<const char*>(&value), sizeof value);
}

void put_attribute(std::string& out, const char* name, const char* type, const std::string& value) {
  out += name;
  out += '\0';
  out += type;
  out += '\0';
  put(out, static_cast<int32_t>(value.size()));
  out += value;
}

std::string box2i(int x0, int y0, int x1, int y1) {
  std::string b;
  for (int v : {x0, y0, x1, y1}) put(b, static_cast<int32_t>(v));
  return b;
}

struct Channel {
  const char* name;
  int32_t type;        // 0 UINT, 2 FLOAT
  const void* values;  // one 4-byte value per pixel, row-major from the data window's top
  size_t stride;       // values per pixel (3 for colour, whose component is `values`)
};

}  // namespace

std::string exr_part_bytes(const render::Image& image) {
  const size_t w = static_cast<size_t>(image.width), h = static_cast<size_t>(image.height);
  const size_t pixels = w * h;
  if (image.width < 1 || image.height < 1 || image.rgb.size() != 3 * pixels) {
    throw std::invalid_argument("exr_part_bytes: the colour is not 3 values per pixel");
  }
  for (size_t size : {image.alpha.size(), image.depth.size(), image.object_id.size(),
                      image.lambda.size()}) {
    if (size != 0 && size != pixels) {
      throw std::invalid_argument("exr_part_bytes: a channel is not one value per pixel");
    }
  }
  // The format stores channels sorted by name (bytes): A B G R Z id lambda.
  std::vector<Channel> channels;
  if (!image.alpha.empty()) channels.push_back({"A", 2, image.alpha.data(), 1});
  channels.push_back({"B", 2, image.rgb.data() + 2, 3});
  channels.push_back({"G", 2, image.rgb.data() + 1, 3});
  channels.push_back({"R", 2, image.rgb.data(), 3});
  if (!image.depth.empty()) channels.push_back({"Z", 2, image.depth.data(), 1});
  if (!image.object_id.empty()) channels.push_back({"id", 0, image.object_id.data(), 1});
  if (!image.lambda.empty()) channels.push_back({"lambda", 2, image.lambda.data(), 1});

  std::string out;
  put(out, int32_t{20000630});  // magic
  put(out, int32_t{2});         // version 2, single-part scanline, short names
  std::string list;
  for (const Channel& c : channels) {
    list += c.name;
    list += '\0';
    put(list, c.type);
    put(list, uint8_t{0});           // pLinear
    list.append(3, '\0');            // reserved
    put(list, int32_t{1});           // x sampling
    put(list, int32_t{1});           // y sampling
  }
  list += '\0';
  const int full_w = image.full_width > 0 ? image.full_width : image.width;
  const int full_h = image.full_height > 0 ? image.full_height : image.height;
  put_attribute(out, "channels", "chlist", list);
  put_attribute(out, "compression", "compression", std::string(1, '\0'));  // none
  put_attribute(out, "dataWindow", "box2i",
                box2i(image.x, image.y, image.x + image.width - 1, image.y + image.height - 1));
  put_attribute(out, "displayWindow", "box2i", box2i(0, 0, full_w - 1, full_h - 1));
  put_attribute(out, "lineOrder", "lineOrder", std::string(1, '\0'));  // increasing y
  std::string f;
  put(f, 1.0f);
  put_attribute(out, "pixelAspectRatio", "float", f);
  std::string center;
  put(center, 0.0f);
  put(center, 0.0f);
  put_attribute(out, "screenWindowCenter", "v2f", center);
  put_attribute(out, "screenWindowWidth", "float", f);
  out += '\0';  // end of the header

  // The offset table, then one chunk per scanline: its y, its byte count, each channel's row.
  const size_t row_bytes = 4 * w * channels.size();
  const size_t table = out.size();
  out.resize(table + 8 * h);
  out.reserve(out.size() + h * (8 + row_bytes));
  std::vector<char> row(row_bytes);
  for (size_t r = 0; r < h; ++r) {
    const auto offset = static_cast<uint64_t>(out.size());
    std::memcpy(&out[table + 8 * r], &offset, sizeof offset);
    put(out, static_cast<int32_t>(image.y + static_cast<int>(r)));
    put(out, static_cast<int32_t>(row_bytes));
    char* at = row.data();
    for (const Channel& c : channels) {
      const char* base = static_cast<const char*>(c.values);
      for (size_t x = 0; x < w; ++x, at += 4) std::memcpy(at, base + 4 * c.stride * (r * w + x), 4);
    }
    out.append(row.data(), row.size());
  }
  return out;
}

}  // namespace thicket::hybrid::lean
