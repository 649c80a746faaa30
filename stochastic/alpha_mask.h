// What a card's alpha mask keeps, for the measurements that rasterise an aggregate
// (silhouette.h): the renderer's test (render/texture.h: the mask's alpha at least the cutoff)
// without the renderer, so that the stochastic module needs no image library. The importer
// supplies one (hybrid/assets/card_texture.h) for aggregates whose elements are cards.
#pragma once

namespace thicket::stochastic {

class AlphaMask {
 public:
  virtual ~AlphaMask() = default;
  // Whether the mask keeps the point at texture coordinates (u, v) (Aggregate::texcoords, OBJ's
  // convention: v up).
  virtual bool keeps(float u, float v) const = 0;
};

}  // namespace thicket::stochastic
