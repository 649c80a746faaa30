// Image files through OpenImageIO: EXR keeps every channel exactly, PNG is for looking at.

#include "render/image_io.h"

#include <OpenImageIO/color.h>
#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include "files/atomic_file.h"

namespace thicket::render {
namespace {

namespace fs = std::filesystem;

std::string lower_extension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

[[noreturn]] void fail(const std::string& path, const std::string& problem) {
  throw std::runtime_error("image '" + path + "': " + problem);
}

void validate(const Image& image) {
  const size_t pixels = static_cast<size_t>(std::max(image.width, 0)) *
                        static_cast<size_t>(std::max(image.height, 0));
  if (image.width < 1 || image.height < 1) {
    throw std::invalid_argument("write_image: image has no pixels");
  }
  if (image.rgb.size() != 3 * pixels) {
    throw std::invalid_argument("write_image: rgb must hold 3 floats per pixel");
  }
  auto optional_ok = [pixels](size_t n) { return n == 0 || n == pixels; };
  if (!optional_ok(image.alpha.size()) || !optional_ok(image.depth.size()) ||
      !optional_ok(image.object_id.size()) || !optional_ok(image.lambda.size())) {
    throw std::invalid_argument(
        "write_image: alpha, depth, object_id and lambda must be empty or hold "
        "one value per pixel");
  }
}

// Interleaved pixels in each channel's own format, as OIIO's write_image(TypeUnknown) expects.
// Every channel here is 4 bytes wide (float or uint32), so a uint32 array holds them all.
struct PixelData {
  OIIO::ImageSpec spec;
  std::vector<uint32_t> words;
  OIIO::TypeDesc format = OIIO::TypeDesc::UNKNOWN;
};

PixelData exr_pixels(const Image& image) {
  const size_t pixels = image.rgb.size() / 3;
  std::vector<std::string> names = {"R", "G", "B"};
  std::vector<OIIO::TypeDesc> formats(3, OIIO::TypeDesc::FLOAT);
  const bool has_alpha = !image.alpha.empty(), has_depth = !image.depth.empty(),
             has_id = !image.object_id.empty(), has_lambda = !image.lambda.empty();
  auto add = [&](const char* name, OIIO::TypeDesc format) {
    names.push_back(name);
    formats.push_back(format);
  };
  if (has_alpha) add("A", OIIO::TypeDesc::FLOAT);
  if (has_depth) add("Z", OIIO::TypeDesc::FLOAT);
  if (has_id) add("id", OIIO::TypeDesc::UINT32);
  if (has_lambda) add("lambda", OIIO::TypeDesc::FLOAT);
  const int channels = static_cast<int>(names.size());

  PixelData data;
  data.spec = OIIO::ImageSpec(image.width, image.height, channels, OIIO::TypeDesc::FLOAT);
  data.spec.channelnames = names;
  data.spec.channelformats = formats;
  // A tile keeps its place in the frame as OpenEXR's data window inside the display window.
  data.spec.x = image.x;
  data.spec.y = image.y;
  data.spec.full_width = image.full_width > 0 ? image.full_width : image.width;
  data.spec.full_height = image.full_height > 0 ? image.full_height : image.height;
  data.spec.alpha_channel = has_alpha ? 3 : -1;
  data.spec.z_channel = has_depth ? (has_alpha ? 4 : 3) : -1;
  data.spec.attribute("compression", "zip");  // lossless: floats round-trip bit for bit
  // OpenImageIO stamps EXRs with the current time unless told otherwise; an empty value leaves the
  // attribute out, so the same image always gives the same file, byte for byte.
  data.spec.attribute("DateTime", "");
  data.words.resize(pixels * channels);
  for (size_t p = 0; p < pixels; ++p) {
    uint32_t* out = &data.words[p * channels];
    std::memcpy(out, &image.rgb[3 * p], 3 * sizeof(float));
    int c = 3;
    if (has_alpha) std::memcpy(&out[c++], &image.alpha[p], sizeof(float));
    if (has_depth) std::memcpy(&out[c++], &image.depth[p], sizeof(float));
    if (has_id) out[c++] = image.object_id[p];
    if (has_lambda) std::memcpy(&out[c++], &image.lambda[p], sizeof(float));
  }
  data.format = OIIO::TypeDesc::UNKNOWN;  // per-channel native formats
  return data;
}

PixelData display_pixels(const Image& image, bool srgb) {
  PixelData data;
  data.spec = OIIO::ImageSpec(image.width, image.height, 3,
                              srgb ? OIIO::TypeDesc::UINT8 : OIIO::TypeDesc::FLOAT);
  data.words.resize(image.rgb.size());
  float* out = reinterpret_cast<float*>(data.words.data());
  for (size_t i = 0; i < image.rgb.size(); ++i) {
    float v = image.rgb[i];
    if (srgb) {
      v = std::isnan(v) ? 0.f : std::clamp(v, 0.f, 1.f);
      v = OIIO::linear_to_sRGB(v);  // OIIO then quantises float -> uint8 with rounding
    }
    out[i] = v;
  }
  if (srgb) data.spec.attribute("oiio:ColorSpace", "sRGB");
  data.format = OIIO::TypeDesc::FLOAT;
  return data;
}

// Formats that hold scene-referred floats (linear light, above 1); every other format is for
// display and gets 8-bit sRGB, as PNG does (a JPEG of linear values looks dark).
bool holds_floats(const std::string& ext) {
  return ext == ".hdr" || ext == ".tif" || ext == ".tiff" || ext == ".pfm" || ext == ".fits";
}

// OpenImageIO's writer encodes the image into memory (an IOProxy), so the bytes reach the disk
// through files::write_file_atomically, which checks every write: OpenImageIO's PNG writer does
// not report a full disk. Writers without proxy support encode into a temporary file first.
std::string encoded_bytes(const std::string& path, const PixelData& data) {
  std::unique_ptr<OIIO::ImageOutput> out = OIIO::ImageOutput::create(path);
  if (!out) fail(path, "no writer for this file type: " + OIIO::geterror());
  std::vector<unsigned char> bytes;
  OIIO::Filesystem::IOVecOutput proxy(bytes);
  const bool in_memory = out->supports("ioproxy") && out->set_ioproxy(&proxy);
  const std::string scratch =
      in_memory ? path
                : (fs::path(path).parent_path() /
                   (".thk-encode-" + std::to_string(static_cast<long>(::getpid())) +
                    fs::path(path).extension().string()))
                      .string();
  auto remove_scratch = [&] {
    std::error_code ignored;
    if (!in_memory) fs::remove(scratch, ignored);
  };
  bool ok = out->open(scratch, data.spec) && out->write_image(data.format, data.words.data());
  ok = out->close() && ok;
  const std::string error = ok ? "" : out->geterror();
  out.reset();
  if (!ok) {
    remove_scratch();
    fail(path, "cannot encode: " + error);
  }
  if (in_memory) return std::string(bytes.begin(), bytes.end());
  std::ifstream in(scratch, std::ios::binary);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  remove_scratch();
  return text;
}

}  // namespace

bool image_format_writable(const std::string& path) {
  const std::string ext = lower_extension(path);
  if (ext.size() < 2) return false;
  return OIIO::ImageOutput::create(ext.substr(1)) != nullptr;
}

void write_image(const std::string& path, const Image& image) {
  validate(image);
  const std::string ext = lower_extension(path);
  if (is_part_of_frame(image) && ext != ".exr") {
    throw std::invalid_argument("write_image: '" + path +
                                "': a part of a frame (a tile) is written only as EXR, whose "
                                "data window records where it goes");
  }
  const PixelData data =
      ext == ".exr" ? exr_pixels(image) : display_pixels(image, !holds_floats(ext));
  files::write_file_atomically(path, encoded_bytes(path, data));  // its errors name the path
}

Image display_encoded(Image image) {
  for (float& v : image.rgb) v = OIIO::linear_to_sRGB(std::isnan(v) ? 0.f : std::clamp(v, 0.f, 1.f));
  return image;
}

Image read_image(const std::string& path) {
  std::unique_ptr<OIIO::ImageInput> in = OIIO::ImageInput::open(path);
  if (!in) fail(path, "cannot open: " + OIIO::geterror());
  const OIIO::ImageSpec spec = in->spec();
  if (spec.width < 1 || spec.height < 1 || spec.nchannels < 1 || spec.depth != 1) {
    fail(path, "not a 2D image with at least one channel");
  }
  // A header is a few bytes that can claim any size: what reading it would allocate (colour,
  // one channel at a time, and the optional channels: 8 floats a pixel) is checked against the
  // machine's memory before anything is allocated.
  const double needed = 32.0 * double(spec.width) * double(spec.height);
  const double memory = double(::sysconf(_SC_PHYS_PAGES)) * double(::sysconf(_SC_PAGE_SIZE));
  if (memory > 0 && needed > 0.5 * memory) {
    fail(path, "claims " + std::to_string(spec.width) + " x " + std::to_string(spec.height) +
                   " pixels, which needs " + std::to_string(needed / (1u << 30)) +
                   " GiB to read; this machine has " + std::to_string(memory / (1u << 30)) +
                   " GiB");
  }
  Image image;
  image.width = spec.width;
  image.height = spec.height;
  image.x = spec.x - spec.full_x;  // the data window within the display window (EXR tiles)
  image.y = spec.y - spec.full_y;
  image.full_width = spec.full_width;
  image.full_height = spec.full_height;
  const size_t pixels = static_cast<size_t>(spec.width) * static_cast<size_t>(spec.height);

  auto read_channel = [&](int channel, OIIO::TypeDesc format, void* out) {
    if (!in->read_image(0, 0, channel, channel + 1, format, out)) {
      fail(path, "cannot read channel " + spec.channelnames[channel] + ": " + in->geterror());
    }
  };
  auto find = [&](const char* name) {
    for (int c = 0; c < spec.nchannels; ++c) {
      if (spec.channelnames[c] == name) return c;
    }
    return -1;
  };

  // Colour: named R, G, B if present, else the first channels (grey replicated).
  int rgb_channels[3] = {find("R"), find("G"), find("B")};
  if (rgb_channels[0] < 0 || rgb_channels[1] < 0 || rgb_channels[2] < 0) {
    const bool grey = spec.nchannels < 3;
    for (int k = 0; k < 3; ++k) rgb_channels[k] = grey ? 0 : k;
  }
  // 8- and 16-bit integer images (PNG, JPEG, ...) are sRGB-encoded by convention.
  const bool srgb = !spec.format.is_floating_point();
  std::vector<float> channel(pixels);
  image.rgb.resize(3 * pixels);
  for (int k = 0; k < 3; ++k) {
    read_channel(rgb_channels[k], OIIO::TypeDesc::FLOAT, channel.data());
    for (size_t p = 0; p < pixels; ++p) {
      image.rgb[3 * p + k] = srgb ? OIIO::sRGB_to_linear(channel[p]) : channel[p];
    }
  }
  int alpha = find("A");
  if (alpha < 0 && spec.alpha_channel >= 0) alpha = spec.alpha_channel;
  if (alpha >= 0) {
    image.alpha.resize(pixels);
    read_channel(alpha, OIIO::TypeDesc::FLOAT, image.alpha.data());
  }
  if (const int z = find("Z"); z >= 0) {
    image.depth.resize(pixels);
    read_channel(z, OIIO::TypeDesc::FLOAT, image.depth.data());
  }
  if (const int l = find("lambda"); l >= 0) {
    image.lambda.resize(pixels);
    read_channel(l, OIIO::TypeDesc::FLOAT, image.lambda.data());
  }
  if (const int id = find("id"); id >= 0) {
    image.object_id.resize(pixels);
    if (spec.channelformat(id) == OIIO::TypeDesc::UINT32) {
      read_channel(id, OIIO::TypeDesc::UINT32, image.object_id.data());
    } else {
      // Written by another tool as float: ids are small integers stored exactly.
      read_channel(id, OIIO::TypeDesc::FLOAT, channel.data());
      for (size_t p = 0; p < pixels; ++p) {
        const float v = channel[p];
        image.object_id[p] = v >= 0.f && v < 4294967296.f ? static_cast<uint32_t>(v) : kNoObject;
      }
    }
  }
  return image;
}

}  // namespace thicket::render
