// The sRGB transfer curve (IEC 61966-2-1), for colours stored in files: 8-bit colours in PLY and
// OFF, and OBJ's "v x y z r g b", are display (sRGB-encoded) values by convention, while thicket
// computes with linear albedo.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace thicket::hybrid {

// Encoded value in [0, 1] -> linear.
inline float srgb_to_linear(float e) {
  return e <= 0.04045f ? e / 12.92f : std::pow((e + 0.055f) / 1.055f, 2.4f);
}

// Linear value (clamped to [0, 1], NaN taken as 0) -> encoded.
inline float linear_to_srgb(float l) {
  l = l > 0.0f ? std::min(l, 1.0f) : 0.0f;  // NaN -> 0
  return l <= 0.0031308f ? l * 12.92f : 1.055f * std::pow(l, 1.0f / 2.4f) - 0.055f;
}

inline float srgb_byte_to_linear(uint8_t b) { return srgb_to_linear(float(b) / 255.0f); }

inline uint8_t linear_to_srgb_byte(float l) {
  return static_cast<uint8_t>(std::lround(linear_to_srgb(l) * 255.0f));
}

}  // namespace thicket::hybrid
