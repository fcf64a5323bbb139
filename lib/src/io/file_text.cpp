#include "tcbench/io/file_text.hpp"

#include <cerrno>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "tcbench/io/io_error.hpp"

namespace tcbench {

std::optional<std::string> read_file_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) return std::nullopt;
  return text.str();
}

void write_file_text(const std::filesystem::path& path, std::string_view text) {
  // stdio rather than a stream: fclose reports the error of the final flush (a full disk shows
  // there), and errno says why.
  std::FILE* file = std::fopen(path.c_str(), "wb");
  const auto fail = [&](int error) { throw IoError(path.string(), "cannot write file", error); };
  if (file == nullptr) fail(errno);
  const bool written = std::fwrite(text.data(), 1, text.size(), file) == text.size();
  const int write_error = errno;
  if (std::fclose(file) != 0) fail(errno);
  if (!written) fail(write_error);
}

void replace_file_text(const std::filesystem::path& path, std::string_view text) {
  std::filesystem::path temp = path;
  temp += ".tmp";
  std::error_code ec;
  try {
    write_file_text(temp, text);
  } catch (const IoError&) {
    std::filesystem::remove(temp, ec);  // PATH itself is untouched; leave no stray copy beside it
    throw;
  }
  std::filesystem::rename(temp, path, ec);
  if (ec) throw IoError(path.string(), "cannot replace file", ec.value());
}

}  // namespace tcbench
