// `thicket`, the command users run: a small launcher in front of thicket-engine, the program
// that does the work. The engine links OpenImageIO, Embree, OpenMesh and TBB, about 260 shared
// libraries whose loading and static initialisation cost 0.3-0.4 s before main() (measured with
// perf: mostly the dynamic loader's symbol lookups); the launcher links none of them, so
// `thicket --help` and `thicket --version` answer at once, and it sets the process up for the
// subcommands that need it before the one exec into the engine (the engine used to execute
// itself a second time for that, 0.4 s more on every run); `simplify` goes to thicket-simplify
// instead, the engine's mesh path without OpenImageIO, and the render of a part of a frame (a
// task of a split frame) to thicket-render, the engine's render path without OpenImageIO.
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>

#include "hybrid/launcher/own_folder.h"
#include "thicket_help.inc"   // kTopLevelHelp: the engine's own `--help`, captured at build time
#include "thicket_version.h"  // THICKET_VERSION, THICKET_COMMIT

namespace {

bool asks_for_help(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "-h") == 0 || std::strcmp(argv[i], "--help") == 0) return true;
  }
  return false;
}

// `thicket render --tile I/N` or `--region ...` (either spelling, `--tile=I/N` too): one task of
// a split frame.
bool renders_a_part(int argc, char** argv) {
  for (int i = 2; i < argc; ++i) {
    for (const char* flag : {"--tile", "--region"}) {
      const size_t n = std::strlen(flag);
      if (std::strncmp(argv[i], flag, n) == 0 && (argv[i][n] == '\0' || argv[i][n] == '=')) {
        return true;
      }
    }
  }
  return false;
}

// A large frame allocates gigabytes of fresh geometry (simplified elements, Embree's buffers);
// in 4 KiB pages the kernel's page faults cost more than the work itself: measured on the
// 100-million-leaf landscape (BENCHMARKS.md), the simplify step took 181 s in 4 KiB pages and
// 21 s with transparent huge pages. glibc (2.35 and later) backs its large allocations with
// transparent huge pages when the tunable glibc.malloc.hugetlb=1 is set, and reads tunables only
// at start-up, so the launcher sets it for the subcommands that build frames, where the kernel
// offers huge pages on request and the user has not chosen tunables. THICKET_HUGE_PAGES=0 (or any
// GLIBC_TUNABLES of the user's) leaves the environment as it is.
void use_huge_pages_for(const char* subcommand) {
  static const char* const kFrameBuilders[] = {"render", "simplify", "bench", "demo"};
  bool builds_frames = false;
  for (const char* name : kFrameBuilders) builds_frames |= std::strcmp(subcommand, name) == 0;
  if (!builds_frames || std::getenv("GLIBC_TUNABLES") != nullptr) return;
  const char* choice = std::getenv("THICKET_HUGE_PAGES");
  if (choice != nullptr && std::strcmp(choice, "0") == 0) return;
  std::string mode;
  std::getline(std::ifstream("/sys/kernel/mm/transparent_hugepage/enabled"), mode);
  if (mode.find("[madvise]") == std::string::npos && mode.find("[always]") == std::string::npos) {
    return;
  }
  ::setenv("GLIBC_TUNABLES", "glibc.malloc.hugetlb=1", 1);
}

// `program` (thicket-engine, thicket-simplify, thicket-render) beside the launcher (the build tree), or where
// `cmake --install` puts it.
std::string program_path(const std::string& program) {
  const std::string folder = thicket::hybrid::own_folder();
  const std::string beside = folder + "/" + program;
  if (::access(beside.c_str(), X_OK) == 0) return beside;
  return folder + "/../" THICKET_LIBEXEC_DIR "/thicket/" + program;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 2 && (std::strcmp(argv[1], "--version") == 0 || std::strcmp(argv[1], "-V") == 0)) {
    std::printf("thicket %s%s%s\n", THICKET_VERSION, *THICKET_COMMIT ? " " : "", THICKET_COMMIT);
    return 0;
  }
  if (argc == 2 && (std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0)) {
    std::fputs(kTopLevelHelp, stdout);
    return 0;
  }
  const bool runs = argc >= 2 && argv[1][0] != '-' && !asks_for_help(argc, argv);
  if (runs) use_huge_pages_for(argv[1]);
  // `simplify` runs in thicket-simplify and the render of a part of a frame in thicket-render,
  // which link none of OpenImageIO's libraries (0.3-0.4 s of the engine's start-up) and hand the
  // engine whatever they do not do themselves (hybrid/lean/main.cpp, render_main.cpp).
  const char* program = "thicket-engine";
  if (runs && std::strcmp(argv[1], "simplify") == 0) program = "thicket-simplify";
  if (runs && std::strcmp(argv[1], "render") == 0 && renders_a_part(argc, argv)) {
    program = "thicket-render";
  }
  const std::string engine = program_path(program);
  argv[0] = const_cast<char*>("thicket");  // the engine names itself as users call it
  ::execv(engine.c_str(), argv);
  std::fprintf(stderr, "thicket: cannot run %s: %s\n", engine.c_str(), std::strerror(errno));
  return 1;
}
