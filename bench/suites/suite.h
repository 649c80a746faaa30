// Internal to thicket_bench (not installed): the suites, their sizes and the scenes and cameras
// they share. Each suite adds its rows, summary tables and plots to the Runner.
#pragma once

#include <array>
#include <functional>
#include <set>
#include <string>
#include <vector>

#include "bench/runner.h"
#include "hybrid/frame/prepared_object.h"
#include "hybrid/frame/scene.h"

namespace thicket::bench {

// The sizes of the receding suite's experiments (receding, figure2, tradeoff, tradeoff_blur,
// dolly).
struct SuiteConfig {
  hybrid::SagebrushSettings plant;
  int width = 480, height = 360, samples_per_axis = 4;
  std::vector<double> receding_b;
  double figure2_b = 0.15;
  int figure2_samples_per_axis = 8;
  int figure2_zoom = 4;
  std::vector<double> tradeoff_b;
  std::vector<double> h_values;
  // lambda_blur's h swept on blurred cameras at the tradeoff's b (empty: no blurred sweep).
  std::vector<double> h_blur_values;
  int dolly_frames = 60;
  double dolly_b0 = 0.5, dolly_b1 = 0.2;
  int dolly_width = 320, dolly_height = 240;
  int repeats = 2;  // timed frames (receding, tradeoff) rendered this often, the fastest kept
};

SuiteConfig receding_config();  // the demo plant: 320,000 leaves, the paper's Figure 2 and 11 plant
SuiteConfig quick_config();     // the same experiments small enough for CI (seconds)

// The demo's viewing direction (demo_scene): from a little above (along (0.3, 0.25, 0.92)),
// toward look_at (by default the demo plant's middle).
inline constexpr std::array<float, 3> kPlantMiddle{0.f, 0.5f, 0.f};
void place_camera(hybrid::SceneDescription& s, double distance,
                  const std::array<float, 3>& look_at = kPlantMiddle);
// The config's plant alone against the sky (the paper's Figure 11), the bench's image size.
hybrid::SceneDescription plant_scene(const SuiteConfig& c);
// b of the scene's first object, as plan_frame plans it.
double b_at(const std::vector<hybrid::PreparedObject>& objects, const hybrid::SceneDescription& s);
// The camera distance along the demo's path (place_camera toward look_at) at which the first
// object's b (Eq 2) is `target`, to 1e-6 relative.
double distance_for_b(const std::vector<hybrid::PreparedObject>& objects,
                      hybrid::SceneDescription s, double target,
                      const std::array<float, 3>& look_at = kPlantMiddle);
// The aggregate's largest side (the plant's size in scene units).
double largest_extent(const hybrid::PreparedObject& o);

// Blurred cameras: *size only* plans with lambda_blur ~ 1 (h_blur = 1e-300: lambda_blur > 0.99
// at the suites' blurs), what the planner gave before it took the camera's blur.
inline constexpr double kSizeOnlyHBlur = 1e-300;
struct BlurCamera {
  std::string name;   // "motion blur", "defocus"
  std::string scene;  // the rows' scene: "tradeoff motion blur", ...
  std::string plot;   // "tradeoff-motion-blur", ...
};
std::vector<BlurCamera> blur_cameras();
// The lens of one blurred camera for a plant of largest extent `extent` seen from `distance`,
// blurring by `amount` of the plant's size on screen (0.1 in the tradeoff).
void blur_lens(hybrid::SceneDescription& s, const std::string& camera, double extent,
               double distance, double amount = 0.1);

// Setting names: "MODE h=H", "h_blur=H".
std::string h_setting(const char* mode, double h);
std::string h_blur_setting(double h_blur);

// A table of time, memory and error per setting of `scene` over its frames (as % of the "full"
// rows), the fronts of (time, error) and (memory, error), and both as plots SUITE-PLOT.png and
// SUITE-PLOT-memory.png. noise_setting: rows shown beside the table and plots, on no front.
void tradeoff_summary(Runner& run, const std::string& title, const std::string& scene,
                      const std::vector<std::string>& settings, const std::string& default_setting,
                      const std::function<double(const BenchRow&)>& error_of,
                      const std::string& error_name, const std::string& plot_name,
                      const std::function<std::array<float, 3>(const std::string&)>& colour_of,
                      const std::function<std::vector<std::string>(const std::string&)>& series_of,
                      const std::string& noise_setting = "");

// The suites' experiments (bench.h says what each measures).
void receding(Runner& run, const SuiteConfig& c);
void figure2(Runner& run, const SuiteConfig& c);
void tradeoff(Runner& run, const SuiteConfig& c);
void tradeoff_blur(Runner& run, const SuiteConfig& c);
void dolly(Runner& run, const SuiteConfig& c);
void blur_amounts(Runner& run);
void mixed(Runner& run);
void meshes(Runner& run);
void landscape(Runner& run, const BenchOptions& options);
void forest(Runner& run, const BenchOptions& options);
void hair(Runner& run);

}  // namespace thicket::bench
