// How an element's footprint on screen shrinks with the object's size b (section 3.1's "constant
// elements per pixel", measured instead of assumed; FORMULAS.md's caution on Eq 2).
#pragma once

namespace thicket::stochastic {

// The pixels one element covers at size b, relative to those it covers at b = 1, where its
// area is one pixel (B0 = max extent / sqrt(a)). An element `length_ratio` = length / sqrt(a)
// long covers about max(1, length_ratio * b) pixels once it is under a pixel wide: its length
// while that is above a pixel, one pixel below. So, with g(b) = b^2 max(1, c) / max(1, c b):
//   - a compact element (a leaf, c <= 1) covers b^2 of a pixel: g = b^2;
//   - a long one (a hair spanning the object, c large) keeps its length in pixels: g = b, the
//     paper's linear model, until it is shorter than a pixel (b < 1/c), then c b^2.
// The kept elements per covered pixel stay constant when lambda = g (Eq 2 at h = 1/2 with g in
// place of b), and the unsimplified elements touching a pixel are k1 / g (Eq 22-23's k1 / b).
// length_ratio = infinity gives the paper's linear model (g = b) exactly. Returns 1 for b >= 1.
// Throws std::invalid_argument for b or length_ratio negative or NaN.
double footprint_size(double b, double length_ratio);

}  // namespace thicket::stochastic
