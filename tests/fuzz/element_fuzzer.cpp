// Fuzzes the element file reader (versions 1 to 4, triangles, curves and cards): any bytes either
// open as an element file whose every prefix reads consistently and simplifies, or are
// rejected with ElementFileError; nothing else may escape or crash.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "stochastic/element_file.h"
#include "stochastic/simplify.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string path = "/tmp/thicket-fuzz-" + std::to_string(::getpid()) + ".elements";
  FILE* file = std::fopen(path.c_str(), "wb");
  if (!file) std::abort();
  std::fwrite(data, 1, size, file);
  std::fclose(file);
  try {
    thicket::stochastic::ElementFile elements(path);
    const thicket::stochastic::AggregateView all = elements.prefix(elements.element_count());
    // What reads must be consistent: offsets monotone and within the arrays, curve segments
    // inside their element.
    const uint32_t k = thicket::stochastic::points_per_segment(all.curve_basis);
    for (size_t e = 0; e < all.available; ++e) {
      if (all.vertex_offsets[e + 1] < all.vertex_offsets[e] ||
          all.triangle_offsets[e + 1] < all.triangle_offsets[e]) {
        std::abort();
      }
      if (!all.has_curves()) continue;
      if (all.curve_point_offsets[e + 1] < all.curve_point_offsets[e] ||
          all.curve_segment_offsets[e + 1] < all.curve_segment_offsets[e]) {
        std::abort();
      }
      for (size_t s = all.curve_segment_offsets[e]; s < all.curve_segment_offsets[e + 1]; ++s) {
        if (all.curve_indices[s] < all.curve_point_offsets[e] ||
            size_t{all.curve_indices[s]} + k > all.curve_point_offsets[e + 1]) {
          std::abort();
        }
      }
    }
    // And simplify stays inside it (ASan would see a read past the mapping).
    thicket::stochastic::SimplifySettings settings;
    settings.lambda = 0.5;
    thicket::stochastic::simplify(elements.prefix_for(0.5, settings.transition),
                                  elements.statistics(), settings);
  } catch (const thicket::stochastic::ElementFileError&) {
  }
  return 0;
}
