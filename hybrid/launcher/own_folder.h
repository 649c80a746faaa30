// The folder of the running program (/proc/self/exe), or "." when it cannot be read: where the
// launcher looks for the programs it executes, and thicket-simplify for the engine beside it.
// Header-only, with nothing but libc, so that both stay free of the engine's libraries.
#pragma once

#include <limits.h>
#include <unistd.h>

#include <string>

namespace thicket::hybrid {

inline std::string own_folder() {
  char self[PATH_MAX];
  const ssize_t n = ::readlink("/proc/self/exe", self, sizeof self - 1);
  if (n <= 0) return ".";
  self[n] = '\0';
  const std::string path(self);
  return path.substr(0, path.rfind('/'));
}

}  // namespace thicket::hybrid
