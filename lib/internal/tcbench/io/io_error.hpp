#pragma once
/// \file io/io_error.hpp
/// A file that could not be written or synced (disk full, I/O error, read-only file system): the
/// machine's fault, not the input's. The CLI exits with status 1 for it (2 is for input errors), and
/// `tcbench run` adds how many finished rows are safe on disk and how to resume.

#include <string>

#include "tcbench/error.hpp"

namespace tcbench {

class IoError : public Error {
 public:
  /// "PATH: ACTION (REASON)", REASON being strerror(error), e.g. "No space left on device".
  IoError(const std::string& path, const std::string& action, int error);

  [[nodiscard]] const std::string& path() const { return path_; }
  /// The system's words for the failure (strerror).
  [[nodiscard]] const std::string& reason() const { return reason_; }

  /// The same failure with `note` appended to the message (e.g. what is safe on disk).
  [[nodiscard]] IoError with_note(const std::string& note) const;

 private:
  IoError(const std::string& message, std::string path, std::string reason);

  std::string path_;
  std::string reason_;
};

}  // namespace tcbench
