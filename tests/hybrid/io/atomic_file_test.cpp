// files::write_file_atomically and files::AtomicFile: an output is whole or absent, an earlier
// file survives every failure, and no temporary outlives the writer, even one killed by SIGTERM.
#include "files/atomic_file.h"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace {

namespace fs = std::filesystem;

std::string folder() {
  const std::string dir = testing::TempDir() + "/atomic_" +
                          ::testing::UnitTest::GetInstance()->current_test_info()->name();
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

size_t entries(const std::string& dir) {
  return static_cast<size_t>(std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

TEST(AtomicFile, WritesWholeFilesAndLeavesNoTemporary) {
  const std::string dir = folder();
  thicket::files::write_file_atomically(dir + "/a.txt", "first");
  thicket::files::write_file_atomically(dir + "/a.txt", "second, longer");
  EXPECT_EQ(read(dir + "/a.txt"), "second, longer");
  EXPECT_EQ(entries(dir), 1u);
  // A name of 250 bytes: the temporary's name does not grow with the target's.
  const std::string long_name = dir + "/" + std::string(250, 'n');
  thicket::files::write_file_atomically(long_name, "x");
  EXPECT_EQ(read(long_name), "x");
}

TEST(AtomicFile, LeftoverTemporariesOfACrashedRunDoNotBlockAWrite) {
  // A run that crashed with this process id (ids are reused, a container's first process is
  // always 1) left temporaries under every name of its process id and a count (one a folder).
  const std::string dir = folder();
  const std::string pid = std::to_string(static_cast<long>(::getpid()));
  for (int n = 0; n < 4096; ++n) {
    const std::string leftover = dir + "/.thk-" + pid + "-" + std::to_string(n) + ".tmp";
    if (n == 0) {
      fs::create_directory(leftover);
    } else {
      std::ofstream{leftover};
    }
  }
  thicket::files::write_file_atomically(dir + "/a.txt", "written");
  EXPECT_EQ(read(dir + "/a.txt"), "written");
  EXPECT_EQ(entries(dir), 4096u + 1u);  // the leftovers and the file, no temporary
}

TEST(AtomicFile, AnAbandonedFileLeavesTheEarlierOne) {
  const std::string dir = folder();
  thicket::files::write_file_atomically(dir + "/a.txt", "good");
  {
    thicket::files::AtomicFile file(dir + "/a.txt");
    file.write("half", 4);
    // destroyed without commit(), as when an exception leaves the writer
  }
  EXPECT_EQ(read(dir + "/a.txt"), "good");
  EXPECT_EQ(entries(dir), 1u);
}

// A full disk, made with a file-size limit (write() then fails with EFBIG, as with ENOSPC; the
// SIGXFSZ that comes with it is ignored, as a shell's `trap '' XFSZ` does).
TEST(AtomicFile, AFullDiskIsAnErrorAndKeepsTheEarlierFile) {
  const std::string dir = folder();
  thicket::files::write_file_atomically(dir + "/a.bin", "earlier");
  const pid_t child = fork();
  if (child == 0) {
    std::signal(SIGXFSZ, SIG_IGN);
    const rlimit limit{4096, 4096};
    setrlimit(RLIMIT_FSIZE, &limit);
    try {
      thicket::files::write_file_atomically(dir + "/a.bin", std::string(100000, 'z'));
    } catch (const std::runtime_error&) {
      _exit(3);  // the error we expect
    }
    _exit(0);
  }
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 3);
  EXPECT_EQ(read(dir + "/a.bin"), "earlier");
  EXPECT_EQ(entries(dir), 1u);
}

TEST(AtomicFile, SigtermRemovesTheTemporaryInFlight) {
  const std::string dir = folder();
  thicket::files::write_file_atomically(dir + "/a.bin", "earlier");
  const pid_t child = fork();
  if (child == 0) {
    thicket::files::AtomicFile file(dir + "/a.bin");
    file.write("partial", 7);
    raise(SIGTERM);  // killed mid-write
    _exit(0);
  }
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));  // it still dies of the signal
  EXPECT_EQ(WTERMSIG(status), SIGTERM);
  EXPECT_EQ(read(dir + "/a.bin"), "earlier");
  EXPECT_EQ(entries(dir), 1u);  // no temporary left
}

}  // namespace
