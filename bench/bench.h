// Benchmarks: render time, memory and image error of simplified frames against the unsimplified
// render of the same frame, in named suites (`thicket bench SUITE`). Every ratio a suite reports
// is between frames of one run, so the machine's load and speed cancel out as far as possible.
//
// Suites (bench_suites()):
//   receding   the 320,000-leaf demo plant alone against the sky, receding from b = 1 to
//              b = 0.01 (the paper's Figure 11), each distance rendered unsimplified, simplified,
//              with another sampling seed (the renderer's noise floor) and with the plant removed
//              (the floor no simplification can beat); plus the paper's Figure 2 (lambda = 0.1:
//              subset only, area, area and contrast), the time-against-error sweep over h and
//              the corrections, the same with a motion-blurred and a defocused camera (h and
//              h_blur swept, lambda_blur from the camera), and a dolly along the receding path
//              with and without the transition band (popping).
//   mixed      the demo scene (plant, rock, terrain) at the demo's distances: unsimplified, mesh
//              decimation alone, stochastic simplification alone, both (h swept); and both
//              through the receding suite's motion-blurred and defocused cameras (h_blur swept).
//   landscape  a field of plants, each a random variation (its own generator seed), seen across
//              the field, and the same plants spread with uniform density over the ground out
//              to near the horizon (views "field" and "horizon"): unsimplified against
//              simplified. Every plant is packed into its own element file and streamed from it,
//              so the field can hold 100 million leaves and more; the unsimplified frame is left
//              out when it would not fit in memory.
//   forest     at least 100,000 instances of 20 sagebrush prototypes of 100,000 leaves each (10^10
//              leaves) over the landscape's horizon view, each instance planned by its own size
//              on screen and sharing one simplified copy per prototype and level; unsimplified
//              through the instances (one whole copy per prototype, when it fits) against
//              simplified: leaves in the scene, leaves and triangles traced, distinct copies,
//              memory and the time split, beside what the flattened scene would need.
//   hair       a furball of 200,000 hairs grown in 96 patches, sharp, with motion blur and with
//              defocus, at two sizes: unsimplified, one lambda for the whole creature, a lambda
//              per patch (section 3.1), and h_blur swept where the camera blurs.
//   quick      the receding suite shrunk for CI: a few thousand larger leaves, tiny images.
//   blur       the best h_blur against the amount of blur (motion blur and defocus).
//   fidelity   the sagebrush, a grass field and the furball on a flat ground, under a high sun,
//              a low sun from the side and a back light, with sky light and shadows, at b from
//              0.5 to 0.01: mean luminance, RGB, coverage, contrast and RMSE of the simplified
//              object (over several priority-order seeds) against the unsimplified one and the
//              renderer's noise; its ground shadow; and the same without shadows and with an
//              unoccluded sky (the causes of a bias). Writes fidelity.csv (one line per cell),
//              fidelity-frames.csv (every frame, the other suites' columns), the summary.
//   meshes     the demo's rock alone, at four sizes on screen, decimated across faces_per_pixel,
//              smooth and flat: RMSE over the rock against the full mesh and the renderer's noise
//              (the measurement behind the default faces_per_pixel, bench/meshlod.md).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <ostream>
#include <optional>
#include <string>
#include <vector>

#include "render/bvh_quality.h"

namespace thicket::bench {

// One rendered frame of a suite. Times are seconds, memory bytes. Error fields compare this
// frame with the unsimplified render of the same frame (same camera and sampling seed) over the
// object's pixels (those that show it in either image); they are NaN where there is nothing to
// compare (frames without the object).
struct BenchRow {
  std::string suite;
  std::string scene;    // the experiment: "receding", "figure2", "tradeoff", "dolly", "mixed", ...
  std::string setting;  // "full" (unsimplified), "simplified", "removed", "subset", ...
  int frame = 0;        // position along the experiment's path
  double distance = 0;  // camera to the object's look-at point, scene units
  double b = 0, lambda = 1, alpha = 1;  // of the measured object (Eq 2, Eq 23)
  double h = 0.5, transition = 0.1;     // the settings used
  // Time. prepare: import of the scene (once per scene, shared by its rows). load: reading this
  // frame's prefix of each packed aggregate from its element file (stochastic/element_file.h;
  // warm page cache), as a renderer that streams assets from disk would. simplify, build (the
  // BVH) and trace come from the pipeline; new_level: decimating mesh levels not cached before
  // (once per asset and level), kept out of frame_seconds.
  double prepare_seconds = 0, load_seconds = 0, simplify_seconds = 0, new_level_seconds = 0;
  double build_seconds = 0, trace_seconds = 0;
  double plan_seconds = 0;  // the part of simplify that is planning (forest only; 0 elsewhere)
  double frame_seconds() const {
    return load_seconds + simplify_seconds + build_seconds + trace_seconds;
  }
  // Memory. scene = geometry buffers handed to Embree + Embree's peak (its device memory
  // monitor): the frame's own. peak_rss: the process's resident peak during this frame
  // (VmHWM after resetting it through /proc/self/clear_refs; where that is not possible, the
  // peak since the process started, getrusage's ru_maxrss).
  size_t load_bytes = 0, geometry_bytes = 0, embree_peak_bytes = 0, scene_bytes = 0;
  size_t peak_rss_bytes = 0;
  bool peak_rss_per_frame = false;  // true when peak_rss_bytes is this frame's alone
  // Work.
  size_t elements = 0, elements_read = 0, elements_rendered = 0;  // of the measured object(s)
  size_t faces_rendered = 0;                                       // triangles traced, all objects
  // Error against the unsimplified frame.
  size_t object_pixels = 0;
  double rmse = 0, ssim = 1;              // over the object's pixels
  double rmse_image = 0, ssim_image = 1;  // over the whole image
  std::array<double, 3> mean{}, stddev{};                      // object's pixels, this frame
  std::array<double, 3> reference_mean{}, reference_stddev{};  // the same pixels, unsimplified
  // Dolly only: RMSE between this frame and the previous one of the same sequence, over the
  // object's pixels in either (NaN for the first frame and elsewhere).
  double frame_difference = 0;
  // Dolly only: pixels of the object whose luminance jumps by more than 10 % of the object's
  // mean luminance since the previous frame (a visible flicker).
  size_t popping_pixels = 0;
};

struct BenchReport {
  std::string suite;
  std::vector<BenchRow> rows;
  std::string summary;  // Markdown tables of the suite's results (the ratios, fronts, spikes)
  std::vector<std::string> files;  // what was written to the output folder
};

struct BenchOptions {
  std::string out_dir;               // CSV, plots, summary; empty: nothing is written
  std::ostream* progress = nullptr;  // one line per frame (with the elapsed time), or none
  // landscape: leaves in all (plants of at most 320,000, at least 100 plants), and the folder
  // its plants are packed into (kept and reused by later runs; empty: a temporary folder).
  size_t landscape_leaves = 4000000;
  std::string cache_dir;
  // landscape: which view of the plants is rendered: "field" (a square field seen across from
  // its near edge), "horizon" (the same plants spread evenly over the ground out to near the
  // horizon) or "both".
  std::string landscape_view = "both";
  // forest: instances, prototypes, and leaves per prototype (the cache folder is cache_dir).
  size_t forest_instances = 100000, forest_prototypes = 20, forest_leaves = 100000;
  // fidelity: leaves of the sagebrush (the grass field and the furball get 5/8 as many blades
  // and hairs); the default is the demo plant's 320,000.
  size_t fidelity_leaves = 320000;
  // fidelity: samples per pixel along each axis (4: 16 spp) and whether simplified aggregates
  // have their occluder set (SimplificationSettings::occluders; off: the kept elements occlude).
  int fidelity_samples_per_axis = 4;
  bool fidelity_occluders = false;
  // fidelity: SimplificationSettings::visibility_correction, and the assets to run by name
  // (select_fidelity_assets; empty: the suite's four).
  bool fidelity_visibility_correction = true;
  bool fidelity_visibility_correction_curves = false;  // ::visibility_correction_curves
  std::vector<std::string> fidelity_assets;
  // fidelity: the footprint lambda model instead of the paper's linear one
  // (simplification.lambda_model).
  bool fidelity_footprint_lambda = false;
  // fidelity: the asset's measured silhouette factor on Eq 6 (simplification.coverage).
  bool fidelity_coverage = true;
  // fidelity: smaller images get more samples per pixel, up to the largest image's samples in
  // all (FidelityConfig::equal_samples).
  bool fidelity_equal_samples = true;
  // every suite: Embree's build for every frame measured (render.bvh_quality), in place of the
  // suite's scenes' own; none: theirs (auto).
  std::optional<render::BvhQuality> bvh_quality;
};

// The suites' names, in the order of the header comment.
std::vector<std::string> bench_suites();

// Runs the suite and, with an out_dir, writes SUITE.csv (bench_csv), SUITE-summary.md and the
// plots SUITE-*.png into it. Throws InputError for an unknown suite name.
BenchReport run_bench(const std::string& suite, const BenchOptions& options = {});

// The CSV: a header line, then one line per row (NaN as an empty field).
std::string bench_csv(const std::vector<BenchRow>& rows);

// The process's resident peak in bytes (VmHWM from /proc/self/status, else ru_maxrss).
size_t peak_rss_bytes();

// Line and scatter plots, drawn with OpenImageIO (ImageBufAlgo::render_line, render_box and,
// when a TrueType font is found, render_text; without one the plot has no text). Written as PNG.
struct PlotSeries {
  std::string label;
  std::array<float, 3> color{0, 0, 0};  // linear RGB
  std::vector<double> x, y;             // points with a non-finite coordinate are left out
  bool lines = true, points = true;
  std::vector<std::string> point_labels;  // optional, one per point, drawn beside it
};
struct Plot {
  std::string title, x_label, y_label;
  bool log_x = false, log_y = false;
  std::vector<PlotSeries> series;
  int width = 720, height = 480;
  bool legend_outside = false;  // the legend right of the axes (the image is as wide), not over them
};
// Throws std::runtime_error naming the path if the image cannot be written.
void write_plot(const std::string& path, const Plot& plot);

}  // namespace thicket::bench
