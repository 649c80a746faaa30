#include "hybrid/lean/hand_over.h"

#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <string>

namespace thicket::hybrid::lean {
namespace {

char** arguments = nullptr;

// The launcher's rule (hybrid/launcher/launcher.cpp): beside this program, else installed.
std::string engine_path() {
  char self[PATH_MAX];
  const ssize_t n = ::readlink("/proc/self/exe", self, sizeof self - 1);
  std::string folder = ".";
  if (n > 0) {
    self[n] = '\0';
    folder = std::string(self);
    folder = folder.substr(0, folder.rfind('/'));
  }
  return folder + "/thicket-engine";
}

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
