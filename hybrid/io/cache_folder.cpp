#include "hybrid/io/cache_folder.h"

#include <unistd.h>

#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <system_error>

#include "hybrid/diagnostics.h"

namespace thicket::hybrid {

std::string default_cache_folder() {
  if (const char* dir = std::getenv("THICKET_CACHE_DIR")) return dir;
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg != nullptr && *xdg != '\0') {
    return std::string(xdg) + "/thicket";
  }
  if (const char* home = std::getenv("HOME"); home != nullptr && *home != '\0') {
    return std::string(home) + "/.cache/thicket";
  }
  return "";
}

std::string usable_cache_folder(const std::string& folder) {
  if (folder.empty()) return "";
  std::error_code error;
  std::filesystem::create_directories(folder, error);
  if (!error && !std::filesystem::is_directory(folder)) {
    error = std::make_error_code(std::errc::not_a_directory);
  }
  if (!error && ::access(folder.c_str(), W_OK | X_OK) != 0) {
    error = std::error_code(errno, std::generic_category());
  }
  if (error) {
    note_once("cache:" + folder,
              "the cache folder " + folder + " cannot be used (" + error.message() +
                  "): progressive meshes are recorded again on every run (set --cache-dir or "
                  "THICKET_CACHE_DIR to a writable folder, or --no-cache to silence this)");
    return "";
  }
  return folder;
}

std::string progressive_cache_file(const std::string& folder, const meshlod::Mesh& mesh,
                                   const meshlod::ProgressiveSettings& settings) {
  char name[40];
  std::snprintf(name, sizeof name, "%016" PRIx64 ".thkpm",
                meshlod::progressive_fingerprint(mesh, settings));
  return (std::filesystem::path(folder) / name).string();
}

}  // namespace thicket::hybrid
