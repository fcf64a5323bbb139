#include "tcbench/io/toml_error.hpp"

#include <fmt/format.h>

#include "one_line.hpp"

namespace tcbench {

std::string SourceLocation::to_string() const { return fmt::format("{}:{}:{}", file, line, column); }

TomlError::TomlError(SourceLocation location, const std::string& message)
    : Error(fmt::format("{}: {}", one_line(location.to_string()), one_line(message))),
      location_(std::move(location)),
      message_(one_line(message)) {}

}  // namespace tcbench
