#include "io/process.hpp"

#include <sys/wait.h>

#include <array>
#include <cstdio>

namespace tcbench {

std::string shell_quote(std::string_view s) {
  std::string out = "'";
  for (const char c : s) {
    if (c == '\'') {
      out += "'\\''";
    } else {
      out.push_back(c);
    }
  }
  out.push_back('\'');
  return out;
}

CommandResult run_command(const std::string& command, CapturedOutput captured, std::size_t max_output) {
  const std::string redirect =
      captured == CapturedOutput::kStdout ? " </dev/null 2>/dev/null" : " </dev/null 2>&1";
  CommandResult result;
  FILE* pipe = popen((command + redirect).c_str(), "r");
  if (pipe == nullptr) return result;
  std::array<char, 4096> buffer{};
  std::size_t got = 0;
  // Read to the end even past max_output: a child blocked on a full pipe would never exit.
  while ((got = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0) {
    if (result.output.size() < max_output) result.output.append(buffer.data(), got);
  }
  const int status = pclose(pipe);
  if (status != -1 && WIFEXITED(status)) result.exit_status = WEXITSTATUS(status);
  return result;
}

}  // namespace tcbench
