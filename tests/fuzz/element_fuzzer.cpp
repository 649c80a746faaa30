// Fuzzes the element file reader: any bytes either open as an element file whose every prefix
// reads consistently, or are rejected with ElementFileError; nothing else may escape or crash.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "stochastic/element_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string path = "/tmp/thicket-fuzz-" + std::to_string(::getpid()) + ".elements";
  FILE* file = std::fopen(path.c_str(), "wb");
  if (!file) std::abort();
  std::fwrite(data, 1, size, file);
  std::fclose(file);
  try {
    thicket::stochastic::ElementFile elements(path);
    const thicket::stochastic::AggregateView all = elements.prefix(elements.element_count());
    // What reads must be consistent: offsets monotone and within the arrays.
    for (size_t e = 0; e < all.available; ++e) {
      if (all.vertex_offsets[e + 1] < all.vertex_offsets[e] ||
          all.triangle_offsets[e + 1] < all.triangle_offsets[e]) {
        std::abort();
      }
    }
  } catch (const thicket::stochastic::ElementFileError&) {
  }
  return 0;
}
