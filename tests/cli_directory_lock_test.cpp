// One tcbench per output directory, through the binary: while a run writes DIR, a second `run`,
// `run --resume` or `merge --out DIR` is refused with one line naming the running one, and the
// running one finishes with every row once.
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>

#include "test_support.hpp"

namespace tcbench {
namespace {
namespace fs = std::filesystem;
using test::run_command;
using test::tcbench_binary;

const char* kSuite = R"([suite]
name = "lock-test"
steps = 150

[[system]]
name = "orbital"
initial_states = [[0.4, -0.4, 0, 0], [0.2, 0.3, 0, 0]]

[[terminal]]
name = "lqr"

[horizons]
list = [5, 10]
)";

TEST(CliDirectoryLock, ASecondCommandOnADirectoryInUseIsRefusedNamingTheFirst) {
  const test::TempDir dir("tcbench-cli-lock");
  const std::string suite = dir.write("suite.toml", kSuite);
  const std::string busy = dir / "busy", full = dir / "full";
  const std::string run = tcbench_binary() + " run " + suite + " -q";
  ASSERT_EQ(run_command(run + " --out " + full).exit_code, 0);

  // A slow run (timing mode repeats every closed loop) in the background; once its first row is on
  // disk (waiting up to 5 minutes, for the sanitizer builds), the three others try the directory.
  const std::string slow = run + " --timing --timing-repeats 8 --out " + busy;
  const auto r =
      run_command("(" + slow + " & pid=$!; echo pid=$pid; for i in $(seq 6000); do [ \"$(cat " + busy +
                      "/results.csv 2>/dev/null | wc -l)\" -ge 2 ] && break; sleep 0.05; done; " + run +
                      " --resume --out " + busy + "; echo resume=$?; " + run + " --out " + busy +
                      "; echo run=$?; " + tcbench_binary() + " merge " + full + " --out " + busy +
                      "; echo merge=$?; wait $pid; echo exit=$?)",
                  true);
  std::smatch pid;
  ASSERT_TRUE(std::regex_search(r.out, pid, std::regex("pid=([0-9]+)\n"))) << r.out;
  const std::string refused = "tcbench: " + busy + " is in use by another tcbench \\(pid " + pid[1].str() +
                              ", started [0-9]{4}-[0-9]{2}-[0-9]{2} [0-9:]{8}, `tcbench run " + suite +
                              " -q --timing --timing-repeats 8 --out " + busy +
                              "`\\); wait for it or choose another --out\n";
  const std::string expected = "pid=" + pid[1].str() + "\n" + refused + "resume=2\n" + refused + "run=2\n" +
                               refused + "merge=2\nexit=0\n";
  EXPECT_TRUE(std::regex_match(r.out, std::regex(expected))) << r.out;
  // Nothing was duplicated or lost, and the lock went with its holder.
  EXPECT_EQ(test::results_without_timings(busy), test::results_without_timings(full));
  EXPECT_FALSE(fs::exists(busy + "/.tcbench.lock"));
}

}  // namespace
}  // namespace tcbench
