// The thicket command line. Exit codes: 0 success, 2 bad usage or bad input (the message names
// the file and what is wrong), 1 any other failure. Each subcommand lives in hybrid/cli/.
#include <CLI/CLI.hpp>

#include <iostream>
#include <vector>

#include "hybrid/cli/bench_command.h"
#include "hybrid/cli/classify_command.h"
#include "hybrid/cli/compare_command.h"
#include "hybrid/cli/demo_command.h"
#include "hybrid/cli/pack_command.h"
#include "hybrid/cli/render_command.h"
#include "hybrid/cli/simplify_command.h"
#include "hybrid/input_error.h"

int main(int argc, char** argv) {
  using namespace thicket::hybrid;
  CLI::App app{"thicket: renders scenes with enormous geometric detail, simplifying connected "
               "meshes by decimation and aggregates (leaves, grass, hair) stochastically"};
  app.require_subcommand(1);
  std::vector<cli::Command> commands;
  commands.push_back(cli::add_render_command(app));
  commands.push_back(cli::add_classify_command(app));
  commands.push_back(cli::add_compare_command(app));
  commands.push_back(cli::add_demo_command(app));
  commands.push_back(cli::add_simplify_command(app));
  commands.push_back(cli::add_pack_command(app));
  commands.push_back(cli::add_bench_command(app));

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  try {
    for (const cli::Command& command : commands) {
      if (command.app->parsed()) return command.run();
    }
  } catch (const InputError& e) {
    std::cerr << "thicket: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "thicket: " << e.what() << "\n";
    return 1;
  }
  return 1;
}
