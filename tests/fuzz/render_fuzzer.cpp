// Fuzzes the scene-to-render path: a scene that parse_scene accepts is prepared, planned,
// simplified and rendered, kept small enough to render in milliseconds (at most 24 x 16 pixels,
// 4 samples, generators of at most 2,000 elements and grids of at most 48; files are not read,
// the fuzzer fuzzes what a scene says, not the file system). Every pixel must be finite and
// non-negative; InputError (a scene thicket refuses) is allowed, nothing else may escape.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <variant>

#include <nlohmann/json.hpp>

#include "hybrid/frame/pipeline.h"
#include "hybrid/frame/prepared_object.h"
#include "hybrid/frame/scene.h"
#include "hybrid/frame/scene_json.h"
#include "hybrid/input_error.h"

namespace {

using namespace thicket::hybrid;

// The scene's generators, cut down to a size a fuzzer can render thousands of times.
bool make_small(ObjectDescription& o) {
  if (auto* s = std::get_if<SagebrushSettings>(&o.source)) s->leaves = std::min(s->leaves, 2000u);
  if (auto* g = std::get_if<GrassSettings>(&o.source)) g->blades = std::min(g->blades, 2000u);
  if (auto* f = std::get_if<FurballSettings>(&o.source)) {
    f->hairs = std::min(f->hairs, 2000u);
    f->rings = std::min(f->rings, 8u), f->segments = std::min(f->segments, 8u);
  }
  if (auto* t = std::get_if<TerrainSettings>(&o.source)) t->resolution = std::min(t->resolution, 48u);
  if (auto* r = std::get_if<RockSettings>(&o.source)) {
    r->segments = std::min(r->segments, 48u), r->rings = std::min(r->rings, 24u);
  }
  // Meshes, element files and hair files are the other fuzzers' inputs.
  return !std::holds_alternative<MeshSource>(o.source) &&
         !std::holds_alternative<ElementsSource>(o.source) &&
         !std::holds_alternative<CurvesSource>(o.source);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto json = nlohmann::json::parse(data, data + size, nullptr, /*allow_exceptions=*/false);
  if (json.is_discarded()) return 0;
  SceneDescription scene;
  try {
    scene = parse_scene(json, "fuzz.json", ".");
  } catch (const InputError&) {
    return 0;
  }
  for (ObjectDescription& o : scene.objects) {
    if (!make_small(o)) return 0;
  }
  if (scene.objects.size() > 4 || scene.instances.size() > 16) return 0;
  scene.camera.width = std::min(scene.camera.width, 24);
  scene.camera.height = std::min(scene.camera.height, 16);
  scene.render.samples_per_axis = std::min(scene.render.samples_per_axis, 2);
  scene.render.sky_samples = std::min(scene.render.sky_samples, 2);
  scene.render.threads = 1;
  PrepareOptions options;
  options.cache_folder.clear();
  try {
    std::vector<PreparedObject> objects = prepare_scene(scene, options);
    const FrameResult frame = render_frame(objects, scene, true);
    for (float v : frame.image.rgb) {
      if (!(std::isfinite(v) && v >= 0.f)) std::abort();  // NaN, infinity or negative radiance
    }
  } catch (const InputError&) {
  }
  return 0;
}
