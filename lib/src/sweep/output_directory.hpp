#pragma once
// The output directory of a sweep or a merge while it is written: created when missing and locked
// (tcbench/io/directory_lock.hpp) before anything in it is read or changed; a directory created here
// is removed again when the command fails before it has written anything worth keeping.

#include <filesystem>
#include <memory>

#include "tcbench/io/directory_lock.hpp"

namespace tcbench::detail {

class OutputDirectory {
 public:
  /// Throws tcbench::Error when `dir` cannot be created, DirectoryInUse when another process holds
  /// it (nothing in it touched), IoError when it cannot be locked.
  explicit OutputDirectory(std::filesystem::path dir);
  /// Removes the directory if it was created here and keep() was not called.
  ~OutputDirectory();
  OutputDirectory(const OutputDirectory&) = delete;
  OutputDirectory& operator=(const OutputDirectory&) = delete;

  /// From now on the directory stays, whatever happens.
  void keep() { created_ = false; }
  /// The lock, for a caller that goes on writing the directory (the report) after this is gone.
  [[nodiscard]] std::shared_ptr<const DirectoryLock> lock() const { return lock_; }

 private:
  std::filesystem::path dir_;
  bool created_ = false;
  std::shared_ptr<const DirectoryLock> lock_;
};

}  // namespace tcbench::detail
