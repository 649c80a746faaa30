// thicket::files: the one way thicket writes a file (images, meshes, hair models, stats, heat
// maps, element files, caches). Each output is written to a temporary file in the target's
// folder, every write() is checked (a full disk is an error, never a short file), the data is
// fsync()ed, and only then is the temporary renamed over the target: a failed, interrupted or
// killed run never leaves a partial output and never replaces an earlier good one. Temporary
// names are short, hidden and drawn at random (".thk-PID-RANDOM.tmp"; one that exists already is
// passed over, so a temporary left by a crash never blocks a write), so a target name of any
// length that the file system allows can be written, and two processes writing one target never
// share a temporary.
// SIGINT and SIGTERM remove the temporaries in flight before the process dies of the signal.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace thicket::files {

// Writes `bytes` to `path` as described above. Throws std::runtime_error naming the path and
// the problem (the folder cannot take the file, the disk is full, the rename failed).
void write_file_atomically(const std::string& path, std::string_view bytes);

// The same for a file written in pieces (an element file of gigabytes): write() what comes,
// then commit(). Destroyed without commit() (an exception on the way), the temporary is removed
// and the target is untouched.
class AtomicFile {
 public:
  explicit AtomicFile(std::string path);  // creates the temporary; throws std::runtime_error
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  void write(const void* data, size_t size);  // throws std::runtime_error (e.g. disk full)
  void commit();                              // fsync, close, rename; throws std::runtime_error
  const std::string& path() const { return path_; }

 private:
  [[noreturn]] void fail(const std::string& problem);
  std::string path_, temporary_;
  int fd_ = -1;
  int slot_ = -1;  // this temporary's entry in the signal handler's list
};

}  // namespace thicket::files
