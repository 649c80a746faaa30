#include "hybrid/lean/hand_over.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <string>

#include "hybrid/launcher/own_folder.h"

namespace thicket::hybrid::lean {
namespace {

char** arguments = nullptr;

// thicket-simplify and thicket-render are installed beside thicket-engine (the build tree's
// hybrid/, or libexec/thicket), where the launcher found them.
std::string engine_path() { return own_folder() + "/thicket-engine"; }

}  // namespace

void remember_arguments(int /*argc*/, char** argv) { arguments = argv; }

void hand_over_to_engine() {
  // Whatever was said so far is out before the engine starts saying its part.
  std::cout.flush();
  std::cerr.flush();
  std::fflush(nullptr);
  const std::string engine = engine_path();
  ::execv(engine.c_str(), arguments);
  std::fprintf(stderr, "thicket: cannot run %s: %s\n", engine.c_str(), std::strerror(errno));
  std::_Exit(1);
}

}  // namespace thicket::hybrid::lean
