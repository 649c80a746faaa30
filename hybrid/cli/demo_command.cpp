#include "hybrid/cli/demo_command.h"

#include <iostream>
#include <memory>

#include "bench/demo.h"

namespace thicket::hybrid::cli {

Command add_demo_command(CLI::App& parent) {
  auto out = std::make_shared<std::string>("thicket-demo");
  CLI::App* app = parent.add_subcommand(
      "demo", "Render the built-in demo scene near to far, simplified and unsimplified, and "
              "print a table of time, memory and error");
  app->add_option("--out", *out, "Output folder");
  return {app, [out] { return bench::run_demo(*out, std::cout); }};
}

}  // namespace thicket::hybrid::cli
