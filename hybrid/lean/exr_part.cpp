#include "hybrid/lean/exr_part.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfIO.h>
#include <ImfOutputFile.h>

#include <cstdint>
#include <cstring>
#include <stdexcept>

namespace thicket::hybrid::lean {
namespace {

// OpenEXR's output stream into memory: the bytes go to files::write_file_atomically, so that a
// part is written to a temporary file and renamed into place as every other output.
class MemoryStream : public Imf::OStream {
 public:
  MemoryStream() : Imf::OStream("<memory>") {}
  void write(const char c[], int n) override {
    const size_t end = position_ + static_cast<size_t>(n);
    if (end > bytes_.size()) bytes_.resize(end);
    std::memcpy(&bytes_[position_], c, static_cast<size_t>(n));
    position_ = end;
  }
  uint64_t tellp() override { return position_; }
  void seekp(uint64_t position) override { position_ = static_cast<size_t>(position); }
  std::string take() { return std::move(bytes_); }

 private:
  std::string bytes_;
  size_t position_ = 0;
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
  const int full_w = image.full_width > 0 ? image.full_width : image.width;
  const int full_h = image.full_height > 0 ? image.full_height : image.height;
  const Imath::Box2i display(Imath::V2i(0, 0), Imath::V2i(full_w - 1, full_h - 1));
  const Imath::Box2i data(Imath::V2i(image.x, image.y),
                          Imath::V2i(image.x + image.width - 1, image.y + image.height - 1));
  // Uncompressed: a part is a file for thicket assemble, not for keeping, and is written and
  // read once.
  Imf::Header header(display, data, 1.f, Imath::V2f(0, 0), 1.f, Imf::INCREASING_Y,
                     Imf::NO_COMPRESSION);
  Imf::FrameBuffer frame;
  // OpenEXR addresses a slice by the pixel (x, y) of the data window, so each base points at
  // where pixel (0, 0) would be.
  const std::ptrdiff_t origin = std::ptrdiff_t(image.y) * image.width + image.x;
  auto add = [&](const char* name, Imf::PixelType type, const char* values, size_t stride) {
    header.channels().insert(name, Imf::Channel(type));
    const size_t x_stride = 4 * stride;
    frame.insert(name, Imf::Slice(type, const_cast<char*>(values) - origin * std::ptrdiff_t(x_stride),
                                  x_stride, x_stride * w));
  };
  const char* rgb = reinterpret_cast<const char*>(image.rgb.data());
  add("R", Imf::FLOAT, rgb, 3);
  add("G", Imf::FLOAT, rgb + 4, 3);
  add("B", Imf::FLOAT, rgb + 8, 3);
  if (!image.alpha.empty()) {
    add("A", Imf::FLOAT, reinterpret_cast<const char*>(image.alpha.data()), 1);
  }
  if (!image.depth.empty()) {
    add("Z", Imf::FLOAT, reinterpret_cast<const char*>(image.depth.data()), 1);
  }
  if (!image.object_id.empty()) {
    add("id", Imf::UINT, reinterpret_cast<const char*>(image.object_id.data()), 1);
  }
  if (!image.lambda.empty()) {
    add("lambda", Imf::FLOAT, reinterpret_cast<const char*>(image.lambda.data()), 1);
  }
  MemoryStream out;
  {
    Imf::OutputFile file(out, header, 1);  // one thread: the frame's threads have finished
    file.setFrameBuffer(frame);
    file.writePixels(image.height);
  }
  return out.take();
}

}  // namespace thicket::hybrid::lean
