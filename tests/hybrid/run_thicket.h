// Runs the thicket executable as a user would, for the CLI tests.
#pragma once

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

namespace thicket::test {

struct Outcome {
  int code;            // the exit code (-1 if the process did not exit normally)
  std::string output;  // stdout and stderr together
};

// Runs a shell command line, its stderr joined to its stdout.
inline Outcome run_command(const std::string& command) {
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  std::string output;
  std::array<char, 4096> buffer;
  size_t n;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0) output.append(buffer.data(), n);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, output};
}

// The executable with `arguments`, and `environment` ("NAME=value ...") set for it.
inline Outcome run_thicket(const std::string& arguments, const std::string& environment = "") {
  return run_command((environment.empty() ? "" : "env " + environment + " ") +
                     std::string(THICKET_EXECUTABLE) + " " + arguments);
}

// A file's bytes ("" if it cannot be read), for comparing outputs byte for byte.
inline std::string contents(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace thicket::test
