#pragma once
// Helpers shared by the tests.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "io/process.hpp"
#include "tcbench/io/csv.hpp"

namespace tcbench::test {

struct CommandResult {
  int exit_code = -1;
  std::string out;  // standard output only; stderr is merged when `merge_stderr`
};

/// Runs a shell command (standard input /dev/null) and captures its output and exit status.
inline CommandResult run_command(const std::string& command, bool merge_stderr = false) {
  const auto r = tcbench::run_command(
      command, merge_stderr ? CapturedOutput::kStdoutAndStderr : CapturedOutput::kStdout);
  return {r.exit_status, r.output};
}

inline std::string tcbench_binary() { return TCBENCH_BINARY; }
/// The program of examples/ (tcbench with the user's pendulum and scaled-lqr), built in-tree.
inline std::string example_binary() { return TCBENCH_EXAMPLE_BINARY; }

/// DIR/results.csv without its timing columns (names ending in _s), rows sorted by their text: what
/// must agree between two runs of one suite.
inline std::vector<std::vector<std::string>> results_without_timings(const std::string& dir) {
  const CsvTable t = read_csv_file(dir + "/results.csv");
  std::vector<std::size_t> keep;
  for (std::size_t c = 0; c < t.header.size(); ++c) {
    if (!t.header[c].ends_with("_s")) keep.push_back(c);
  }
  std::vector<std::vector<std::string>> rows;
  for (const auto& row : t.rows) {
    std::vector<std::string> r;
    for (auto c : keep) r.push_back(row[c]);
    rows.push_back(r);
  }
  std::sort(rows.begin(), rows.end());
  return rows;
}

/// A fresh directory for the running test under the system's temporary directory, removed with it.
class TempDir {
 public:
  explicit TempDir(const std::string& prefix)
      : root_(std::filesystem::temp_directory_path() /
              (prefix + "-" + std::to_string(::getpid()) + "-" +
               ::testing::UnitTest::GetInstance()->current_test_info()->name())) {
    std::filesystem::remove_all(root_);
    std::filesystem::create_directories(root_);
  }
  ~TempDir() { std::filesystem::remove_all(root_); }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  /// The path of `name` inside the directory.
  [[nodiscard]] std::string operator/(const std::string& name) const { return (root_ / name).string(); }
  /// Writes `text` to `name` inside the directory and returns its path.
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(root_ / name) << text;
    return *this / name;
  }

 private:
  std::filesystem::path root_;
};

/// A gtest parameter name for a registry name such as "lqr-tail": '-' becomes '_'.
inline std::string test_name(std::string name) {
  std::replace(name.begin(), name.end(), '-', '_');
  return name;
}

}  // namespace tcbench::test
