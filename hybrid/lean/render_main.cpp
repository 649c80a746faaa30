// thicket-render: `thicket render --tile I/N` and `--region`, the render tasks of a split frame,
// in a program that does not link OpenImageIO, executed by the launcher (hybrid/launcher/) for a
// render of a part of a frame. thicket-engine's ~260 shared libraries cost 0.3-0.4 CPU s before
// main(), paid by every task of a split frame and not by the whole-frame render: 4 tiles of the
// demo paid 1.3 s of their 2.7 s for it (bench/tiles.md). The render is the engine's code
// (hybrid/cli/render_command.cpp, the same planning, simplification and renderer), so the pixels
// are the same; a part is written as EXR by exr_part.h. What this program does not do itself it
// hands to thicket-engine, executed in its place with the same arguments before any output is
// written (hand_over.h): a whole frame (every frame file is OpenImageIO's), a textured scene
// (render_deferred.cpp), --help and every usage error (so every message and exit code is the
// engine's own).
#include <CLI/CLI.hpp>

#include "hybrid/cli/render_command.h"
#include "hybrid/lean/hand_over.h"

int main(int argc, char** argv) {
  using namespace thicket::hybrid;
  lean::remember_arguments(argc, argv);
  CLI::App app{"thicket render", "thicket"};
  app.require_subcommand(1);
  app.option_defaults()->always_capture_default();  // as the engine's (the same validators)
  const cli::Command render = cli::add_render_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError&) {
    lean::hand_over_to_engine();  // --help, --version, any usage error: the engine says it
  }
  const bool part = render.app->parsed() && (render.app->get_option("--tile")->count() > 0 ||
                                             render.app->get_option("--region")->count() > 0);
  if (part) return cli::run_reporting_errors(render);
  lean::hand_over_to_engine();
}
