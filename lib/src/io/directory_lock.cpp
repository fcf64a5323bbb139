#include "tcbench/io/directory_lock.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <ctime>
#include <filesystem>

#include "one_line.hpp"
#include "tcbench/io/file_text.hpp"
#include "tcbench/io/io_error.hpp"

namespace tcbench {
namespace {

// The holder's description as it wrote it (empty when it has not written it yet).
std::string read_holder(int fd) {
  char text[512];
  const ssize_t n = ::pread(fd, text, sizeof text, 0);
  if (n <= 0) return {};
  std::string holder(text, static_cast<std::size_t>(n));
  while (!holder.empty() && holder.back() == '\n') holder.pop_back();
  return one_line(holder);  // another process wrote it: keep the refusal on one line
}

// "tcbench run suites/paper.toml": the program's name without its directory, then its arguments.
std::string command_line() {
  const std::string raw = read_file_text("/proc/self/cmdline").value_or(std::string());
  std::string out;
  std::size_t start = 0;
  while (start < raw.size()) {
    std::size_t end = raw.find('\0', start);
    if (end == std::string::npos) end = raw.size();
    std::string word = raw.substr(start, end - start);
    if (start == 0) word = std::filesystem::path(word).filename().string();
    out += (out.empty() ? "" : " ") + word;
    start = end + 1;
  }
  return out;
}

std::string local_time_now() {
  const std::time_t now = std::time(nullptr);
  std::tm local{};
  char text[32] = "";
  if (::localtime_r(&now, &local) != nullptr) std::strftime(text, sizeof text, "%Y-%m-%d %H:%M:%S", &local);
  return text;
}

// Whether `path` still names the file open as `fd`: a holder removes the lock file before it
// releases the lock, so a waiter that opened the file earlier may have locked a file nobody sees.
bool names_open_file(const std::string& path, int fd) {
  struct stat open_file {};
  struct stat named {};
  return ::fstat(fd, &open_file) == 0 && ::stat(path.c_str(), &named) == 0 &&
         open_file.st_dev == named.st_dev && open_file.st_ino == named.st_ino;
}

// What open_lock_file returns for a reader of a directory it may not write that has no lock file.
constexpr int kNoLockFile = -2;

// The lock file, opened to be locked (created when missing); -1 with errno set when it cannot be. A
// reader that may not create it (a read-only directory, e.g. shards copied from elsewhere) opens an
// existing one read-only, which flock accepts as well.
int open_lock_file(const std::string& path, LockMode mode) {
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd >= 0 || mode == LockMode::kExclusive || (errno != EACCES && errno != EROFS)) return fd;
  const int read_only = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  return read_only < 0 && errno == ENOENT ? kNoLockFile : read_only;
}

bool is_empty(int fd) {
  struct stat st {};
  return ::fstat(fd, &st) == 0 && st.st_size == 0;
}

}  // namespace

DirectoryInUse::DirectoryInUse(const std::string& dir, const std::string& holder)
    : Error(fmt::format("{} is in use by another tcbench{}; wait for it or choose another --out", dir,
                        holder.empty() ? "" : " (" + holder + ")")),
      holder_(holder) {}

DirectoryLock::DirectoryLock(const std::string& dir, LockMode mode)
    : path_((std::filesystem::path(dir) / kFileName).string()), mode_(mode) {
  // Retried only when the file was removed between open and flock (see names_open_file); each retry
  // means another process finished in between, so a handful suffices.
  for (int attempt = 0; fd_ < 0; ++attempt) {
    const int fd = open_lock_file(path_, mode);
    if (fd == kNoLockFile) return;  // nothing to lock, and no tcbench can write here either
    if (fd < 0) throw IoError(path_, "cannot create the lock file", errno);
    if (::flock(fd, (mode == LockMode::kShared ? LOCK_SH : LOCK_EX) | LOCK_NB) != 0) {
      const int error = errno;
      const std::string holder = error == EWOULDBLOCK ? read_holder(fd) : std::string();
      ::close(fd);
      if (error == EWOULDBLOCK) throw DirectoryInUse(dir, holder);
      throw IoError(path_, "cannot lock the file", error);
    }
    if (names_open_file(path_, fd)) {
      fd_ = fd;
    } else {
      ::close(fd);
      if (attempt == 100) throw IoError(path_, "cannot lock the file", EAGAIN);
    }
  }
  // For the refusal message only: a failure here (a full disk, a read-only file) leaves the lock
  // intact, so it is not an error. A reader writes only into an empty file: other readers may hold it.
  if (mode == LockMode::kShared && !is_empty(fd_)) return;
  const std::string holder =
      fmt::format("pid {}, started {}, `{}`\n", ::getpid(), local_time_now(), one_line(command_line()));
  if (::ftruncate(fd_, 0) == 0) (void)!::pwrite(fd_, holder.data(), holder.size(), 0);
}

DirectoryLock::~DirectoryLock() {
  if (fd_ < 0) return;
  // Removed before the lock is released, and only while it is still ours (the directory may have
  // been removed and created again by another process since); by a reader only when no other reader
  // holds it, i.e. when its lock converts to an exclusive one.
  const bool alone = mode_ == LockMode::kExclusive || ::flock(fd_, LOCK_EX | LOCK_NB) == 0;
  if (alone && names_open_file(path_, fd_)) ::unlink(path_.c_str());
  ::close(fd_);
}

}  // namespace tcbench
