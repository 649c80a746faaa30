// The conventions every thicket subcommand shares, so that they cannot drift apart:
// - outputs: -o/--output; checked before any import or simplification; the folder that holds an
//   output file must exist and take new files (thicket never creates it: a typo in a folder
//   name is an error, not a new folder), while an output that is itself a folder (a scene's
//   simplify, demo, bench) is created inside an existing parent; extensions are
//   case-insensitive; an output never replaces one of the run's inputs;
// - flag values checked up front (ranges, perfect squares), with the flag in the message;
// - --quiet / --verbose (hybrid/diagnostics.h); --cache-dir / --no-cache (hybrid/io/cache_folder.h).
#pragma once

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace thicket::hybrid::cli {

// Lower-case extension with its dot (".png"), "" when there is none.
std::string lower_extension(const std::string& path);

// Throws InputError (exit 2) naming `path` and `flag` when the file cannot be an output: its
// folder is missing or not writable, it is a folder, its extension is not one of `extensions`
// (lower-case, with dots; empty: any), or it is one of `inputs` (the same file, by path or by
// identity).
void check_output_file(const std::string& path, const std::string& flag,
                       const std::vector<std::string>& extensions,
                       const std::vector<std::string>& inputs = {});
// The same for an image output: any format OpenImageIO writes (render/image_io.h).
void check_image_output(const std::string& path, const std::string& flag,
                        const std::vector<std::string>& inputs = {});
// An output that is a folder: created if missing (its parent must exist), refused if it is a
// file or if its name has an extension of a file thicket writes (-o scene.ply for a scene).
void make_output_folder(const std::string& path, const std::string& flag);

// Samples per pixel: a positive perfect square (CLI11 validator).
CLI::Validator perfect_square();
// An integer >= lo, said as such ("must be an integer >= 0, got -3").
CLI::Validator integer_at_least(long long lo);
// A finite number >= lo (> lo when `strict`).
CLI::Validator number_at_least(double lo, bool strict = false);

// Verbosity and cache flags of a subcommand; apply() sets them process-wide once parsed.
struct CommonFlags {
  bool quiet = false, verbose = false, no_cache = false;
  std::string cache_dir;
  void add_to(CLI::App* app, bool caches);
  // Sets hybrid::set_verbosity; returns the cache folder to use ("" for none).
  std::string apply() const;
};

}  // namespace thicket::hybrid::cli
