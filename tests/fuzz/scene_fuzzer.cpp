// Fuzzes the scene parser: any bytes either parse into a scene or are rejected with InputError;
// nothing else may escape, crash or trip a sanitizer.
#include <cstddef>
#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "hybrid/frame/scene_json.h"
#include "hybrid/input_error.h"
#include "hybrid/frame/scene.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto json = nlohmann::json::parse(data, data + size, nullptr, /*allow_exceptions=*/false);
  if (json.is_discarded()) return 0;
  try {
    thicket::hybrid::parse_scene(json, "fuzz.json", ".");
  } catch (const thicket::hybrid::InputError&) {
  }
  return 0;
}
