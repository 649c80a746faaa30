// thicket slurm: a shot as three Slurm batch scripts, each task one thicket command, so that any
// scheduler can run the same split:
//   prepare.sbatch   thicket prepare SCENE --cache-dir CACHE              (once)
//   render.sbatch    thicket render SCENE --frames F:F --tile T/N ...     (task k: frame A + k / N,
//                                                                         tile k % N)
//   assemble.sbatch  thicket assemble -o FRAME TILE...                    (task f: frame A + f)
// --print shows them; --submit saves them beside the outputs and submits the chain with sbatch
// (the render array after the prepare job, each frame's assemble job after that frame's tiles),
// and --wait then waits for it and reports every task that failed.
// Every path is absolute (tasks run wherever Slurm starts them), logs and stats go beside the
// outputs, a task whose output exists exits at once (re-running the chain skips finished work)
// and a failed task names its frame and tile and the command that re-runs it alone, in its log
// and in a report file beside its output (TILE.failed, removed when the task succeeds).
#include "hybrid/cli/slurm_command.h"

#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include "files/atomic_file.h"
#include "hybrid/cli/cli_conventions.h"
#include "hybrid/cli/frame_tiles.h"
#include "hybrid/diagnostics.h"
#include "hybrid/input_error.h"

namespace thicket::hybrid::cli {
namespace {

namespace fs = std::filesystem;

struct SlurmOptions {
  std::string scene, out, frames, partition;
  int tiles = 1;
  bool print = false, submit = false, wait = false;
  CommonFlags common;
};

// A word for bash, single-quoted: any path survives.
std::string quoted(const std::string& word) {
  std::string q = "'";
  for (char c : word) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// A word as a user would type it: as it is when nothing in it is special to bash, else quoted.
std::string shell_word(const std::string& word) {
  const bool plain =
      !word.empty() &&
      word.find_first_not_of(
          "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789/._-+=:,@%#") ==
          std::string::npos;
  return plain ? word : quoted(word);
}

// Text for inside a double-quoted bash string, printed as it is.
std::string in_double_quotes(const std::string& text) {
  std::string q;
  for (char c : text) {
    if (c == '"' || c == '\\' || c == '$' || c == '`') q += '\\';
    q += c;
  }
  return q;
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
  // Where the scripts are saved ("" under --print: the user saves them under their names).
  std::string scripts;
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
  // The script of a job as the tasks' messages name it.
  std::string script(const std::string& job) const {
    if (scripts.empty()) return job + ".sbatch";
    return (fs::path(scripts) / (fs::path(out).stem().string() + "." + job + ".sbatch")).string();
  }
};

// The report a failed render task leaves beside its output.
std::string failure_report(const std::string& output) {
  return fs::path(output).replace_extension(".failed").string();
}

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
         " --frames " + std::to_string(s.first) + ":" + std::to_string(s.last) + " --cache-dir " +
         quoted(s.cache) + "\n";
}

// Task k renders tile k % tiles of frame first + k / tiles. It is done when its tile or its
// frame exists (a re-run of the chain after assembly renders nothing again). Until it succeeds
// it leaves a report beside its output, so a task killed on the way is reported too.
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
  const std::string rerun =
      "re-run it alone: sbatch --array=$k " + in_double_quotes(shell_word(s.script("render")));
  const std::string task = "frame $frame tile $tile/" + std::to_string(s.tiles);
  t << "report=\"${out%.*}.failed\"\n";
  t << "echo \"thicket slurm: " << task << " did not finish (killed?); " << rerun
    << "\" > \"$report\"\n";
  t << quoted(s.engine) << " render " << quoted(s.scene)
    << " --frames $frame:$frame -o \"${patterns[$tile]}\"";
  if (s.tiles > 1) t << " --tile $tile/" << s.tiles;
  t << " --stats \"${out%.*}.json\" --cache-dir " << quoted(s.cache) << " --quiet\n";
  t << "code=$?\nif [ $code -ne 0 ]; then\n"
    << "  echo \"thicket slurm: " << task << " failed (exit $code); " << rerun
    << "\" | tee \"$report\" >&2\nelse\n  rm -f \"$report\"\nfi\nexit $code\n";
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
    << "re-run it alone: sbatch --array=$k " << in_double_quotes(shell_word(s.script("assemble")))
    << "\" >&2\nfi\nexit $code\n";
  return t.str();
}

// The render tasks of frame f (0 = the shot's first), as sbatch --dependency names them.
std::string frame_tasks(const Shot& s, long f, const std::string& render_job) {
  std::string tasks;
  for (int t = 0; t < s.tiles; ++t) {
    tasks += ":" + render_job + "_" + std::to_string(f * s.tiles + t);
  }
  return tasks;
}

// The sbatch lines that chain the jobs: the render array waits for the prepare job to succeed,
// each frame's assemble job for that frame's render tasks.
std::string submit_lines(const Shot& s) {
  std::string text = "prepare=$(sbatch --parsable " + shell_word(s.script("prepare")) +
                     ")\n"
                     "render=$(sbatch --parsable --dependency=afterok:$prepare " +
                     shell_word(s.script("render")) + ")\n";
  if (s.tiles == 1) return text;
  for (long f = 0; f < s.frame_count(); ++f) {
    text += "sbatch --array=" + std::to_string(f) + " --dependency=afterok" +
            frame_tasks(s, f, "${render}") + " " + shell_word(s.script("assemble")) + "\n";
  }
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

// A program on PATH, or "".
std::string on_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  std::istringstream folders(path != nullptr ? path : "");
  std::string folder;
  while (std::getline(folders, folder, ':')) {
    const fs::path candidate = fs::path(folder.empty() ? "." : folder) / program;
    if (::access(candidate.c_str(), X_OK) == 0) return candidate.string();
  }
  return "";
}

struct Ran {
  int code = -1;
  std::string output;  // stdout and stderr
};

Ran run_shell(const std::string& command) {
  Ran r;
  FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return r;
  char buffer[4096];
  size_t n;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) r.output.append(buffer, n);
  const int status = ::pclose(pipe);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

// Submits one job; returns its id. Throws InputError with sbatch's own words when it refuses.
std::string sbatch(const std::string& program, const std::string& arguments,
                   const std::string& script) {
  const Ran r = run_shell(quoted(program) + " --parsable " + arguments + " " + quoted(script));
  // --parsable prints "ID" or "ID;CLUSTER" on the last line (warnings may come before it).
  std::string last;
  std::istringstream lines(r.output);
  for (std::string line; std::getline(lines, line);) {
    if (!line.empty()) last = line;
  }
  const std::string id = last.substr(0, last.find(';'));
  if (r.code != 0 || id.empty() || id.find_first_not_of("0123456789") != std::string::npos) {
    throw InputError("thicket slurm --submit: sbatch refused " + script + " (exit " +
                     std::to_string(r.code) + "): " + r.output);
  }
  return id;
}

std::string write_script(const std::string& path, const std::string& text) {
  try {
    files::write_file_atomically(path, text);
  } catch (const std::runtime_error& e) {
    throw InputError(std::string("thicket slurm --submit: ") + e.what());
  }
  return path;
}

struct Chain {
  std::string prepare, render;
  std::vector<std::string> assemble;  // one per frame (none when frames are not split)
};

Chain submit(const Shot& s, const std::string& program) {
  const std::string partition = s.partition.empty() ? "" : " --partition=" + quoted(s.partition);
  Chain c;
  c.prepare = sbatch(program, partition, write_script(s.script("prepare"), prepare_script(s)));
  c.render = sbatch(program, partition + " --dependency=afterok:" + c.prepare,
                    write_script(s.script("render"), render_script(s)));
  if (s.tiles > 1) {
    const std::string script = write_script(s.script("assemble"), assemble_script(s));
    for (long f = 0; f < s.frame_count(); ++f) {
      c.assemble.push_back(sbatch(program,
                                  partition + " --array=" + std::to_string(f) +
                                      " --dependency=afterok" + frame_tasks(s, f, c.render),
                                  script));
    }
  }
  return c;
}

// Waits until none of the chain's jobs is in the queue, or only jobs whose dependency can never
// be met (a tile of their frame failed), which are cancelled: Slurm would keep them forever.
void wait_for(const Chain& c, const std::string& squeue) {
  std::set<std::string> ours{c.prepare, c.render};
  ours.insert(c.assemble.begin(), c.assemble.end());
  for (;;) {
    // %F: the array's job id for every task; all jobs, then ours picked (squeue -j fails on an
    // id that has left the queue).
    const Ran r = run_shell(quoted(squeue) + " -h -o '%F %i %T %r'");
    if (r.code != 0) throw std::runtime_error("thicket slurm --wait: squeue failed: " + r.output);
    std::vector<std::string> stuck;
    bool waiting = false, only_stuck = true;
    std::istringstream lines(r.output);
    for (std::string job, id, state, reason; lines >> job >> id >> state >> reason;) {
      if (ours.count(job) == 0) continue;
      waiting = true;
      if (state == "PENDING" && reason == "DependencyNeverSatisfied") {
        stuck.push_back(id);
      } else {
        only_stuck = false;
      }
    }
    if (!waiting) return;
    if (only_stuck) {
      std::string ids;
      for (const std::string& id : stuck) ids += " " + id;
      run_shell(quoted(fs::path(squeue).replace_filename("scancel").string()) + ids);
      return;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
  }
}

std::string contents(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// Every frame not made, with the tiles that failed and how to re-run them; the count missing.
int report(const Shot& s) {
  int missing = 0;
  for (long f = s.first; f <= s.last; ++f) {
    if (fs::exists(s.frame(f))) continue;
    ++missing;
    std::cerr << "thicket slurm: frame " << f << " (" << s.frame(f) << ") was not made\n";
    for (int t = 0; t < s.tiles; ++t) {
      const std::string tile = s.tile(f, t);
      if (s.tiles > 1 && fs::exists(tile)) continue;
      const std::string failed = failure_report(tile);
      std::cerr << "  "
                << (fs::exists(failed) ? contents(failed)
                                       : "frame " + std::to_string(f) + " tile " +
                                             std::to_string(t) + "/" + std::to_string(s.tiles) +
                                             ": no output and no report (see its log)\n");
    }
  }
  return missing;
}

int run(const SlurmOptions& o) {
  const std::string cache = o.common.apply();
  if (o.print == o.submit) {
    throw InputError(
        "thicket slurm: give --print (show the scripts) or --submit (submit them with sbatch)");
  }
  if (o.wait && !o.submit)
    throw InputError("thicket slurm: --wait waits for what --submit submits");
  if (cache.empty()) {
    throw InputError(
        "thicket slurm: the tasks share a cache folder: give --cache-dir DIR (on a "
        "file system every node sees)");
  }
  Shot s = shot_of(o);
  s.cache = fs::absolute(cache).lexically_normal().string();
  check_image_output(s.frame(s.first), "-o", {s.scene});
  if (o.print) {
    std::cout << "# thicket slurm: " << s.frame_count() << " frames x " << s.tiles << " tiles of "
              << s.scene << "\n# Save each script under its name and submit the chain with the "
              << "lines at the end.\n";
    std::cout << "# ==== prepare.sbatch ====\n" << prepare_script(s);
    std::cout << "# ==== render.sbatch ====\n" << render_script(s);
    if (s.tiles > 1) std::cout << "# ==== assemble.sbatch ====\n" << assemble_script(s);
    std::cout << "# ==== submit ====\n" << submit_lines(s);
    return 0;
  }
  const std::string program = on_path("sbatch");
  if (program.empty()) {
    throw InputError(
        "thicket slurm --submit: sbatch is not on PATH (install Slurm's client, Debian's "
        "slurm-client, or run the scripts of --print with another scheduler)");
  }
  s.scripts = s.logs;
  const Chain c = submit(s, program);
  std::cout << "prepare " << c.prepare << "\nrender " << c.render << " ("
            << s.frame_count() * s.tiles << " tasks: frame " << s.first << " + k / " << s.tiles
            << ", tile k % " << s.tiles << ")\n";
  for (size_t f = 0; f < c.assemble.size(); ++f) {
    std::cout << "assemble " << c.assemble[f] << " (frame " << s.first + long(f) << ")\n";
  }
  if (!o.wait) return 0;
  const std::string squeue = on_path("squeue");
  if (squeue.empty()) throw InputError("thicket slurm --wait: squeue is not on PATH");
  wait_for(c, squeue);
  const int missing = report(s);
  if (missing == 0) {
    if (verbosity() != Verbosity::quiet) {
      std::cerr << "thicket slurm: " << s.frame_count() << " frames made\n";
    }
    return 0;
  }
  std::cerr << "thicket slurm: " << missing << " of " << s.frame_count()
            << " frames not made; a re-run of the same command renders only what is missing\n";
  return 1;
}

}  // namespace

Command add_slurm_command(CLI::App& parent) {
  auto o = std::make_shared<SlurmOptions>();
  CLI::App* app = parent.add_subcommand(
      "slurm",
      "Slurm job scripts of a shot (prepare, render each frame and tile, assemble), printed or "
      "submitted");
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
  app->add_flag("--submit", o->submit,
                "Save the scripts beside the outputs and submit the chain with sbatch; prints "
                "the job ids");
  app->add_flag("--wait", o->wait,
                "With --submit: wait for the chain, then report every frame not made with the "
                "tiles that failed (exit 1 if any)");
  o->common.add_to(app, true);
  return {app, [o] { return run(*o); }};
}

}  // namespace thicket::hybrid::cli
