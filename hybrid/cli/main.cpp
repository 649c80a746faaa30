// The thicket command line. Exit codes: 0 success, 2 bad usage or bad input (the message names
// the file and what is wrong), 1 any other failure. Each subcommand lives in hybrid/cli/.
#include <CLI/CLI.hpp>

#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "hybrid/cli/bench_command.h"
#include "hybrid/cli/classify_command.h"
#include "hybrid/cli/compare_command.h"
#include "hybrid/cli/demo_command.h"
#include "hybrid/cli/pack_command.h"
#include "hybrid/cli/render_command.h"
#include "hybrid/cli/scene_command.h"
#include "hybrid/cli/simplify_command.h"
#include "hybrid/input_error.h"

namespace {

// A large frame allocates gigabytes of fresh geometry (simplified elements, Embree's buffers);
// in 4 KiB pages the kernel's page faults cost more than the work itself: measured on the
// 100-million-leaf landscape (BENCHMARKS.md), the simplify step took 181 s in 4 KiB pages and
// 21 s with transparent huge pages. glibc (2.35 and later) backs its large allocations with
// transparent huge pages when the tunable glibc.malloc.hugetlb=1 is set, and reads tunables
// only at start-up; so, where the kernel offers huge pages on request and the user has not
// chosen tunables, thicket sets it and executes itself again, once. THICKET_HUGE_PAGES=0 (or
// any GLIBC_TUNABLES of the user's) leaves the process as it is.
void use_huge_pages(char** argv) {
  if (std::getenv("GLIBC_TUNABLES") != nullptr) return;
  const char* choice = std::getenv("THICKET_HUGE_PAGES");
  if (choice != nullptr && std::strcmp(choice, "0") == 0) return;
  std::string mode;
  std::getline(std::ifstream("/sys/kernel/mm/transparent_hugepage/enabled"), mode);
  if (mode.find("[madvise]") == std::string::npos && mode.find("[always]") == std::string::npos) {
    return;
  }
  if (::setenv("GLIBC_TUNABLES", "glibc.malloc.hugetlb=1", 1) != 0) return;
  ::execv("/proc/self/exe", argv);
  ::unsetenv("GLIBC_TUNABLES");  // exec failed: carry on as we are
}

}  // namespace

int main(int argc, char** argv) {
  use_huge_pages(argv);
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
  commands.push_back(cli::add_scene_command(app));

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
