// Internal to thicket_bench (not installed): the `fidelity` suite (issue 13). How close a
// simplified aggregate looks to the unsimplified one through the renderer, with sun shadows and
// sky light, each on a flat ground so that its shadow is measured too; every cell averaged over
// several priority-order seeds and set beside the renderer's own noise (the unsimplified object
// with another sampling seed).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "bench/runner.h"
#include "hybrid/frame/prepared_object.h"
#include "hybrid/frame/scene.h"
#include "render/image.h"

namespace thicket::bench {

struct FidelityAsset {
  std::string name;                  // "sagebrush", "grass", "furball"
  hybrid::ObjectDescription object;  // its generator; order_seed is set per seed
};

struct FidelityLight {
  std::string name;                      // "high sun", "low side sun", "back light"
  std::array<float, 3> sun_direction{};  // towards the sun (render::Lighting)
};

struct FidelityConfig {
  std::vector<FidelityAsset> assets;
  std::vector<FidelityLight> lights;
  std::vector<double> b_values;  // each cell's b (Eq 2), camera placed by distance_for_b
  std::vector<double> cause_b;   // b values (of b_values) also rendered without shadows and
                                 // with an unoccluded sky
  int order_seeds = 4;           // priority orders 1..order_seeds of the simplified object
  int samples_per_axis = 4;      // 16 samples per pixel
  bool occluders = false;        // SimplificationSettings::occluders of the scene
  bool visibility_correction = true;  // SimplificationSettings::visibility_correction
  bool visibility_correction_curves = false;  // and ::visibility_correction_curves
  bool footprint_lambda = false;  // SimplificationSettings::lambda_model footprint, not linear
  bool coverage = true;           // SimplificationSettings::coverage (the silhouette factor)
  // Images smaller than the largest (max_height rows) get more samples per pixel, up to as many
  // samples in all as the largest has at samples_per_axis (and at most max_samples_per_axis):
  // a far object covers tens of pixels, where 64 spp leave several % of sampling noise in its
  // mean (the same for every order seed, which share the sampling seed), far above the 1 % to
  // be measured. False (the default here; thicket bench fidelity's is true): samples_per_axis
  // everywhere.
  bool equal_samples = false;
  int max_samples_per_axis = 48;
  int reference_factor = 2;      // the unsimplified reference: this times the samples per axis
  int sky_samples = 1;           // sky-visibility rays per camera sample
  // The image is sized to the object: margin x its size on screen B = b B0 (4:3), plus 8
  // pixels, within [min_height, max_height] rows.
  double margin = 2.4;
  int min_height = 24, max_height = 240;
};

// The suite's assets at the given scale: the sagebrush with `leaves` leaves (320,000 by default,
// the demo plant), the grass field and the furball with 5/8 as many blades and hairs (their
// generators' 200,000 at the default).
FidelityConfig fidelity_config(size_t leaves = 320000);
// More shrubs, for measuring a correction on clumpings it was not made on, chosen by name
// (thicket bench fidelity --assets): "shrub-dense", 256 leaves a twig, taller and narrower, and
// "shrub-scattered", one leaf a twig; both with other seeds and `leaves` leaves.
std::vector<FidelityAsset> fidelity_extra_assets(size_t leaves = 320000);
// The config's assets, and the extra ones, named in `names` (in that order); all of the
// config's when `names` is empty. Throws std::invalid_argument naming an unknown asset.
void select_fidelity_assets(FidelityConfig& config, const std::vector<std::string>& names,
                            size_t leaves = 320000);
// A configuration small enough for a unit test (seconds): 1,500 leaves, blades and hairs, two b
// values, two lights, two order seeds.
FidelityConfig fidelity_tiny_config();

// The asset (with the given priority-order seed) standing on a flat ground: a terrain without
// relief, 40 units across, never decimated; the config's samples, sky rays and shadows on.
hybrid::SceneDescription fidelity_scene(const FidelityAsset& asset, const FidelityConfig& config,
                                        uint64_t order_seed);

// The camera of one b: along the demo's viewing direction toward the object's middle, at the
// distance where its b is `b`, the image sized to the object (FidelityConfig::margin).
// `objects`: prepare_scene(scene)'s, the asset first.
struct FidelityFraming {
  hybrid::SceneDescription scene;
  double B = 0, distance = 0;  // the object's size on screen (pixels), the camera's distance
};
// The samples per axis of a width x height image (FidelityConfig::equal_samples).
int fidelity_samples_per_axis(const FidelityConfig& config, int width, int height);
FidelityFraming fidelity_frame(const std::vector<hybrid::PreparedObject>& objects,
                               hybrid::SceneDescription scene, double b,
                               const FidelityConfig& config);

// One comparison of a candidate render with the unsimplified reference at the same camera.
// Images with the ground are `reference` and `candidate`; `*_alone` are the same cameras with
// the object alone (no ground: alpha is the object's own coverage); `ground_alone` is the
// reference camera and light without the object (the unshadowed ground).
struct FidelityImages {
  const render::Image* reference = nullptr;
  const render::Image* candidate = nullptr;
  const render::Image* reference_alone = nullptr;
  const render::Image* candidate_alone = nullptr;
  const render::Image* ground_alone = nullptr;
  uint32_t object = 0, ground = 1;  // object ids in reference and candidate
};
struct FidelityMetrics {
  size_t object_pixels = 0;  // pixels whose object_id is the object's in either image
  // Sum of alpha over the pixels whose object_id is the object's, in the *_alone images.
  double covered_reference = 0, covered_candidate = 0;
  // Relative differences in %, candidate against reference, over the object's pixels.
  double luminance = 0;         // of the mean Rec. 709 luminance
  std::array<double, 3> rgb{};  // of each channel's mean
  double coverage = 0;          // of covered_*
  double stddev_ratio = 1;      // luminance standard deviation, candidate / reference
  double rmse = 0;              // render::compare over the object's pixels
  // The ground's shadow: ground pixels of the reference darker than the unshadowed ground by
  // more than 5 %; the relative difference of their mean luminance in % (NaN without any).
  size_t shadow_pixels = 0;
  double shadow = 0;
};
// Throws std::invalid_argument if the images' sizes differ.
FidelityMetrics fidelity_metrics(const FidelityImages& images);

// One cell of the suite: an asset, a light, a variant ("shadows + sky"; at cause_b also "no
// shadows", "sky unoccluded" and "no shadows + sky unoccluded") and b; the per-seed values.
struct FidelityCell {
  std::string asset, light, variant;
  double b = 0, B = 0, lambda = 1;
  int width = 0, height = 0;
  int samples_per_pixel = 0;        // of the simplified frames (the reference: reference_factor^2 x)
  size_t elements = 0;              // of the unsimplified object
  std::vector<size_t> kept;         // per seed
  std::vector<size_t> scene_bytes;  // per seed, the simplified frame's
  size_t full_scene_bytes = 0;
  std::vector<FidelityMetrics> seeds;  // the simplified object, one per order seed
  FidelityMetrics noise;               // the unsimplified object with sampling seed S + 1
  bool flagged = false;                // the object covers fewer than 10 pixels
};

// Each seed's kept elements over its covered pixels (sum of alpha over the simplified object's
// pixels, rendered alone).
std::vector<double> elements_per_pixel(const FidelityCell& cell);

// The suite's cells, each also recorded in the runner (rows "full", "other seed", "order seed K").
std::vector<FidelityCell> run_fidelity(Runner& run, const FidelityConfig& config);

// fidelity.csv: one line per cell; the mean over seeds, their min and max, the noise.
std::string fidelity_csv(const std::vector<FidelityCell>& cells);
// The Markdown summary: one table per asset, then the causes (shadows, sky) at cause_b.
std::string fidelity_summary(const std::vector<FidelityCell>& cells, const FidelityConfig& config,
                             const std::string& command);

// The `fidelity` suite: run_fidelity at BenchOptions::fidelity_leaves, fidelity.csv and
// fidelity-summary.md, and a plot per asset (fidelity-ASSET.png).
void fidelity(Runner& run, const BenchOptions& options);

}  // namespace thicket::bench
