// A failing disk (docs/robustness.md, "A failing disk"): a write that fails is an IoError naming the
// file and the system's reason; `tcbench run` then exits with status 1 saying how many finished rows
// are safe and how to resume, and --resume completes the run. The failures are real, without root
// tricks: /dev/full, and RLIMIT_FSIZE (prlimit) with SIGXFSZ ignored, under which a write past the
// limit fails with EFBIG ("File too large").
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "sweep/results_file.hpp"
#include "tcbench/io/file_text.hpp"
#include "tcbench/io/io_error.hpp"
#include "tcbench/report/environment.hpp"
#include "test_support.hpp"

namespace tcbench {
namespace {
namespace fs = std::filesystem;
using test::run_command;
using test::tcbench_binary;

TEST(DiskFailure, AFullDeviceIsAnIoErrorWithTheSystemsReason) {
  try {
    write_file_text("/dev/full", std::string(100000, 'x'));
    FAIL() << "wrote to /dev/full";
  } catch (const IoError& e) {
    EXPECT_EQ(std::string(e.what()), "/dev/full: cannot write file (No space left on device)");
    EXPECT_EQ(e.path(), "/dev/full");
    EXPECT_EQ(e.reason(), "No space left on device");
  }
  EXPECT_THROW(write_environment_file("/dev/full", Environment{}), IoError);
}

TEST(DiskFailure, AResultsRowThatCannotBeWrittenThrowsAndKeepsTheRowsBefore) {
  const test::TempDir dir("tcbench-disk");
  const std::string path = dir / "results.csv";
  const std::vector<std::string> header{"a", "b"};
  const std::vector<std::string> row{"1", std::string(50, 'x')};
  // In a child, which may lower its file size limit: the header and two rows fit, the third does not.
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::signal(SIGXFSZ, SIG_IGN);
    const rlimit limit{4 + 2 * 53 + 10, 4 + 2 * 53 + 10};
    if (::setrlimit(RLIMIT_FSIZE, &limit) != 0) ::_exit(10);
    try {
      detail::ResultsFile file(path, header);
      file.append(row);
      file.append(row);
      file.append(row);
      ::_exit(11);
    } catch (const IoError& e) {
      ::_exit(std::string(e.what()) == path + ": cannot write file (File too large)" ? 0 : 12);
    } catch (...) {
      ::_exit(13);
    }
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  const std::string text = read_file_text(path).value_or("");
  const std::string line = "1," + std::string(50, 'x') + "\n";
  EXPECT_EQ(text.substr(0, 4 + 2 * 53), "a,b\n" + line + line);
  EXPECT_EQ(detail::saved_rows(path), 2u);
}

// Twelve short closed loops: a sweep of a second or two.
const char* kSuite = R"([suite]
name = "disk-test"
steps = 60

[[system]]
name = "orbital"
initial_states = [[0.4, -0.4, 0, 0], [0.2, 0.3, 0, 0]]

[[terminal]]
name = "lqr"

[[terminal]]
name = "none"

[horizons]
list = [5, 10, 15]
)";

class CliDiskFailure : public ::testing::Test {
 protected:
  CliDiskFailure() : suite_(dir_.write("suite.toml", kSuite)) {}

  // `tcbench run` with `args`, stderr merged; with a file size limit when `fsize` > 0 (SIGXFSZ
  // ignored, so that the write fails instead of killing the process; the shell's `trap ''` is
  // inherited through exec).
  [[nodiscard]] test::CommandResult run(const std::string& args, std::uintmax_t fsize = 0) const {
    const std::string command = tcbench_binary() + " run " + suite_ + " -q " + args;
    if (fsize == 0) return run_command(command, true);
    return run_command(
        "sh -c \"trap '' XFSZ; exec prlimit --fsize=" + std::to_string(fsize) + " " + command + "\"", true);
  }
  [[nodiscard]] std::string out(const std::string& name) const { return dir_ / name; }

  // Asserts the one line of a run stopped by its disk and returns the rows it says are safe.
  std::size_t expect_disk_failure(const test::CommandResult& r, const std::string& out_dir,
                                  const std::string& failed_file) const {
    EXPECT_EQ(r.exit_code, 1) << r.out;
    const std::regex line(
        "tcbench: " + failed_file +
        R"(: cannot write file \(File too large\); ([0-9]+) finished rows? (is|are) safe in )" + out_dir +
        "/results.csv; resume with: tcbench run " + suite_ + " --out " + out_dir + " --resume\n");
    std::smatch m;
    EXPECT_TRUE(std::regex_match(r.out, m, line)) << r.out;
    return m.empty() ? 0 : std::stoul(m[1]);
  }

  test::TempDir dir_{"tcbench-disk"};
  std::string suite_;
};

TEST_F(CliDiskFailure, ResultsThatCannotBeWrittenStopTheRunAndResumeCompletesIt) {
  ASSERT_EQ(run("--jobs 1 --out " + out("full")).exit_code, 0);
  const auto full = test::results_without_timings(out("full"));
  ASSERT_EQ(full.size(), 12u);
  // Room for the header and about three rows of results.csv; trajectories off, so that results.csv is
  // the file that fails.
  const std::string text = read_file_text(out("full") + "/results.csv").value_or("");
  std::size_t three_rows = 0;
  for (int lines = 0; lines < 4; ++lines) three_rows = text.find('\n', three_rows) + 1;
  const auto r = run("--jobs 1 --no-trajectories --out " + out("cut"), three_rows + 40);
  const std::size_t safe = expect_disk_failure(r, out("cut"), out("cut") + "/results.csv");
  EXPECT_GE(safe, 2u);
  EXPECT_LE(safe, 4u);
  EXPECT_EQ(detail::saved_rows(out("cut") + "/results.csv"), safe);
  EXPECT_FALSE(fs::exists(out("cut") + "/.tcbench.lock"));  // released on the way out

  const auto resumed = run("--resume --out " + out("cut"));
  EXPECT_EQ(resumed.exit_code, 0) << resumed.out;
  EXPECT_EQ(test::results_without_timings(out("cut")), full);
}

TEST_F(CliDiskFailure, AReportThatCannotBeWrittenKeepsEveryRow) {
  ASSERT_EQ(run("--out " + out("full")).exit_code, 0);
  const auto full = test::results_without_timings(out("full"));
  // Every row and side file fits, the report (about three times results.csv) does not.
  const auto limit = fs::file_size(out("full") + "/results.csv") + 1000;
  ASSERT_GT(fs::file_size(out("full") + "/report.md"), limit);
  const auto r = run("--no-trajectories --out " + out("cut"), limit);
  EXPECT_EQ(expect_disk_failure(r, out("cut"), out("cut") + "/report.md.tmp"), 12u);
  EXPECT_FALSE(fs::exists(out("cut") + "/report.md.tmp"));
  EXPECT_EQ(test::results_without_timings(out("cut")), full);

  const auto resumed = run("--resume --out " + out("cut"));
  EXPECT_EQ(resumed.exit_code, 0) << resumed.out;
  EXPECT_TRUE(fs::exists(out("cut") + "/report.md"));
  EXPECT_EQ(test::results_without_timings(out("cut")), full);
}

}  // namespace
}  // namespace tcbench
