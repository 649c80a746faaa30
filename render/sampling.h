// Deterministic per-pixel random numbers and the stratified camera sample pattern. Every random
// number is a hash of (seed, pixel x, pixel y, sample index, dimension), never drawn from a shared
// generator, so an image is the same on any thread count, tile size or tile order. Public so that
// a benchmark or test can regenerate exactly the rays the renderer traces.
#pragma once

#include <cstdint>

namespace thicket::render {

// splitmix64's finaliser (Steele, Lea, Flood 2014): a bijective 64-bit mix with full avalanche.
inline uint64_t mix64(uint64_t z) {
  z += 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// The random stream of one pixel: a uniform number in [0, 1) for each (sample, dimension).
class PixelRandom {
 public:
  PixelRandom(uint64_t seed, uint32_t x, uint32_t y)
      : key_(mix64(mix64(seed) ^ ((uint64_t{x} << 32) | y))) {}
  float uniform(uint32_t sample, uint32_t dimension) const {
    return uniform_keyed(sample_key(sample, dimension));
  }
  // uniform() in two halves: the hash of (sample, dimension) alone, the same in every pixel (a
  // render computes it once per sample, not once per pixel and sample), then the pixel's.
  static uint64_t sample_key(uint32_t sample, uint32_t dimension) {
    return mix64((uint64_t{sample} << 32) | dimension);
  }
  float uniform_keyed(uint64_t sample_key) const {
    const uint64_t h = mix64(key_ ^ sample_key);
    return static_cast<float>(h >> 40) * 0x1p-24f;  // 24 bits: exactly representable, < 1
  }

 private:
  uint64_t key_;
};

// Random dimensions of one camera sample. Sky ray k uses kDimSkyFirst + 2k and + 2k + 1; lens and
// time sit far above so that adding sky rays never changes the lens or time of a sample (and
// images without depth of field or motion keep the numbers they had before those existed).
inline constexpr uint32_t kDimJitterX = 0, kDimJitterY = 1, kDimSkyFirst = 2;
inline constexpr uint32_t kDimLensU = 0x40000000u, kDimLensV = 0x40000001u, kDimTime = 0x40000002u;
// The secondary rays' slots (ray_visibility.h): the sun's, then sky ray k's at kDimSkySlotFirst + k.
inline constexpr uint32_t kDimSunSlot = 0x50000000u, kDimSkySlotFirst = 0x50000001u;
// The sample's path slot (ray_visibility.h), one for the camera ray and all its secondary rays.
inline constexpr uint32_t kDimPathSlot = 0x60000000u;

// One camera sample: an image position (pixels, continuous), a lens position in [0, 1)^2 and a
// shutter position in [0, 1).
struct CameraSample {
  float px, py, lens_u, lens_v, time_u;
};

// Sample `sample` (0 .. N*N - 1, row by row) of pixel (x, y) with N = samples_per_axis: stratified
// jitter, one uniform point in each of the N x N sub-cells of the pixel (so k_max = N^2 for the
// paper's Eq 23). Lens and time are independent uniforms (not stratified).
inline CameraSample camera_sample(const PixelRandom& random, int x, int y, int sample,
                                  int samples_per_axis) {
  const uint32_t s = static_cast<uint32_t>(sample);
  const float inv_n = 1.f / static_cast<float>(samples_per_axis);
  const int sx = sample % samples_per_axis, sy = sample / samples_per_axis;
  CameraSample c;
  c.px = static_cast<float>(x) + (static_cast<float>(sx) + random.uniform(s, kDimJitterX)) * inv_n;
  c.py = static_cast<float>(y) + (static_cast<float>(sy) + random.uniform(s, kDimJitterY)) * inv_n;
  c.lens_u = random.uniform(s, kDimLensU);
  c.lens_v = random.uniform(s, kDimLensV);
  c.time_u = random.uniform(s, kDimTime);
  return c;
}

}  // namespace thicket::render
