// Internal to thicket_bench: what the landscape and forest suites share. Sagebrush plants packed
// into priority-ordered element files (cached in a folder, so a second run reuses them), the
// machine's memory, and the horizon view: a camera 2 units above flat ground looking 10 degrees
// down, the ground wedge it sees filled with uniform area density out to where a plant is about
// a pixel tall.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "bench/runner.h"
#include "hybrid/assets/generators.h"
#include "hybrid/frame/prepared_object.h"
#include "hybrid/frame/scene.h"

namespace thicket::bench {

// Where packed plants live: the caller's folder (kept, so a second run reuses them), or a
// temporary one removed afterwards.
class PlantCache {
 public:
  explicit PlantCache(const std::string& dir);
  ~PlantCache();
  PlantCache(const PlantCache&) = delete;
  PlantCache& operator=(const PlantCache&) = delete;
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

 private:
  std::filesystem::path dir_;
  bool temporary_ = false;
};

struct PackedPlant {
  hybrid::SagebrushSettings settings;
  uint64_t order_seed = 1;  // of its priority order
  std::string file;         // its element file, once packed
};

// Packs every plant into its own priority-ordered element file, two at a time: generate,
// classify, order, write, free. Only one plant's soup per thread is ever in memory, however
// many leaves the plants have. A cached file is reused when it opens and holds the plant's leaf
// count in the order it would be packed in. `what` names the plants in progress lines and
// errors ("landscape plant"). Returns the seconds taken; `reused`: the plants whose cached file
// was usable.
double pack_plants(Runner& run, std::vector<PackedPlant>& plants, const PlantCache& cache,
                   const std::string& cache_dir, const std::string& what, size_t& reused);

// Opens every element file of the scene afresh, as a new render process would: nothing
// verified, nothing counted yet.
void reopen_element_files(std::vector<hybrid::PreparedObject>& objects);
// The bytes the frame read from the objects' element files since they were opened.
size_t element_bytes_touched(const std::vector<hybrid::PreparedObject>& objects);
size_t physical_memory_bytes();

// The horizon view: plants from kHorizonNear to kHorizonFar units from the eye.
inline constexpr float kHorizonNear = 2.f;
// Where a plant (about 1 unit tall) is about one pixel tall at 360 pixels and 45 degrees.
inline constexpr float kHorizonFar = 400.f;
// `base` (the demo's lighting and image, 45 degrees) seen from 2 units up looking 10 degrees
// down along -z, over a terrain flat beyond kHorizonFar whose hills (up to 500 units ahead) are
// the horizon; the scene's objects are `base`'s followed by the terrain.
hybrid::SceneDescription horizon_scene(hybrid::SceneDescription base);
// n places with uniform area density over the camera's ground wedge (its horizontal field of
// view about -z) from kHorizonNear to kHorizonFar: a jittered Hammersley set, place i at area
// fraction (i + xi) / n of the wedge and at angle fraction radical_inverse_2(i) (plus xi' / n),
// xi and xi' hashes of i; radius sqrt(r0^2 + u (r1^2 - r0^2)).
using Places = std::vector<std::array<float, 3>>;
Places horizon_places(const render::PinholeCamera& camera, size_t n);

// [0, 1) from x, for deterministic jitter (render's mixer).
double unit_hash(uint64_t x);

}  // namespace thicket::bench
