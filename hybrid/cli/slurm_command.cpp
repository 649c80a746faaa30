// thicket slurm --print: a shot as three Slurm batch scripts, each task one thicket command, so
// that any scheduler can run the same split:
//   prepare.sbatch   thicket prepare SCENE --cache-dir CACHE              (once)
//   render.sbatch    thicket render SCENE --frames F:F --tile T/N ...     (task k: frame A + k / N,
//                                                                         tile k % N)
//   assemble.sbatch  thicket assemble -o FRAME TILE...                    (task f: frame A + f)
// Every path is absolute (tasks run wherever Slurm starts them), logs and stats go beside the
// outputs, a task whose output exists exits at once (re-running the chain skips finished work)
// and a failed task names its frame and tile and the command that re-runs it alone.
#include "hybrid/cli/slurm_command.h"

#include <unistd.h>

#include <climits>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "hybrid/cli/cli_conventions.h"
#include "hybrid/cli/frame_tiles.h"
#include "hybrid/input_error.h"

namespace thicket::hybrid::cli {
namespace {

namespace fs = std::filesystem;

struct SlurmOptions {
  std::string scene, out, frames, partition;
  int tiles = 1;
  bool print = false;
  CommonFlags common;
};

// A word for bash, single-quoted: any path survives.
std::string quoted(const std::string& word) {
  std::string q = "'";
  for (char c : word) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// This program: the tasks run the same build of thicket that wrote their scripts.
std::string self_path() {
  char self[PATH_MAX];
  const ssize_t n = ::readlink("/proc/self/exe", self, sizeof self - 1);
  if (n <= 0) return "thicket";
  self[n] = '\0';
  return self;
}

// The shot, with every path absolute.
struct Shot {
  std::string engine, scene, out, cache, partition, logs;
  long first = 0, last = 0;
  int tiles = 1;
  long frame_count() const { return last - first + 1; }
  std::string frame(long f) const { return frame_path(out, f); }
  // What the render task of tile t writes, as a pattern for render --frames F:F: the frame's
  // pattern with ".tileT.exr" for its extension ("f####.png" -> "f####.tile2.exr"); the frame's
  // own pattern when frames are not split.
  std::string render_pattern(int t) const {
    if (tiles == 1) return out;
    const fs::path p(out);
    return (p.parent_path() / (p.stem().string() + ".tile" + std::to_string(t) + ".exr")).string();
  }
  std::string tile(long f, int t) const { return frame_path(render_pattern(t), f); }
};

std::string header(const Shot& s, const std::string& job, const std::string& array) {
  std::string text = "#!/bin/bash\n#SBATCH --job-name=thicket-" + job + "\n";
  if (!array.empty()) text += "#SBATCH --array=" + array + "\n";
  text += "#SBATCH --output=" + s.logs + "/thicket-" + job + (array.empty() ? "-%j" : "-%A_%a") +
          ".log\n";
  if (!s.partition.empty()) text += "#SBATCH --partition=" + s.partition + "\n";
  return text + "set -u\n";
}

std::string prepare_script(const Shot& s) {
  return header(s, "prepare", "") + "exec " + quoted(s.engine) + " prepare " + quoted(s.scene) +
         " --cache-dir " + quoted(s.cache) + "\n";
}

// Task k renders tile k % tiles of frame first + k / tiles. It is done when its tile or its
// frame exists (a re-run of the chain after assembly renders nothing again).
std::string render_script(const Shot& s) {
  const long tasks = s.frame_count() * s.tiles;
  std::ostringstream t;
  t << header(s, "render", "0-" + std::to_string(tasks - 1));
  t << "k=${SLURM_ARRAY_TASK_ID:?run as a Slurm array task, or set SLURM_ARRAY_TASK_ID}\n";
  t << "frame=$((" << s.first << " + k / " << s.tiles << ")); tile=$((k % " << s.tiles << "))\n";
  t << "patterns=(";
  for (int i = 0; i < s.tiles; ++i) t << " " << quoted(s.render_pattern(i));
  t << " )\noutputs=(";
  for (long f = s.first; f <= s.last; ++f) {
    for (int i = 0; i < s.tiles; ++i) t << "\n  " << quoted(s.tile(f, i));
  }
  t << "\n)\nframes=(";
  for (long f = s.first; f <= s.last; ++f) t << "\n  " << quoted(s.frame(f));
  t << "\n)\nout=${outputs[$k]}\n";
  t << "for done in \"$out\" \"${frames[$((k / " << s.tiles << "))]}\"; do\n"
    << "  if [ -e \"$done\" ]; then echo \"$done exists: nothing to do\"; exit 0; fi\ndone\n";
  t << quoted(s.engine) << " render " << quoted(s.scene)
    << " --frames $frame:$frame -o \"${patterns[$tile]}\"";
  if (s.tiles > 1) t << " --tile $tile/" << s.tiles;
  t << " --stats \"${out%.*}.json\" --cache-dir " << quoted(s.cache) << " --quiet\n";
  t << "code=$?\nif [ $code -ne 0 ]; then\n"
    << "  echo \"thicket slurm: frame $frame tile $tile/" << s.tiles << " failed (exit $code); "
    << "re-run it alone: sbatch --array=$k render.sbatch\" >&2\nfi\nexit $code\n";
  return t.str();
}

std::string assemble_script(const Shot& s) {
  std::ostringstream t;
  t << header(s, "assemble", "0-" + std::to_string(s.frame_count() - 1));
  t << "k=${SLURM_ARRAY_TASK_ID:?run as a Slurm array task, or set SLURM_ARRAY_TASK_ID}\n";
  t << "case $k in\n";
  for (long f = s.first; f <= s.last; ++f) {
    t << "  " << f - s.first << ") out=" << quoted(s.frame(f)) << "; set --";
    for (int i = 0; i < s.tiles; ++i) t << " " << quoted(s.tile(f, i));
    t << " ;;\n";
  }
  t << "esac\n";
  t << "if [ -e \"$out\" ]; then echo \"$out exists: done before\"; exit 0; fi\n";
  t << quoted(s.engine) << " assemble -o \"$out\" \"$@\" --quiet\n";
  t << "code=$?\nif [ $code -ne 0 ]; then\n"
    << "  echo \"thicket slurm: assembling frame $((" << s.first << " + k)) failed (exit $code); "
    << "re-run it alone: sbatch --array=$k assemble.sbatch\" >&2\nfi\nexit $code\n";
  return t.str();
}

// The sbatch lines that chain the jobs: each array waits for the job before it to succeed.
std::string submit_lines(const Shot& s) {
  std::string text =
      "prepare=$(sbatch --parsable prepare.sbatch)\n"
      "render=$(sbatch --parsable --dependency=afterok:$prepare render.sbatch)\n";
  if (s.tiles > 1) text += "sbatch --dependency=afterok:$render assemble.sbatch\n";
  return text;
}

Shot shot_of(const SlurmOptions& o) {
  Shot s;
  s.engine = self_path();
  s.scene = fs::absolute(o.scene).lexically_normal().string();
  s.out = fs::absolute(o.out).lexically_normal().string();
  s.logs = fs::path(s.out).parent_path().string();
  std::tie(s.first, s.last) = parse_frames(o.frames);
  s.tiles = o.tiles;
  s.partition = o.partition;
  return s;
}

int run(const SlurmOptions& o) {
  const std::string cache = o.common.apply();
  if (!o.print) {
    throw InputError(
        "thicket slurm: give --print (submitting is not built yet: save the scripts "
        "it prints and run the sbatch lines at its end)");
  }
  if (cache.empty()) {
    throw InputError(
        "thicket slurm: the tasks share a cache folder: give --cache-dir DIR (on a "
        "file system every node sees)");
  }
  Shot s = shot_of(o);
  s.cache = fs::absolute(cache).lexically_normal().string();
  check_image_output(s.frame(s.first), "-o", {s.scene});
  std::cout << "# thicket slurm: " << s.frame_count() << " frames x " << s.tiles << " tiles of "
            << s.scene << "\n# Save each script under its name and submit the chain with the "
            << "lines at the end.\n";
  std::cout << "# ==== prepare.sbatch ====\n" << prepare_script(s);
  std::cout << "# ==== render.sbatch ====\n" << render_script(s);
  if (s.tiles > 1) std::cout << "# ==== assemble.sbatch ====\n" << assemble_script(s);
  std::cout << "# ==== submit ====\n" << submit_lines(s);
  return 0;
}

}  // namespace

Command add_slurm_command(CLI::App& parent) {
  auto o = std::make_shared<SlurmOptions>();
  CLI::App* app = parent.add_subcommand(
      "slurm",
      "Print the Slurm job scripts of a shot: prepare, render each frame and tile, assemble");
  app->add_option("scene", o->scene, "Scene file (JSON)")->required();
  app->add_option("-o,--output", o->out,
                  "Output frames, '#'s for the frame number as render --frames takes them "
                  "(f####.exr); tiles, logs and stats go beside them")
      ->required();
  app->add_option("--frames", o->frames, "Frames A:B along the camera path")->required();
  app->add_option("--tiles", o->tiles, "Tiles per frame (render --tile I/N, then assemble)")
      ->check(integer_at_least(1));
  app->add_option("--partition", o->partition, "Slurm partition of every job")
      ->default_str("the cluster's default");
  app->add_flag("--print", o->print,
                "Print the scripts and the sbatch lines (nothing is submitted)");
  o->common.add_to(app, true);
  return {app, [o] { return run(*o); }};
}

}  // namespace thicket::hybrid::cli
