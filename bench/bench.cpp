// `thicket bench SUITE` (bench.h): runs a suite's experiments (bench/suites/) and writes its
// CSV and summary. Each experiment renders a frame unsimplified first, then the variants at the
// same camera and sampling seed, so every error is the simplification's alone and every ratio is
// within one run.

#include "bench/bench.h"

#include <algorithm>
#include <filesystem>

#include "bench/runner.h"
#include "bench/suites/fidelity.h"
#include "bench/suites/suite.h"
#include "hybrid/input_error.h"
#include "files/atomic_file.h"

namespace thicket::bench {
using namespace hybrid;

std::vector<std::string> bench_suites() {
  return {"receding", "mixed", "landscape", "forest", "hair", "quick", "blur", "fidelity", "meshes"};
}

BenchReport run_bench(const std::string& suite, const BenchOptions& options) {
  const std::vector<std::string> suites = bench_suites();
  if (std::find(suites.begin(), suites.end(), suite) == suites.end()) {
    throw InputError("bench: unknown suite \"" + suite +
                     "\" (receding, mixed, landscape, forest, hair, quick, blur, fidelity or meshes)");
  }
  if (!options.out_dir.empty()) std::filesystem::create_directories(options.out_dir);
  Runner run(suite, options);
  measure_with_bvh_quality(options.bvh_quality);
  run.summary() << "## Suite `" << suite << "`\n\n";
  if (options.bvh_quality) {
    run.summary() << "Every timed frame built with Embree's " << render::bvh_quality_name(*options.bvh_quality)
                  << " quality (`--bvh-quality`), not its scene's own.\n\n";
  }
  if (suite == "receding" || suite == "quick") {
    const SuiteConfig c = suite == "quick" ? quick_config() : receding_config();
    receding(run, c);
    figure2(run, c);
    tradeoff(run, c);
    tradeoff_blur(run, c);
    dolly(run, c);
  } else if (suite == "mixed") {
    mixed(run);
  } else if (suite == "meshes") {
    meshes(run);
  } else if (suite == "hair") {
    hair(run);
  } else if (suite == "blur") {
    blur_amounts(run);
  } else if (suite == "forest") {
    forest(run, options);
  } else if (suite == "fidelity") {
    fidelity(run, options);
  } else {
    landscape(run, options);
  }
  BenchReport report;
  report.suite = suite;
  report.rows = run.rows();
  report.summary = run.summary().str();
  if (!options.out_dir.empty()) {
    // fidelity writes its own fidelity.csv (one line per cell); its frames go beside it.
    const std::string csv = run.output(suite == "fidelity" ? "fidelity-frames.csv" : suite + ".csv");
    files::write_file_atomically(csv, bench_csv(report.rows));
    const std::string md = run.output(suite + "-summary.md");
    files::write_file_atomically(md, report.summary);
  }
  report.files = run.files();
  return report;
}

}  // namespace thicket::bench
