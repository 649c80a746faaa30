#include "bench/suites/plants.h"

#include <unistd.h>

#include <tbb/parallel_for.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <memory>
#include <mutex>

#include "hybrid/assets/pack.h"
#include "render/sampling.h"
#include "stochastic/element_file.h"

namespace thicket::bench {
using namespace hybrid;

PlantCache::PlantCache(const std::string& dir) {
  if (!dir.empty()) {
    dir_ = dir;
  } else {
    dir_ = std::filesystem::temp_directory_path() /
           ("thicket-bench-" + std::to_string(::getpid()) + "-plants");
    temporary_ = true;
  }
  std::filesystem::create_directories(dir_);
}

PlantCache::~PlantCache() {
  std::error_code ignored;
  if (temporary_) std::filesystem::remove_all(dir_, ignored);
}

namespace {

// The file name records every setting the plant's geometry depends on, so a cached file is
// reused only for the plant it was packed from.
std::string plant_file_name(const SagebrushSettings& s) {
  char name[160];
  std::snprintf(name, sizeof name, "sagebrush-s%llu-n%u-h%.4f-w%.4f-l%.4f-%.4f-f%.3f-t%u.thkel",
                static_cast<unsigned long long>(s.seed), s.leaves, s.height, s.width,
                s.leaf_length, s.leaf_width, s.flower_fraction, s.leaves_per_twig);
  return name;
}

// A cached file is used when it opens (header, layout and statistics check out) and holds the
// plant's leaf count in the order it would be packed in; anything else is packed anew.
bool usable_pack(const std::string& path, const PackedPlant& plant) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return false;
  try {
    const stochastic::ElementFile file(path);
    return file.element_count() == plant.settings.leaves &&
           file.order() == stochastic::PriorityOrderKind::random &&
           file.order_seed() == plant.order_seed;
  } catch (const stochastic::ElementFileError&) {
    return false;
  }
}

// The base-2 radical inverse of i (van der Corput): the second coordinate of a Hammersley set.
double radical_inverse_2(uint64_t i) {
  double inverse = 0, digit = 0.5;
  for (; i; i >>= 1, digit *= 0.5) inverse += digit * static_cast<double>(i & 1);
  return inverse;
}

}  // namespace

double pack_plants(Runner& run, std::vector<PackedPlant>& plants, const PlantCache& cache,
                   const std::string& cache_dir, const std::string& what, size_t& reused_plants) {
  run.note("packing " + std::to_string(plants.size()) + " plants of " +
           std::to_string(plants.front().settings.leaves) + " leaves into " +
           (cache_dir.empty() ? std::string("a temporary folder") : cache_dir));
  const auto pack_start = Clock::now();
  std::atomic<size_t> reused{0}, done{0};
  std::mutex progress;
  tbb::parallel_for(size_t{0}, plants.size(), [&](size_t i) {
    PackedPlant& p = plants[i];
    p.file = cache.path(plant_file_name(p.settings));
    if (usable_pack(p.file, p)) {
      ++reused;
    } else {
      PackSettings settings;
      settings.seed = p.order_seed;
      // No escape weights: they would double the packing time of hundreds of plants, and these
      // suites measure time and memory (the fidelity suite measures the correction); a plant
      // packed without them renders uncorrected whatever simplification.visibility_correction.
      settings.escape_weights = false;
      pack_elements(generate_sagebrush(p.settings), what + " " + std::to_string(i), p.file,
                    settings);
    }
    const size_t n = ++done;
    if (n % 25 == 0 || n == plants.size()) {
      std::lock_guard<std::mutex> lock(progress);
      run.note("packed " + std::to_string(n) + " of " + std::to_string(plants.size()) + " plants (" +
               format("%.0f s", seconds_since(pack_start)) + ")");
    }
  });
  reused_plants = reused;
  return seconds_since(pack_start);
}

void reopen_element_files(std::vector<PreparedObject>& objects) {
  for (PreparedObject& o : objects) {
    if (o.element_file) {
      o.element_file = std::make_shared<stochastic::ElementFile>(o.element_file->path());
    }
  }
}

size_t element_bytes_touched(const std::vector<PreparedObject>& objects) {
  size_t bytes = 0;
  for (const PreparedObject& o : objects) {
    if (o.element_file) bytes += o.element_file->counters().bytes_touched;
  }
  return bytes;
}

size_t physical_memory_bytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
  return pages > 0 && page > 0 ? static_cast<size_t>(pages) * static_cast<size_t>(page) : 0;
}

double unit_hash(uint64_t x) { return static_cast<double>(render::mix64(x) >> 11) * 0x1.0p-53; }

SceneDescription horizon_scene(SceneDescription scene) {
  ObjectDescription ground;
  ground.name = "terrain";
  TerrainSettings terrain;
  // Flat beyond the farthest plant; the terrain's hills past it (up to 500 units ahead) are
  // the horizon.
  terrain.size = 2.5f * kHorizonFar;
  terrain.resolution = 240;
  terrain.height = 3.f;
  terrain.flat_radius = 1.1f * kHorizonFar;
  ground.source = terrain;
  scene.objects.push_back(ground);
  scene.camera.eye = {0.f, 2.f, 0.f};
  const float pitch = 10.f * 3.14159265f / 180.f;
  scene.camera.look_at = {0.f, 2.f - 100.f * std::tan(pitch), -100.f};
  return scene;
}

Places horizon_places(const render::PinholeCamera& camera, size_t count) {
  const double aspect = double(camera.width) / double(camera.height);
  const double half_angle =
      std::atan(std::tan(0.5 * camera.vertical_fov_degrees * 3.14159265358979 / 180.0) * aspect);
  Places places(count);
  const double n = static_cast<double>(count);
  const double r0 = kHorizonNear, r1 = kHorizonFar;
  for (size_t i = 0; i < count; ++i) {
    const double u = (static_cast<double>(i) + unit_hash(2 * i)) / n;
    const double v = std::fmod(radical_inverse_2(i) + unit_hash(2 * i + 1) / n, 1.0);
    const double r = std::sqrt(r0 * r0 + u * (r1 * r1 - r0 * r0));  // uniform in area
    const double angle = (2.0 * v - 1.0) * half_angle;
    places[i] = {static_cast<float>(r * std::sin(angle)), 0.f,
                 static_cast<float>(-r * std::cos(angle))};
  }
  return places;
}

}  // namespace thicket::bench
