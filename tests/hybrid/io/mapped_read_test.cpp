// files::guarded_mapped_read: a read of a mapped file that shrank under it returns false instead
// of dying of SIGBUS; a SIGBUS outside every guard still kills the process as it would have.
#include "files/mapped_read.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/mman.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace {

namespace fs = std::filesystem;
namespace files = thicket::files;

// What an unguarded SIGBUS ends the process with: the signal itself, or under AddressSanitizer,
// whose handler was installed before thicket's and so is the one chained to, its report and an
// abort (scripts/test-sanitizers sets abort_on_error=1).
#if defined(__SANITIZE_ADDRESS__)
#define THICKET_UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define THICKET_UNDER_ASAN 1
#endif
#endif
#ifdef THICKET_UNDER_ASAN
constexpr int kUnguardedFaultSignal = SIGABRT;
#else
constexpr int kUnguardedFaultSignal = SIGBUS;
#endif

// A file of four pages, mapped, then cut to one page: pages 1 to 3 are no longer backed.
class MappedReadTest : public ::testing::Test {
 protected:
  void SetUp() override {
    page_ = static_cast<size_t>(::sysconf(_SC_PAGESIZE));
    path_ = testing::TempDir() + "/mapped_read_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name();
    const int fd = ::open(path_.c_str(), O_RDWR | O_CREAT | O_TRUNC, 0600);
    ASSERT_GE(fd, 0);
    ASSERT_EQ(::ftruncate(fd, static_cast<off_t>(4 * page_)), 0);
    void* map = ::mmap(nullptr, 4 * page_, PROT_READ, MAP_PRIVATE, fd, 0);
    ::close(fd);
    ASSERT_NE(map, MAP_FAILED);
    data_ = static_cast<const volatile char*>(map);
    fs::resize_file(path_, page_);
  }
  void TearDown() override {
    ::munmap(const_cast<char*>(data_), 4 * page_);
    fs::remove(path_);
  }
  size_t page_ = 0;
  std::string path_;
  const volatile char* data_ = nullptr;
};

TEST_F(MappedReadTest, AReadPastTheNewEndReturnsFalseAndStopsThere) {
  bool after = false;
  int backed = -1;
  EXPECT_FALSE(files::guarded_mapped_read(const_cast<const char*>(data_), 4 * page_, [&] {
    backed = data_[0];  // still backed: zeros
    (void)data_[2 * page_];
    after = true;
  }));
  EXPECT_EQ(backed, 0);
  EXPECT_FALSE(after);
  // The guard is gone and SIGBUS unblocked again: a second fault is caught by a second guard.
  EXPECT_FALSE(files::guarded_mapped_read(const_cast<const char*>(data_), 4 * page_,
                                          [&] { (void)data_[3 * page_]; }));
  // A read within the backed page runs to its end.
  EXPECT_TRUE(files::guarded_mapped_read(const_cast<const char*>(data_), 4 * page_,
                                         [&] { (void)data_[page_ - 1]; }));
}

TEST_F(MappedReadTest, TheInnermostGuardHoldingTheAddressTakesTheFault) {
  bool inner_returned = false, inner_result = true;
  EXPECT_FALSE(files::guarded_mapped_read(const_cast<const char*>(data_), 4 * page_, [&] {
    // The inner guard declares page 1 only: a fault on it is the inner's.
    inner_result = files::guarded_mapped_read(const_cast<const char*>(data_) + page_, page_,
                                              [&] { (void)data_[page_]; });
    inner_returned = true;
    // A fault on page 2 in a guard of page 1 is the outer's.
    files::guarded_mapped_read(const_cast<const char*>(data_) + page_, page_,
                               [&] { (void)data_[2 * page_]; });
    ADD_FAILURE() << "the outer guard did not take the fault";
  }));
  EXPECT_TRUE(inner_returned);
  EXPECT_FALSE(inner_result);
}

TEST_F(MappedReadTest, ExceptionsPassThroughAndUnguardedFaultsStillKill) {
  EXPECT_THROW(files::guarded_mapped_read(const_cast<const char*>(data_), 4 * page_,
                                          [] { throw std::runtime_error("from the read"); }),
               std::runtime_error);
  // The guard the exception left is gone: a fault after it, outside every guard, dies of
  // SIGBUS as it would without thicket's handler (installed by the reads above), or of what
  // the handler before it does (kUnguardedFaultSignal).
  EXPECT_EXIT((void)data_[2 * page_], testing::KilledBySignal(kUnguardedFaultSignal), "");
  // So does a fault outside the declared range, inside a guard.
  EXPECT_EXIT(files::guarded_mapped_read(const_cast<const char*>(data_), page_,
                                         [&] { (void)data_[2 * page_]; }),
              testing::KilledBySignal(kUnguardedFaultSignal), "");
  // And a SIGBUS sent by another process.
  EXPECT_EXIT(files::guarded_mapped_read(const_cast<const char*>(data_), 4 * page_,
                                         [] { ::kill(::getpid(), SIGBUS); }),
              testing::KilledBySignal(kUnguardedFaultSignal), "");
}

}  // namespace
