#pragma once
/// \file io/directory_lock.hpp
/// One tcbench process per output directory: `tcbench run` (also with --resume) and `tcbench merge`
/// hold DIR/.tcbench.lock while they read and write DIR, so that two of them never interleave rows or
/// truncate each other's files.
///
/// The lock is flock(2) on the lock file: the kernel releases it when the holder exits in any way,
/// a crash or SIGKILL included, so a stale lock file never blocks anyone. The file is opened
/// O_CLOEXEC, so programs the holder starts (gnuplot, worker processes) do not keep it. It holds the
/// holder's pid, start time and command line, for the refusal message only; the holder removes it
/// when it is done (a killed holder leaves it behind, harmless: nothing reads it but the lock).

#include <string>

#include "tcbench/error.hpp"

namespace tcbench {

/// DIR is locked by another process: "DIR is in use by another tcbench (pid P, started T, `CMD`);
/// wait for it or choose another --out".
class DirectoryInUse : public Error {
 public:
  DirectoryInUse(const std::string& dir, const std::string& holder);
};

class DirectoryLock {
 public:
  /// The name of the lock file in a locked directory (a dot file: no listing of outputs shows it).
  static constexpr const char* kFileName = ".tcbench.lock";

  /// Locks the existing directory `dir` without waiting. Throws DirectoryInUse when another process
  /// holds it (creating, changing or removing nothing in `dir`), IoError when the lock file cannot be
  /// created or locked (e.g. a read-only directory).
  explicit DirectoryLock(const std::string& dir);
  /// Removes the lock file and releases the lock.
  ~DirectoryLock();
  DirectoryLock(const DirectoryLock&) = delete;
  DirectoryLock& operator=(const DirectoryLock&) = delete;

 private:
  std::string path_;
  int fd_ = -1;
};

}  // namespace tcbench
