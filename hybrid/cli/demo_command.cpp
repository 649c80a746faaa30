#include "hybrid/cli/demo_command.h"

#include <iostream>
#include <memory>

#include "bench/demo.h"
#include "hybrid/cli/cli_conventions.h"

namespace thicket::hybrid::cli {

Command add_demo_command(CLI::App& parent) {
  auto out = std::make_shared<std::string>("thicket-demo");
  CLI::App* app = parent.add_subcommand(
      "demo", "Render the built-in demo scene near to far, simplified and unsimplified, and "
              "print a table of time, memory and error");
  auto common = std::make_shared<CommonFlags>();
  app->add_option("-o,--output,--out", *out, "Output folder (created in an existing folder)");
  common->add_to(app, false);
  return {app, [out, common] {
            common->apply();
            make_output_folder(*out, "-o");
            return bench::run_demo(*out, std::cout);
          }};
}

}  // namespace thicket::hybrid::cli
