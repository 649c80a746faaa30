// thicket-simplify: `thicket simplify MESH -o OUT ...` in a program that links only what a mesh,
// element file or hair model needs (meshlod, the file formats, classification, stochastic
// simplification), executed by the launcher (hybrid/launcher/) for `thicket simplify`.
// thicket-engine links OpenImageIO, whose Debian build loads ~260 shared libraries, all bound at
// start-up: 0.3-0.4 s before main(), as long as meshlod takes to decimate a 50,000-face mesh.
// What this program does not do itself it hands to thicket-engine, executed in its place with
// the same arguments before its output is written (hand_over.h): a scene (the renderer plans its
// frame), a texture to read or write (OpenImageIO; deferred.cpp), --help and every usage error
// (so every message and exit code is the engine's own). The mesh path is the engine's code
// (hybrid/cli/simplify_command.cpp), so the outputs are the same.
#include <CLI/CLI.hpp>

#include "hybrid/cli/simplify_command.h"
#include "hybrid/lean/hand_over.h"

int main(int argc, char** argv) {
  using namespace thicket::hybrid;
  lean::remember_arguments(argc, argv);
  CLI::App app{"thicket simplify", "thicket"};
  app.require_subcommand(1);
  app.option_defaults()->always_capture_default();  // as the engine's (the same validators)
  const cli::Command simplify = cli::add_simplify_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError&) {
    lean::hand_over_to_engine();  // --help, --version, any usage error: the engine says it
  }
  if (simplify.app->parsed()) return cli::run_reporting_errors(simplify);
  lean::hand_over_to_engine();
}
