#pragma once
/// \file io/toml_error.hpp
/// A mistake in a TOML input file (a suite, a compare.toml), with its position.

#include <string>

#include "tcbench/error.hpp"

namespace tcbench {

/// A position in a TOML file: 1-based line and column (in characters of the line, as toml++ counts).
struct SourceLocation {
  std::string file;
  int line = 1;
  int column = 1;

  /// "FILE:LINE:COL".
  [[nodiscard]] std::string to_string() const;
};

/// what() is exactly "FILE:LINE:COL: message", one line: text quoted from the file (toml++'s "saw
/// '...'", key names, strings) may hold line breaks, which are escaped.
class TomlError : public Error {
 public:
  TomlError(SourceLocation location, const std::string& message);

  [[nodiscard]] const SourceLocation& location() const { return location_; }
  /// The message without the position prefix.
  [[nodiscard]] const std::string& message() const { return message_; }

 private:
  SourceLocation location_;
  std::string message_;
};

}  // namespace tcbench
