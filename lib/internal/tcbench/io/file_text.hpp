#pragma once
/// \file io/file_text.hpp
/// Whole files as text: reading for the parsers (suites, settings, JSON, notes), writing for the
/// output files of a sweep and its report.

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace tcbench {

/// The whole content of the file at `path`, byte for byte, or nothing when it cannot be opened or
/// the read fails. Callers turn nothing into their own message (they know what the file was for).
[[nodiscard]] std::optional<std::string> read_file_text(const std::filesystem::path& path);

/// Writes `text` to `path`, replacing what was there, and checks that every byte reached the file.
/// Throws tcbench::IoError "PATH: cannot write file (REASON)" with the system's reason (e.g. "No space
/// left on device").
void write_file_text(const std::filesystem::path& path, std::string_view text);

/// The same, but readers never see a half-written file: the text goes to PATH.tmp, which then
/// replaces PATH in one rename.
void replace_file_text(const std::filesystem::path& path, std::string_view text);

}  // namespace tcbench
