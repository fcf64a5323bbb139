#include "tcbench/io/io_error.hpp"

#include <fmt/format.h>

#include <cstring>
#include <utility>

namespace tcbench {

IoError::IoError(const std::string& path, const std::string& action, int error)
    : IoError(fmt::format("{}: {} ({})", path, action, std::strerror(error)), path, std::strerror(error)) {}

IoError::IoError(const std::string& message, std::string path, std::string reason)
    : Error(message), path_(std::move(path)), reason_(std::move(reason)) {}

IoError IoError::with_note(const std::string& note) const {
  return IoError(std::string(what()) + note, path_, reason_);
}

}  // namespace tcbench
