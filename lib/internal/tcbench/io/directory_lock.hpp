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
///
/// `tcbench merge` reads its input directories under a shared lock (LockMode::kShared): any number of
/// readers at once, but no writer while they read, and no reader while a `run` writes.

#include <string>

#include "tcbench/error.hpp"

namespace tcbench {

/// DIR is locked by another process: "DIR is in use by another tcbench (pid P, started T, `CMD`);
/// wait for it or choose another --out".
class DirectoryInUse : public Error {
 public:
  DirectoryInUse(const std::string& dir, const std::string& holder);

  /// "pid P, started T, `CMD`" as the holder wrote it (empty when it had not yet).
  [[nodiscard]] const std::string& holder() const { return holder_; }

 private:
  std::string holder_;
};

enum class LockMode {
  kExclusive,  ///< to write the directory: nobody else holds it
  kShared,     ///< to read it: only other readers hold it
};

class DirectoryLock {
 public:
  /// The name of the lock file in a locked directory (a dot file: no listing of outputs shows it).
  static constexpr const char* kFileName = ".tcbench.lock";

  /// Locks the existing directory `dir` without waiting. Throws DirectoryInUse when another process
  /// holds it (creating, changing or removing nothing in `dir`), IoError when the lock file cannot be
  /// created or locked (e.g. a read-only directory). A shared lock on a directory where the lock file
  /// can be neither created nor opened (read-only, no lock file) holds nothing: no tcbench can write
  /// there either.
  explicit DirectoryLock(const std::string& dir, LockMode mode = LockMode::kExclusive);
  /// Removes the lock file (a shared holder only when no other holds it) and releases the lock.
  ~DirectoryLock();
  DirectoryLock(const DirectoryLock&) = delete;
  DirectoryLock& operator=(const DirectoryLock&) = delete;

 private:
  std::string path_;
  LockMode mode_;
  int fd_ = -1;
};

}  // namespace tcbench
