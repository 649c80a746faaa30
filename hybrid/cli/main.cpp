// thicket-engine: every `thicket` subcommand (the `thicket` launcher, hybrid/launcher/, executes
// it). Exit codes: 0 success, 2 bad usage or bad input (the message names the file and what is
// wrong), 1 any other failure. Each subcommand lives in hybrid/cli/.
#include <CLI/CLI.hpp>
#include <iostream>
#include <string>
#include <vector>

#include "hybrid/cli/assemble_command.h"
#include "hybrid/cli/bench_command.h"
#include "hybrid/cli/classify_command.h"
#include "hybrid/cli/compare_command.h"
#include "hybrid/cli/demo_command.h"
#include "hybrid/cli/pack_command.h"
#include "hybrid/cli/prepare_command.h"
#include "hybrid/cli/render_command.h"
#include "hybrid/cli/scene_command.h"
#include "hybrid/cli/simplify_command.h"
#include "hybrid/cli/slurm_command.h"
#include "hybrid/cli/version.h"
#include "hybrid/input_error.h"
#include "hybrid/nearest_name.h"

namespace {

using thicket::hybrid::nearest_name;

std::string did_you_mean(const std::string& suggestion) {
  return suggestion.empty() ? "" : " (did you mean '" + suggestion + "'?)";
}

// `thicket rendr`: CLI11 would answer "A subcommand is required"; name the word and the nearest
// subcommand instead. Returns the message, or "" when argv[1] is a subcommand or a flag.
std::string unknown_subcommand(const CLI::App& app, int argc, char** argv) {
  if (argc < 2 || argv[1][0] == '-') return "";
  std::vector<std::string> names;
  for (const CLI::App* sub : app.get_subcommands({})) names.push_back(sub->get_name());
  for (const std::string& name : names) {
    if (name == argv[1]) return "";
  }
  return std::string("unknown subcommand '") + argv[1] + "'" +
         did_you_mean(nearest_name(argv[1], names)) + "; run thicket --help for the list";
}

// The subcommand that was being parsed (or the top level).
const CLI::App* parsed_subcommand(const CLI::App& app) {
  for (const CLI::App* sub : app.get_subcommands({})) {
    if (sub->parsed()) return sub;
  }
  return &app;
}

// Arguments CLI11 did not expect, each flag with the nearest flag the subcommand has.
std::string unexpected_arguments(const CLI::App& app, const std::vector<std::string>& extras) {
  const CLI::App* sub = parsed_subcommand(app);
  std::vector<std::string> flags;
  for (const CLI::Option* option : sub->get_options()) {
    for (const std::string& l : option->get_lnames()) flags.push_back("--" + l);
    for (const std::string& s : option->get_snames()) flags.push_back("-" + s);
  }
  std::string message;
  for (const std::string& extra : extras) {
    if (extra.empty() || extra[0] != '-') continue;
    const std::string flag = extra.substr(0, extra.find('='));
    message += (message.empty() ? "" : "; ") + std::string("unknown flag '") + flag + "'" +
               did_you_mean(nearest_name(flag, flags));
  }
  if (message.empty()) {
    for (const std::string& extra : extras) message += (message.empty() ? "" : " ") + extra;
    message = "unexpected argument(s): " + message;
  }
  const std::string name = sub == &app ? "thicket" : "thicket " + sub->get_name();
  return name + ": " + message + "; run " + name + " --help";
}

}  // namespace

int main(int argc, char** argv) {
  using namespace thicket::hybrid;
  CLI::App app{
      "thicket: renders scenes with enormous geometric detail, simplifying connected "
      "meshes by decimation and aggregates (leaves, grass, hair) stochastically",
      "thicket"};
  app.set_version_flag("-V,--version", cli::version_text());
  app.require_subcommand(1);
  // Every --help shows each option's default (inherited by the subcommands added below).
  app.option_defaults()->always_capture_default();
  std::vector<cli::Command> commands;
  commands.push_back(cli::add_render_command(app));
  commands.push_back(cli::add_classify_command(app));
  commands.push_back(cli::add_compare_command(app));
  commands.push_back(cli::add_demo_command(app));
  commands.push_back(cli::add_simplify_command(app));
  commands.push_back(cli::add_pack_command(app));
  commands.push_back(cli::add_bench_command(app));
  commands.push_back(cli::add_scene_command(app));
  commands.push_back(cli::add_assemble_command(app));
  commands.push_back(cli::add_prepare_command(app));
  commands.push_back(cli::add_slurm_command(app));

  if (const std::string unknown = unknown_subcommand(app, argc, argv); !unknown.empty()) {
    std::cerr << "thicket: " << unknown << "\n";
    return 2;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ExtrasError&) {
    std::cerr << unexpected_arguments(app, parsed_subcommand(app)->remaining()) << "\n";
    return 2;
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  for (const cli::Command& command : commands) {
    if (command.app->parsed()) return cli::run_reporting_errors(command);
  }
  return 1;
}
