// False-colour images for looking at numbers per pixel: the detail level lambda (the paper's
// Figure 14, right) and the error between two images (thicket compare --heatmap).
#pragma once

#include "render/image.h"
#include "render/vec3.h"

namespace thicket::render {

// A dark-to-bright ramp (a piecewise-linear approximation of matplotlib's "inferno": dark purple,
// red, orange, pale yellow) that stays readable in grey scale. t is clamped to [0, 1]; NaN gives 0.
// Returns linear RGB (the control points are sRGB and decoded), so a PNG shows the intended
// colours.
Vec3f heat_color(float t);

// lambda in [0, 1] through heat_color, weighted by coverage over black (pixels no sample hit are
// black). Throws std::invalid_argument if the image has no lambda channel.
Image lambda_heat_map(const Image& image);

// Per-pixel RMS difference over R, G, B, divided by `max_error` and shown through heat_color.
// max_error <= 0 means the largest per-pixel error of the two images (an all-equal pair is black).
// Throws std::invalid_argument if the sizes differ.
Image error_heat_map(const Image& a, const Image& b, float max_error = 0.f);
// The largest finite per-pixel RMS difference: error_heat_map's brightest value by default.
// Throws std::invalid_argument if the sizes differ.
float largest_pixel_error(const Image& a, const Image& b);

}  // namespace thicket::render
