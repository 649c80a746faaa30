// The renderer's output: linear float channels, row-major from the top row.
#pragma once

#include <cstdint>
#include <vector>

namespace thicket::render {

// Object id written where no sample of the pixel hit geometry.
inline constexpr uint32_t kNoObject = 0xFFFFFFFFu;

// Channels other than rgb may be empty (e.g. an image read from a PNG has no depth); when present
// each holds width * height values.
// An image may be a part of a larger frame (a tile, RenderSettings::region): its top-left pixel is
// the frame's pixel (x, y), and the frame is full_width x full_height. A whole frame has x = y = 0
// and full size = size; full_width = full_height = 0 also means "the whole frame".
struct Image {
  int width = 0, height = 0;
  // Where the image's pixel (0, 0) is in its frame, and the frame's size (0: width, height).
  int x = 0, y = 0;
  int full_width = 0, full_height = 0;
  std::vector<float> rgb;           // 3 per pixel, linear, row-major from the top
  std::vector<float> alpha;         // coverage: fraction of the pixel's samples that hit geometry
  std::vector<float> depth;         // hit distance along the ray averaged over hit samples; +inf if
                                    // none
  std::vector<uint32_t> object_id;  // object id of the most frequent hit object in the pixel (ties:
                                    // the smallest id); kNoObject if none
  std::vector<float> lambda;        // detail level of the hits: the mean of the hit samples'
                                    // geometry lambda (each hit weighs its coverage, 1/spp, and
                                    // the sum is divided by alpha); 0 if none. The paper's
                                    // Figure 14 heat map, see heat_map.h
};

// Whether `image` is only a part of its frame (written only as EXR, whose data window records it).
inline bool is_part_of_frame(const Image& image) {
  return image.x != 0 || image.y != 0 ||
         (image.full_width > 0 && image.full_width != image.width) ||
         (image.full_height > 0 && image.full_height != image.height);
}

}  // namespace thicket::render
