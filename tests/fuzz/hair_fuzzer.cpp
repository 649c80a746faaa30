// Fuzzes the HAIR reader with what a scene object does with a hair file (load, group, patch):
// any bytes either load into a valid aggregate with a patch per hair, or are rejected with
// InputError; nothing else may escape, crash or trip a sanitizer.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "hybrid/hair_file.h"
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
  } catch (const thicket::hybrid::InputError&) {
  }
  return 0;
}
