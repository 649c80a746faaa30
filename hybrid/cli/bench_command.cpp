#include "hybrid/cli/bench_command.h"

#include <cmath>
#include <iostream>
#include <memory>
#include <string>

#include "bench/bench.h"
#include "bench/suites/fidelity.h"
#include "hybrid/input_error.h"
#include "hybrid/cli/cli_conventions.h"

namespace thicket::hybrid::cli {
namespace {

// A fidelity switch: "on" or "off", into `value` (its default stays as set).
void add_switch(CLI::App* app, const std::string& name, std::string& value,
                const std::string& description) {
  app->add_option(name, value, description)->check(CLI::IsMember({"on", "off"}));
}

// The forest's instances and prototypes (its leaves per prototype are --leaves).
void add_forest_sizes(CLI::App* app, double& instances, size_t& prototypes) {
  app->add_option("--instances", instances, "forest: instances placed, e.g. 1e5 (the default)")
      ->check(CLI::Range(1.0, 1e8));
  app->add_option("--prototypes", prototypes,
                  "forest: distinct plant prototypes the instances are drawn from (default 20)")
      ->check(CLI::Range(1, 10000));
}

}  // namespace

Command add_bench_command(CLI::App& parent) {
  struct Options {
    std::string suite;
    std::string out = "thicket-bench";
    double leaves = 4e6;
    double instances = 1e5;
    size_t prototypes = 20;
    std::string cache;
    std::string view = "both";
    int spp = 16;
    std::string occluders = "off";
    std::string visibility_correction;  // on or off; unset: on unless --occluders on
    std::string visibility_correction_curves = "off";
    std::vector<std::string> assets;
    std::string lambda_model = "linear";
    std::string coverage;  // on or off; unset: as --visibility-correction
    std::string equal_samples = "on";
    std::string bvh_quality;  // empty: each scene's own (render.bvh_quality)
  };
  auto options = std::make_shared<Options>();
  CLI::App* app = parent.add_subcommand(
      "bench", "Run a benchmark suite: render time, memory and image error of simplified frames "
               "against unsimplified ones; writes SUITE.csv, SUITE-summary.md and plots");
  app->add_option("suite", options->suite,
                  "receding (Figures 2 and 11, time against error sharp and blurred, dolly), "
                  "mixed (the demo scene), landscape (many plants: a field, and to the horizon), "
                  "forest (100,000 instances of 20 prototypes to the horizon, 10^10 leaves), "
                  "hair (a furball with motion blur, defocus and its own spin), blur (the best "
                  "h_blur against the amount of blur), fidelity (the sagebrush, grass and furball "
                  "against their unsimplified selves with shadows and sky light, over order seeds "
                  "and three suns), meshes (the image error of decimated meshes across "
                  "faces_per_pixel, smooth and flat) or quick (small, for CI)")
      ->required()
      ->check(CLI::IsMember(bench::bench_suites()));
  app->add_option("-o,--output,--out", options->out,
                  "Output folder (created in an existing folder)");
  auto common = std::make_shared<CommonFlags>();
  common->add_to(app, false);
  // Each suite checks its own lower bound (landscape: 100,000).
  CLI::Option* leaves =
      app->add_option("--leaves", options->leaves,
                      "landscape: leaves in all, e.g. 1e8 (default 4e6; plants of at most "
                      "320,000); forest: leaves per prototype (default 100,000); fidelity: leaves of the sagebrush, the grass and the furball "
                      "get 5/8 as many blades and hairs (default 320,000)")
          ->check(CLI::Range(1e3, 1e11));
  add_forest_sizes(app, options->instances, options->prototypes);
  app->add_option("--cache", options->cache,
                  "landscape and forest: folder the plants are packed into, kept and reused by "
                  "later runs (default: a temporary folder, removed)");
  app->add_option("--view", options->view,
                  "landscape: field (a square field of plants seen across from its near edge), "
                  "horizon (the same plants spread evenly over the ground out to near the "
                  "horizon) or both (default)")
      ->check(CLI::IsMember({"field", "horizon", "both"}));
  app->add_option("--spp", options->spp,
                  "fidelity: samples per pixel, a square (default 16; 64 or more to measure "
                  "biases of 1 %: the renderer's own noise in a plant's mean is several % at 16)")
      ->check(perfect_square());
  add_switch(app, "--occluders", options->occluders,
             "fidelity: on or off (default, as in scenes): whether simplified aggregates hand "
             "shadow and sky rays their occluder set (the scene key simplification.occluders)");
  add_switch(app, "--visibility-correction", options->visibility_correction,
             "fidelity: on (default, as in scenes, unless --occluders on) or off: whether the "
             "kept elements' escaping shadow and sky rays carry the asset's measured escape "
             "weights (the scene key simplification.visibility_correction)");
  add_switch(app, "--visibility-correction-curves", options->visibility_correction_curves,
             "fidelity: on or off (default, as in scenes): the escape weights for aggregates of "
             "curves alone too (the scene key simplification.visibility_correction_curves)");
  app->add_option("--assets", options->assets,
                  "fidelity: the assets to run, comma-separated (default: sagebrush, grass, "
                  "furball, sagebrush-cards; also shrub-dense and shrub-scattered)")
      ->delimiter(',');
  app->add_option("--lambda-model", options->lambda_model,
                  "fidelity: linear (default, as in scenes) or footprint, what Eq 2 takes in place "
                  "of b (the scene key simplification.lambda_model)")
      ->check(CLI::IsMember({"footprint", "linear"}));
  add_switch(app, "--coverage", options->coverage,
             "fidelity: on or off (default: as --visibility-correction, as in scenes): whether "
             "Eq 6 takes the asset's measured silhouette factor (the scene key "
             "simplification.coverage)");
  add_switch(app, "--equal-samples", options->equal_samples,
             "fidelity: on (default) or off: whether images smaller than the largest get more "
             "samples per pixel (--spp is the largest's), up to as many samples in all, so that "
             "a far object's mean is measured as precisely as a near one's");
  app->add_option("--bvh-quality", options->bvh_quality,
                  "every suite: Embree's build for every frame, auto, low, medium or high "
                  "(default: the scenes' own, auto; the scene key render.bvh_quality), to measure "
                  "the build's trade on the suites' frames")
      ->check(CLI::IsMember({"auto", "low", "medium", "high"}));
  return {app, [options, leaves, common] {
            common->apply();
            if (options->visibility_correction.empty()) {  // as a scene that names only occluders
              options->visibility_correction = options->occluders == "on" ? "off" : "on";
            }
            if (options->coverage.empty()) options->coverage = options->visibility_correction;
            if (options->occluders == "on" && options->visibility_correction == "on") {
              throw InputError("--visibility-correction cannot be used with --occluders on (both "
                               "correct the kept elements' light, each its own way)");
            }
            if (!options->assets.empty()) {  // the names, checked before anything runs
              bench::FidelityConfig names = bench::fidelity_config(1);
              try {
                bench::select_fidelity_assets(names, options->assets, 1);
              } catch (const std::invalid_argument& e) {
                throw InputError(std::string("--assets: ") + e.what());
              }
            }
            make_output_folder(options->out, "-o");
            bench::BenchOptions settings;
            settings.out_dir = options->out;
            settings.progress = &std::cerr;
            settings.landscape_leaves = static_cast<size_t>(options->leaves);
            if (leaves->count() > 0) settings.fidelity_leaves = static_cast<size_t>(options->leaves);
            settings.forest_instances = static_cast<size_t>(options->instances);
            settings.forest_prototypes = options->prototypes;
            settings.forest_leaves =
                leaves->count() > 0 ? static_cast<size_t>(options->leaves) : 100000;
            settings.cache_dir = options->cache;
            settings.landscape_view = options->view;
            settings.fidelity_samples_per_axis =
                static_cast<int>(std::lround(std::sqrt(double(options->spp))));
            settings.fidelity_occluders = options->occluders == "on";
            settings.fidelity_visibility_correction = options->visibility_correction == "on";
            settings.fidelity_visibility_correction_curves =
                options->visibility_correction_curves == "on";
            settings.fidelity_assets = options->assets;
            settings.fidelity_footprint_lambda = options->lambda_model == "footprint";
            settings.fidelity_coverage = options->coverage == "on";
            settings.fidelity_equal_samples = options->equal_samples == "on";
            if (!options->bvh_quality.empty()) {
              settings.bvh_quality = render::parse_bvh_quality(options->bvh_quality);
            }
            const bench::BenchReport report = bench::run_bench(options->suite, settings);
            std::cout << report.summary;
            for (const std::string& file : report.files) {
              std::cout << options->out << "/" << file << "\n";
            }
            return 0;
          }};
}

}  // namespace thicket::hybrid::cli
