#include "files/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cinttypes>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <random>
#include <stdexcept>
#include <system_error>

namespace thicket::files {
namespace {

// The temporaries in flight, for the signal handler: fixed storage it can read without
// allocating, each slot claimed and released under a mutex by the writers, read by the handler
// (unlink is async-signal-safe).
constexpr int kSlots = 64;
constexpr size_t kPathBytes = 4096;
char g_temporaries[kSlots][kPathBytes];
std::atomic<bool> g_in_use[kSlots];
std::mutex g_slots_mutex;
std::once_flag g_handlers_installed;
struct sigaction g_previous_int, g_previous_term;

void remove_temporaries_and_die(int signal) {
  for (int i = 0; i < kSlots; ++i) {
    if (g_in_use[i].load()) ::unlink(g_temporaries[i]);
  }
  // Die of the signal as if thicket had not caught it (the shell sees 130 / 143).
  ::sigaction(SIGINT, &g_previous_int, nullptr);
  ::sigaction(SIGTERM, &g_previous_term, nullptr);
  ::raise(signal);
}

void install_handlers() {
  struct sigaction action {};
  action.sa_handler = remove_temporaries_and_die;
  sigemptyset(&action.sa_mask);
  ::sigaction(SIGINT, &action, &g_previous_int);
  ::sigaction(SIGTERM, &action, &g_previous_term);
  // A program that ignores a signal (nohup) keeps ignoring it.
  if (g_previous_int.sa_handler == SIG_IGN) ::sigaction(SIGINT, &g_previous_int, nullptr);
  if (g_previous_term.sa_handler == SIG_IGN) ::sigaction(SIGTERM, &g_previous_term, nullptr);
}

int claim_slot(const std::string& temporary) {
  std::call_once(g_handlers_installed, install_handlers);
  if (temporary.size() >= kPathBytes) return -1;
  std::lock_guard<std::mutex> lock(g_slots_mutex);
  for (int i = 0; i < kSlots; ++i) {
    if (!g_in_use[i].load()) {
      std::memcpy(g_temporaries[i], temporary.c_str(), temporary.size() + 1);
      g_in_use[i].store(true);
      return i;
    }
  }
  return -1;  // more than 64 at once: still written safely, only not removed on a signal
}

void release_slot(int slot) {
  if (slot < 0) return;
  std::lock_guard<std::mutex> lock(g_slots_mutex);
  g_in_use[slot].store(false);
}

// A fresh temporary name beside `path`: the process id, a counter and a random part, so a
// temporary left by a crashed run (whose process id this one may have been given again) is never
// the name tried, and when one is, the next try takes another (see open_temporary).
std::string temporary_beside(const std::string& path) {
  static std::atomic<unsigned> counter{0};
  static const uint64_t seed = (static_cast<uint64_t>(std::random_device{}()) << 32) ^
                               static_cast<uint64_t>(std::random_device{}());
  // splitmix64 of the seed and the counter: one draw per name, without a shared generator.
  uint64_t z = seed + 0x9e3779b97f4a7c15ull * (counter++ + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  z ^= z >> 31;
  char random[17];
  std::snprintf(random, sizeof random, "%016" PRIx64, z);
  const std::filesystem::path folder = std::filesystem::path(path).parent_path();
  const std::string name =
      ".thk-" + std::to_string(static_cast<long>(::getpid())) + "-" + random + ".tmp";
  return folder.empty() ? name : (folder / name).string();
}

std::string reason(int error) { return std::error_code(error, std::generic_category()).message(); }

}  // namespace

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)) {
  // O_EXCL, so a temporary is never shared; a name that exists already (a leftover, or another
  // writer's) is passed over for a new one. 0644 as open() would make any file (less the umask).
  int error = EEXIST;
  for (int attempt = 0; attempt < 100 && fd_ < 0 && error == EEXIST; ++attempt) {
    temporary_ = temporary_beside(path_);
    slot_ = claim_slot(temporary_);
    fd_ = ::open(temporary_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (fd_ < 0) {
      error = errno;
      release_slot(slot_);
      slot_ = -1;
    }
  }
  if (fd_ < 0) throw std::runtime_error(path_ + ": cannot write (" + reason(error) + ")");
}

AtomicFile::~AtomicFile() {
  if (fd_ >= 0) {
    ::close(fd_);
    ::unlink(temporary_.c_str());
  }
  release_slot(slot_);
}

void AtomicFile::fail(const std::string& problem) {
  ::close(fd_);
  fd_ = -1;
  ::unlink(temporary_.c_str());
  release_slot(slot_);
  slot_ = -1;
  throw std::runtime_error(path_ + ": " + problem + "; the earlier file, if any, is unchanged");
}

void AtomicFile::write(const void* data, size_t size) {
  if (fd_ < 0) throw std::runtime_error(path_ + ": written after it was committed or failed");
  const char* at = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t n = ::write(fd_, at, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) fail("write failed (" + reason(n < 0 ? errno : ENOSPC) + ")");
    at += n;
    size -= static_cast<size_t>(n);
  }
}

void AtomicFile::commit() {
  if (fd_ < 0) throw std::runtime_error(path_ + ": committed twice or after a failure");
  // fsync reports what write() could not (delayed allocation on a full disk, I/O errors).
  if (::fsync(fd_) != 0) fail("cannot be flushed to disk (" + reason(errno) + ")");
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) {
    ::unlink(temporary_.c_str());
    release_slot(slot_);
    slot_ = -1;
    throw std::runtime_error(path_ + ": cannot be closed (" + reason(errno) + ")");
  }
  if (::rename(temporary_.c_str(), path_.c_str()) != 0) {
    const int error = errno;
    ::unlink(temporary_.c_str());
    release_slot(slot_);
    slot_ = -1;
    throw std::runtime_error(path_ + ": cannot rename the finished file into place (" +
                             reason(error) + ")");
  }
  release_slot(slot_);
  slot_ = -1;
}

void write_file_atomically(const std::string& path, std::string_view bytes) {
  AtomicFile file(path);
  file.write(bytes.data(), bytes.size());
  file.commit();
}

}  // namespace thicket::files
