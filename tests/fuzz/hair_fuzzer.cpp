// Fuzzes the HAIR reader with what a scene object does with a hair file (load, group, patch)
// and with writing it back: any bytes either load into a valid aggregate whose every hair has a
// patch and which writes and reads back with the same points, or are rejected with InputError;
// nothing else may escape, crash or trip a sanitizer.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "hybrid/assets/hair_asset.h"
#include "hybrid/io/hair_file.h"
#include "hybrid/input_error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string path = "/tmp/thicket-fuzz-" + std::to_string(::getpid()) + ".hair";
  FILE* file = std::fopen(path.c_str(), "wb");
  if (!file) std::abort();
  std::fwrite(data, 1, size, file);
  std::fclose(file);
  try {
    const thicket::hybrid::GeneratedCurves g = thicket::hybrid::load_hair_asset(path);
    thicket::stochastic::validate(g.curves);  // throws std::invalid_argument: escapes, a bug
    if (g.patch_of_element.size() != g.curves.element_count()) std::abort();
    for (uint32_t p : g.patch_of_element) {
      if (p >= g.patch_count) std::abort();
    }
    // The root grid with few cells, which small inputs reach (an asset of fewer than 4,000
    // hairs is one patch).
    const thicket::hybrid::RootPatches few = thicket::hybrid::hair_root_patches(g.curves, 8);
    if (few.patch_count > 8 || few.patch_of_element.size() != g.curves.element_count()) std::abort();
    for (uint32_t p : few.patch_of_element) {
      if (p >= few.patch_count) std::abort();
    }
    // Written back (every segment in its hair's colour) and read again: the same points.
    thicket::hybrid::SimplifiedPart part;
    part.curve_basis = g.curves.curve_basis;
    part.curve_points = g.curves.curve_points;
    part.curve_indices = g.curves.curve_indices;
    for (size_t e = 0; e < g.curves.element_count(); ++e) {
      for (uint32_t s = g.curves.curve_segment_offsets[e]; s < g.curves.curve_segment_offsets[e + 1];
           ++s) {
        part.curve_colors.insert(part.curve_colors.end(), g.curves.colors[e].begin(),
                                 g.curves.colors[e].end());
      }
    }
    thicket::hybrid::write_hair(path + ".out", part);
    if (thicket::hybrid::load_hair(path + ".out").curve_points != g.curves.curve_points) {
      std::abort();
    }
  } catch (const thicket::hybrid::InputError&) {
  }
  return 0;
}
