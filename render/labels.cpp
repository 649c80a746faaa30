// Captions with OpenImageIO's ImageBufAlgo::render_text (FreeType), see labels.h.
#include "render/labels.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "render/compare.h"

namespace thicket::render {
namespace {

// OIIO's default font (DroidSans) is not installed on Debian; DejaVu Sans is (fonts-dejavu-core),
// and OIIO finds it by name in the system's font folders.
constexpr const char* kFont = "DejaVuSans";
constexpr float kBackground = 0.02f;  // linear; about 40/255 once written as sRGB

// The band with each label drawn at its image's left edge, cut at that image's right edge (each
// label is drawn into a buffer of its image's width, then pasted).
OIIO::ImageBuf caption_band(const std::vector<const Image*>& images,
                            const std::vector<std::string>& labels, int width, int gap, int band) {
  OIIO::ImageBuf buf(OIIO::ImageSpec(width, band, 3, OIIO::TypeDesc::FLOAT));
  const float background[3] = {kBackground, kBackground, kBackground};
  OIIO::ImageBufAlgo::fill(buf, background);
  const float white[3] = {1.f, 1.f, 1.f};
  const int size = std::max(6, band * 2 / 3);
  int x0 = 0;
  for (size_t i = 0; i < images.size(); ++i) {
    OIIO::ImageBuf label(OIIO::ImageSpec(images[i]->width, band, 3, OIIO::TypeDesc::FLOAT));
    OIIO::ImageBufAlgo::fill(label, background);
    // The baseline a quarter of the band above its bottom leaves room for descenders.
    if (!labels[i].empty() && !OIIO::ImageBufAlgo::render_text(label, 3, band - band / 4, labels[i],
                                                               size, kFont, white)) {
      throw std::runtime_error("labelled_side_by_side: cannot draw text with font " +
                               std::string(kFont) + ": " + label.geterror());
    }
    OIIO::ImageBufAlgo::paste(buf, x0, 0, 0, 0, label);
    x0 += images[i]->width + gap;
  }
  return buf;
}

}  // namespace

Image labelled_side_by_side(const std::vector<const Image*>& images,
                            const std::vector<std::string>& labels, int gap_pixels,
                            int band_pixels) {
  if (labels.size() != images.size()) {
    throw std::invalid_argument("labelled_side_by_side: one label per image");
  }
  if (band_pixels < 8) throw std::invalid_argument("labelled_side_by_side: band_pixels < 8");
  const Image sheet = side_by_side(images, gap_pixels);
  if (images.empty()) return sheet;
  const OIIO::ImageBuf band = caption_band(images, labels, sheet.width, gap_pixels, band_pixels);
  Image out;
  out.width = sheet.width;
  out.height = sheet.height + band_pixels;
  const size_t top = static_cast<size_t>(band_pixels) * static_cast<size_t>(sheet.width);
  out.rgb.resize(3 * top);
  band.get_pixels(OIIO::ROI(0, sheet.width, 0, band_pixels, 0, 1, 0, 3), OIIO::TypeDesc::FLOAT,
                  out.rgb.data());
  out.rgb.insert(out.rgb.end(), sheet.rgb.begin(), sheet.rgb.end());
  out.alpha.assign(top, 1.f);
  out.alpha.insert(out.alpha.end(), sheet.alpha.begin(), sheet.alpha.end());
  out.depth.assign(top, std::numeric_limits<float>::infinity());
  out.depth.insert(out.depth.end(), sheet.depth.begin(), sheet.depth.end());
  out.object_id.assign(top, kNoObject);
  out.object_id.insert(out.object_id.end(), sheet.object_id.begin(), sheet.object_id.end());
  return out;
}

}  // namespace thicket::render
