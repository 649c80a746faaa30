// Fuzzes one mesh reader (the extension is a compile definition): any bytes either load into a
// valid soup or are rejected with InputError; nothing else may escape, crash or trip a sanitizer.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "hybrid/input_error.h"
#include "hybrid/io/mesh_import.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  // The readers take paths (they pick the format by extension and read .mtl files beside it).
  static const std::string path =
      "/tmp/thicket-fuzz-" + std::to_string(::getpid()) + THICKET_FUZZ_EXTENSION;
  FILE* file = std::fopen(path.c_str(), "wb");
  if (!file) std::abort();
  std::fwrite(data, 1, size, file);
  std::fclose(file);
  try {
    const thicket::hybrid::TriangleSoup soup = thicket::hybrid::load_mesh(path);
    // What loads must be consistent: every index in range.
    for (uint32_t i : soup.indices) {
      if (i >= soup.vertex_count()) std::abort();
    }
  } catch (const thicket::hybrid::InputError&) {
  }
  return 0;
}
