#pragma once
/// \file io/process.hpp
/// Running a shell command and capturing what it prints: for the environment manifest (git, dpkg,
/// pkg-config) and for rendering plots with gnuplot. Standard input is always /dev/null, so a child
/// can never wait for the terminal.

#include <string>
#include <string_view>

namespace tcbench {

/// `s` quoted for a POSIX shell (single quotes; a single quote inside becomes '\'').
[[nodiscard]] std::string shell_quote(std::string_view s);

/// Which output streams of the child are captured.
enum class CapturedOutput {
  kStdout,           ///< standard output only; standard error is discarded
  kStdoutAndStderr,  ///< both, interleaved as the child writes them
};

struct CommandResult {
  /// The exit status, or -1 when the command could not be started or did not exit normally.
  int exit_status = -1;
  /// What the child printed (at most `max_output` bytes of it).
  std::string output;

  [[nodiscard]] bool succeeded() const { return exit_status == 0; }
};

/// Runs `command` with /bin/sh. Never throws on the child's failure: that is the result's status.
[[nodiscard]] CommandResult run_command(const std::string& command, CapturedOutput captured,
                                        std::size_t max_output = std::string::npos);

}  // namespace tcbench
