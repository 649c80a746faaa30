// Captions for contact sheets: a band of text above side_by_side() images, so that a comparison
// says which image is which and what its numbers are.
#pragma once

#include <string>
#include <vector>

#include "render/image.h"

namespace thicket::render {

// side_by_side(images, gap_pixels) with a band of `band_pixels` rows on top in which labels[i]
// is written (white on dark grey, DejaVu Sans, about 2/3 of the band high) from the left edge of
// image i; text that would run into the next image is cut at its edge. The band is covered
// (alpha 1) and has no depth or object (+inf, kNoObject). Throws std::invalid_argument as
// side_by_side() does, if labels and images differ in number, or band_pixels < 8; throws
// std::runtime_error if no font could be loaded (the Debian package fonts-dejavu-core provides it).
Image labelled_side_by_side(const std::vector<const Image*>& images,
                            const std::vector<std::string>& labels, int gap_pixels = 4,
                            int band_pixels = 20);

}  // namespace thicket::render
