#include "hybrid/cli/cli_conventions.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <system_error>

#include "hybrid/diagnostics.h"
#include "hybrid/input_error.h"
#include "hybrid/io/cache_folder.h"
#include "render/image_io.h"

namespace thicket::hybrid::cli {
namespace {

namespace fs = std::filesystem;

std::string folder_of(const std::string& path) {
  const fs::path parent = fs::path(path).parent_path();
  return parent.empty() ? "." : parent.string();
}

void check_folder_writable(const std::string& path, const std::string& flag,
                           const std::string& folder) {
  if (!fs::is_directory(folder)) {
    throw InputError(flag + " " + path + ": the output folder " + folder + " does not exist");
  }
  // access() alone answers for permissions only (root passes it on /proc and on read-only
  // mounts); making a file is the real test. The probe is unlinked at once, so nothing is left
  // behind even if the run is killed right after.
  const std::string probe = folder + "/.thicket-probe-" + std::to_string(::getpid());
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0600);
  if (fd < 0) {
    throw InputError(flag + " " + path + ": cannot write to the output folder " + folder + " (" +
                     std::error_code(errno, std::generic_category()).message() + ")");
  }
  ::close(fd);
  ::unlink(probe.c_str());
}

void check_not_an_input(const std::string& path, const std::string& flag,
                        const std::vector<std::string>& inputs) {
  for (const std::string& input : inputs) {
    std::error_code error;
    if (path == input || fs::equivalent(path, input, error)) {
      throw InputError(flag + " " + path + ": is an input of this run (" + input +
                       "); it would be overwritten");
    }
  }
}

std::string joined(const std::vector<std::string>& words) {
  std::string text;
  for (const std::string& w : words) text += (text.empty() ? "" : " ") + w;
  return text;
}

}  // namespace

std::string lower_extension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

void check_output_file(const std::string& path, const std::string& flag,
                       const std::vector<std::string>& extensions,
                       const std::vector<std::string>& inputs) {
  if (path.empty()) throw InputError(flag + ": needs a file name");
  const std::string ext = lower_extension(path);
  if (!extensions.empty() &&
      std::find(extensions.begin(), extensions.end(), ext) == extensions.end()) {
    throw InputError(flag + " " + path + ": must end in one of " + joined(extensions) +
                     " (got '" + ext + "')");
  }
  if (fs::is_directory(path)) throw InputError(flag + " " + path + ": is a folder, not a file");
  check_folder_writable(path, flag, folder_of(path));
  check_not_an_input(path, flag, inputs);
}

void check_image_output(const std::string& path, const std::string& flag,
                        const std::vector<std::string>& inputs) {
  if (!render::image_format_writable(path)) {
    throw InputError(flag + " " + path + ": OpenImageIO has no writer for '" +
                     lower_extension(path) + "' (use .exr for every channel, .png, .jpg, .tif, "
                     ".hdr, ...)");
  }
  check_output_file(path, flag, {}, inputs);
}

void make_output_folder(const std::string& path, const std::string& flag) {
  static const std::vector<std::string> kFileTypes = {
      ".ply", ".obj", ".off", ".stl", ".gltf", ".glb", ".hair", ".png", ".exr", ".jpg", ".json", ".thkel"};
  if (std::find(kFileTypes.begin(), kFileTypes.end(), lower_extension(path)) !=
      kFileTypes.end()) {
    throw InputError(flag + " " + path + ": names a file, but this output is a folder (a file "
                                         "per object)");
  }
  if (fs::exists(path) && !fs::is_directory(path)) {
    throw InputError(flag + " " + path + ": exists and is not a folder");
  }
  std::string trimmed = path;  // "out/" names the folder "out"
  while (trimmed.size() > 1 && trimmed.back() == '/') trimmed.pop_back();
  const std::string parent = folder_of(trimmed);
  if (!fs::is_directory(path)) {
    check_folder_writable(path, flag, parent);
    fs::create_directory(path);
  }
  check_folder_writable(path, flag, path);
}

CLI::Validator perfect_square() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        long long n = 0;
        size_t used = 0;
        try {
          n = std::stoll(text, &used);
        } catch (const std::exception&) {
          return "must be a positive perfect square (1, 4, 9, 16, ...), got '" + text + "'";
        }
        const auto root = static_cast<long long>(std::llround(std::sqrt(double(std::max(n, 0LL)))));
        if (used != text.size() || n < 1 || n > 65536 || root * root != n) {
          return "must be a perfect square in [1, 65536] (1, 4, 9, 16, ...), got " + text;
        }
        return "";
      },
      "SQUARE");
}

CLI::Validator integer_at_least(long long lo) {
  return CLI::Validator(
      [lo](std::string& text) -> std::string {
        size_t used = 0;
        long long n = 0;
        try {
          n = std::stoll(text, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (used != text.size() || text.empty() || n < lo) {
          return "must be an integer >= " + std::to_string(lo) + ", got " + text;
        }
        return "";
      },
      "INT>=" + std::to_string(lo));
}

CLI::Validator number_at_least(double lo, bool strict) {
  char number[32];
  std::snprintf(number, sizeof number, "%g", lo);
  const std::string bound = (strict ? "> " : ">= ") + std::string(number);
  return CLI::Validator(
      [lo, strict, bound](std::string& text) -> std::string {
        size_t used = 0;
        double x = 0;
        try {
          x = std::stod(text, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        const bool in_range = std::isfinite(x) && (strict ? x > lo : x >= lo);
        if (used != text.size() || text.empty() || !in_range) {
          return "must be a number " + bound + ", got " + text;
        }
        return "";
      },
      "NUMBER" + bound);
}

void CommonFlags::add_to(CLI::App* app, bool caches) {
  CLI::Option* q = app->add_flag("-q,--quiet", quiet, "Print errors only (no notes or progress)");
  app->add_flag("-v,--verbose", verbose, "Print every step with its time")->excludes(q);
  if (!caches) return;
  CLI::Option* dir = app->add_option(
      "--cache-dir", cache_dir,
      "Folder of the cache (progressive meshes, imports thicket prepare stored), shared by every "
      "asset (default $THICKET_CACHE_DIR, else $XDG_CACHE_HOME/thicket or ~/.cache/thicket)");
  app->add_flag("--no-cache", no_cache, "Neither read nor write the cache")->excludes(dir);
}

std::string CommonFlags::apply() const {
  set_verbosity(quiet ? Verbosity::quiet : verbose ? Verbosity::verbose : Verbosity::normal);
  if (no_cache) return "";
  if (cache_dir.empty()) return default_cache_folder();
  // A folder the user named must work: an error, not a note and a slow run.
  std::error_code error;
  fs::create_directories(cache_dir, error);
  if (error || !fs::is_directory(cache_dir) || ::access(cache_dir.c_str(), W_OK | X_OK) != 0) {
    throw InputError("--cache-dir " + cache_dir + ": cannot be created or written" +
                     (error ? " (" + error.message() + ")" : ""));
  }
  return cache_dir;
}

}  // namespace thicket::hybrid::cli
