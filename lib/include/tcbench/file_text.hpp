#pragma once
/// \file file_text.hpp
/// Reading a whole file into memory, for the parsers (suites, settings, JSON, notes) that work on text.

#include <filesystem>
#include <optional>
#include <string>

namespace tcbench {

/// The whole content of the file at `path`, byte for byte, or nothing when it cannot be opened or
/// the read fails. Callers turn nothing into their own message (they know what the file was for).
[[nodiscard]] std::optional<std::string> read_file_text(const std::filesystem::path& path);

}  // namespace tcbench
