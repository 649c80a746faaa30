// Cards: aggregate elements that carry an albedo texture and an alpha mask (a quad showing a
// leaf or a twig). What import measures of each card, and the leaf texture the card generator
// writes for itself.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "hybrid/assets/classify.h"
#include "hybrid/io/triangle_soup.h"
#include "render/texture.h"
#include "stochastic/aggregate.h"
#include "stochastic/alpha_mask.h"

namespace thicket::hybrid {

// Measures every element of `a` (which must have texcoords) under `texture`, once, at import:
// coverage[e], the fraction of its area where the mask's bilinear alpha is at least the cutoff
// (the renderer's test, render/texture.h), and texture_means[e], the mean albedo texel over
// that covered area (sRGB images decoded as the renderer decodes them); colors[e], its
// multiplier of the texture (the face colour, as OBJ's Kd multiplies map_Kd), becomes the
// multiplier times that mean: the colour the element shows on average, which grouping and Eq 13
// use. Each triangle is sampled at the centroids of a 16 x 16 subdivision (256 points); elements
// with the same texture coordinates are measured once. An element fully masked out keeps a
// coverage of 1e-6 (stochastic::Aggregate requires > 0). Throws InputError naming a texture
// that cannot be read. Each colour sample is clamped to [0, 1] after its premultiplied alpha is
// divided out, as the renderer clamps it.
void measure_cards(stochastic::Aggregate& a, const render::SurfaceTexture& texture);

// The alpha mask of `texture` as the silhouette measurements see cards (stochastic/alpha_mask.h):
// kept where measure_cards counts a point covered (the mask's bilinear alpha at least the
// cutoff). Null when the texture has no alpha mask. Throws InputError naming a mask that cannot
// be read.
std::unique_ptr<stochastic::AlphaMask> card_alpha_mask(const render::SurfaceTexture& texture);

// The texture of the faces of some components of `soup` (the element detail's, or the
// aggregate's): their groups' (the one on most faces, when they differ; the other faces then
// render with it too, which a note in `notes` says, naming `what`). Empty when none has one.
render::SurfaceTexture part_texture(const TriangleSoup& soup, const Classification& c,
                                    const std::vector<uint32_t>& components, const char* what,
                                    std::vector<std::string>& notes);

// The card generator's leaf texture: 256 x 256 RGBA, linear half floats (EXR, colour
// premultiplied by alpha as EXR stores it), alpha a diamond with corners at the middles of the
// image's sides (the modelled leaf's shape when the card is the leaf's bounding rectangle: half
// the card's area), its edge a one-texel ramp, and an albedo with a darker midrib and veins, tinted
// (1, 1.02, 0.97), whose mean over the diamond is kLeafCardTextureMean times the tint to within
// 1e-3. Every texel is a reflectance, at most 1: the renderer clamps the albedo it filters
// (render/texture_sampler.cpp), so texels above 1 would show a colour that depends on the mip
// level, brighter near than far. The generator divides its cards' face colours by the mean, so
// that a card shows its modelled leaf's colour (times the tint). Written once into `folder` as
// kLeafCardTextureName (which says its version), through a temporary file renamed into place;
// returns its path.
constexpr float kLeafCardTextureMean = 0.8f;
constexpr const char* kLeafCardTextureName = "thicket-leaf-card-v3.exr";
std::string write_leaf_card_texture(const std::string& folder);

}  // namespace thicket::hybrid
