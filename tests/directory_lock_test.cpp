// The lock of an output directory (tcbench/io/directory_lock.hpp): a second holder is refused with
// the first one's pid, the refusal changes nothing, and the lock dies with its holder, SIGKILL
// included; readers (`tcbench merge` on its inputs) share it and keep writers out.
#include "tcbench/io/directory_lock.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "tcbench/io/file_text.hpp"
#include "tcbench/io/io_error.hpp"
#include "test_support.hpp"

namespace tcbench {
namespace {
namespace fs = std::filesystem;

// The message of the DirectoryInUse that locking `dir` throws, nothing when it succeeds.
std::optional<std::string> refusal(const std::string& dir, LockMode mode = LockMode::kExclusive) {
  try {
    const DirectoryLock lock(dir, mode);
    return std::nullopt;
  } catch (const DirectoryInUse& e) {
    return std::string(e.what());
  }
}

TEST(DirectoryLock, ASecondLockIsRefusedNamingTheHolderAndChangesNothing) {
  const test::TempDir dir("tcbench-lock");
  const std::string d = dir / "";
  const DirectoryLock held(d);
  const std::string lock_file = dir / DirectoryLock::kFileName;
  const auto before = read_file_text(lock_file);
  ASSERT_TRUE(before);
  EXPECT_NE(before->find("pid " + std::to_string(::getpid()) + ", started "), std::string::npos) << *before;

  // flock locks belong to open files, so even this process's second attempt is refused.
  const auto message = refusal(d);
  ASSERT_TRUE(message);
  EXPECT_EQ(message->rfind(
                d + " is in use by another tcbench (pid " + std::to_string(::getpid()) + ", started ", 0),
            0u)
      << *message;
  EXPECT_NE(message->find("`directory_lock_test"), std::string::npos) << *message;
  EXPECT_TRUE(message->ends_with("); wait for it or choose another --out")) << *message;
  EXPECT_EQ(message->find('\n'), std::string::npos);
  EXPECT_EQ(read_file_text(lock_file), before);
}

TEST(DirectoryLock, TheLockFileGoesWithTheLock) {
  const test::TempDir dir("tcbench-lock");
  { const DirectoryLock held(dir / ""); }
  EXPECT_FALSE(fs::exists(dir / DirectoryLock::kFileName));
  EXPECT_TRUE(fs::is_empty(dir / ""));
  EXPECT_FALSE(refusal(dir / ""));  // and it can be taken again
}

TEST(DirectoryLock, ReleasedWhenTheHolderIsKilled) {
  const test::TempDir dir("tcbench-lock");
  int ready[2];
  ASSERT_EQ(::pipe(ready), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {  // the holder: takes the lock, says so, waits to be killed
    const DirectoryLock held(dir / "");
    (void)!::write(ready[1], "L", 1);
    while (true) ::pause();
  }
  ::close(ready[1]);
  char c = 0;
  ASSERT_EQ(::read(ready[0], &c, 1), 1);
  ::close(ready[0]);
  const auto message = refusal(dir / "");
  ASSERT_TRUE(message);
  EXPECT_NE(message->find("(pid " + std::to_string(child) + ", "), std::string::npos) << *message;

  ASSERT_EQ(::kill(child, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);
  // No handler ran, so the file is still there; the lock is not.
  EXPECT_TRUE(fs::exists(dir / DirectoryLock::kFileName));
  EXPECT_FALSE(refusal(dir / ""));
}

TEST(DirectoryLock, ReadersShareItAndKeepWritersOutUntilTheLastHasGone) {
  const test::TempDir dir("tcbench-lock");
  const std::string d = dir / "";
  const std::string lock_file = dir / DirectoryLock::kFileName;
  auto first = std::make_unique<DirectoryLock>(d, LockMode::kShared);
  // The first reader says who it is; a second one leaves that alone.
  const auto holder = read_file_text(lock_file);
  ASSERT_TRUE(holder);
  EXPECT_NE(holder->find("pid " + std::to_string(::getpid()) + ", started "), std::string::npos) << *holder;
  auto second = std::make_unique<DirectoryLock>(d, LockMode::kShared);
  EXPECT_EQ(read_file_text(lock_file), holder);

  const auto refused = refusal(d);
  ASSERT_TRUE(refused);
  EXPECT_NE(refused->find("(pid " + std::to_string(::getpid()) + ", "), std::string::npos) << *refused;
  first.reset();
  EXPECT_TRUE(fs::exists(lock_file)) << "the second reader still holds it";
  EXPECT_TRUE(refusal(d));
  second.reset();
  EXPECT_FALSE(fs::exists(lock_file));
  EXPECT_FALSE(refusal(d));
}

TEST(DirectoryLock, AWriterKeepsReadersOut) {
  const test::TempDir dir("tcbench-lock");
  const std::string d = dir / "";
  {
    const DirectoryLock writer(d);
    const auto refused = refusal(d, LockMode::kShared);
    ASSERT_TRUE(refused);
    EXPECT_EQ(refused->rfind(d + " is in use by another tcbench (pid " + std::to_string(::getpid()), 0), 0u)
        << *refused;
    try {
      const DirectoryLock reader(d, LockMode::kShared);
      FAIL() << "a reader got in";
    } catch (const DirectoryInUse& e) {
      EXPECT_EQ(e.holder().rfind("pid " + std::to_string(::getpid()) + ", started ", 0), 0u) << e.holder();
    }
  }
  EXPECT_FALSE(refusal(d, LockMode::kShared));
}

TEST(DirectoryLock, ADirectoryThatCannotHoldTheFileIsAnIoError) {
  // /proc refuses new files even for root.
  try {
    const DirectoryLock lock("/proc");
    FAIL() << "locked /proc";
  } catch (const IoError& e) {
    EXPECT_EQ(e.path(), std::string("/proc/") + DirectoryLock::kFileName);
    EXPECT_FALSE(e.reason().empty());
  }
}

}  // namespace
}  // namespace tcbench
