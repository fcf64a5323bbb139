// Worker processes end to end (docs/architecture.md, "Worker processes"): a worker that dies or hangs
// turns its scenario into a `crashed` row and a new one takes its place; crashes in a row stop the
// sweep with one line; workers die with the sweep, also when it is killed by SIGKILL. The crashes come
// from the test program tests/support/faulty_tcbench.cpp, whose "faulty" terminal cost fails the
// process that evaluates it.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <string>

#include "tcbench/io/csv.hpp"
#include "test_support.hpp"

namespace tcbench {
namespace {

using test::run_command;

std::string faulty_binary() { return TCBENCH_FAULTY_BINARY; }

std::string suite(const std::string& terminals, const std::string& initial_states,
                  const std::string& extra = "") {
  return R"(
[suite]
name = "worker-crash-test"
steps = 150
)" + extra +
         R"(
[[system]]
name = "orbital"
initial_states = )" +
         initial_states + "\n" + terminals + R"(
[horizons]
list = [5]
)";
}

// status and message of every row, by terminal label and x0 index.
std::map<std::string, std::pair<std::string, std::string>> rows(const std::string& dir) {
  const CsvTable t = read_csv_file(dir + "/results.csv");
  std::map<std::string, std::pair<std::string, std::string>> out;
  const auto col = [&](const char* name) { return t.require_column(name); };
  for (const auto& r : t.rows) {
    out[r[col("terminal")] + "#" + r[col("x0_index")]] = {r[col("status")], r[col("message")]};
  }
  return out;
}

TEST(WorkerCrash, CrashedWorkersBecomeRowsAndTheSweepGoesOn) {
  const test::TempDir tmp("tcbench-worker-crash");
  const std::string file = tmp.write("suite.toml", suite(R"(
[[terminal]]
name = "faulty"
label = "aborts"
options = { fault = "abort" }

[[terminal]]
name = "lqr"

[[terminal]]
name = "faulty"
label = "exits"
options = { fault = "exit" }
)",
                                                         "[[0.2, -0.2, 0, 0]]"));
  const auto r =
      run_command(faulty_binary() + " run " + file + " --jobs 2 --no-trajectories --out " + (tmp / "out"),
                  /*merge_stderr=*/true);
  // Finished, but two scenarios have no result: status 3 (tests/exit_status_test.cpp has the rest).
  ASSERT_EQ(r.exit_code, 3) << r.out;
  EXPECT_NE(r.out.find("2 crashed"), std::string::npos) << r.out;
  const auto got = rows(tmp / "out");
  ASSERT_EQ(got.size(), 3u);
  EXPECT_EQ(got.at("aborts#0").first, "crashed");
  EXPECT_NE(got.at("aborts#0").second.find("was killed by signal 6"), std::string::npos)
      << got.at("aborts#0").second;
  EXPECT_EQ(got.at("exits#0").first, "crashed");
  EXPECT_NE(got.at("exits#0").second.find("exited with code 3"), std::string::npos)
      << got.at("exits#0").second;
  // The loop after the crashes ran on a worker that took a crashed one's place, unharmed.
  EXPECT_EQ(got.at("lqr#0").first, "converged") << got.at("lqr#0").second;
  // The report counts them with the other failures.
  const auto report = run_command("cat " + (tmp / "out/report.md"));
  EXPECT_NE(report.out.find("crashed"), std::string::npos);
}

TEST(WorkerCrash, CrashesInARowStopTheSweepWithOneLine) {
  const test::TempDir tmp("tcbench-worker-crash-row");
  const std::string file =
      tmp.write("suite.toml", suite("[[terminal]]\nname = \"faulty\"\n",
                                    "[[0.1, 0, 0, 0], [0.2, 0, 0, 0], [0.3, 0, 0, 0], [0.1, 0.1, 0, 0], "
                                    "[0.2, 0.1, 0, 0], [0.3, 0.1, 0, 0]]"));
  const std::string out = tmp / "out";
  const auto r =
      run_command(faulty_binary() + " run " + file + " -q --jobs 2 --no-trajectories --out " + out, true);
  EXPECT_EQ(r.exit_code, 1) << r.out;
  // Every line names the program that runs (its file name), as the resume command does.
  const std::string program = std::filesystem::path(faulty_binary()).filename().string();
  EXPECT_NE(r.out.find(program + ": stopped: 3 worker processes crashed in a row"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("resume with: " + program + " run " + file + " --out " + out + " --resume\n"),
            std::string::npos)
      << r.out;
  const auto got = rows(out);
  EXPECT_GE(got.size(), 3u);
  EXPECT_LT(got.size(), 6u);  // it stopped: the last initial states never ran
  for (const auto& [key, row] : got) EXPECT_EQ(row.first, "crashed") << key;
}

TEST(WorkerCrash, AHungWorkerIsKilledPastTheTimeLimit) {
  const test::TempDir tmp("tcbench-worker-hang");
  const std::string file =
      tmp.write("suite.toml", suite("[[terminal]]\nname = \"faulty\"\noptions = { fault = \"hang\" }\n",
                                    "[[0.2, 0, 0, 0]]", "scenario_time_limit = 0.5\n"));
  const auto r = run_command(
      faulty_binary() + " run " + file + " -q --jobs 1 --no-trajectories --out " + (tmp / "out"), true);
  ASSERT_EQ(r.exit_code, 3) << r.out;
  const auto got = rows(tmp / "out");
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got.at("faulty#0").first, "crashed");
  EXPECT_NE(got.at("faulty#0").second.find("ran past its deadline"), std::string::npos)
      << got.at("faulty#0").second;
}

// SIGKILL leaves the sweep no chance to clean up: its workers must notice by themselves.
TEST(WorkerCrash, WorkersDieWithAKilledSweep) {
  const test::TempDir tmp("tcbench-worker-orphans");
  const std::string file =
      tmp.write("suite.toml", suite("[[terminal]]\nname = \"faulty\"\noptions = { fault = \"hang\" }\n",
                                    "[[0.2, 0, 0, 0], [0.3, 0, 0, 0]]"));
  const std::string script =
      "(" + faulty_binary() + " run " + file + " -q --jobs 2 --no-trajectories --out " + (tmp / "out") +
      " & pid=$!; for i in $(seq 200); do [ \"$(pgrep -P $pid | wc -l)\" -ge 2 ] && break; "
      "sleep 0.05; done; kids=$(pgrep -P $pid); kill -KILL $pid; wait $pid; sleep 1; "
      "echo \"workers: $kids\"; for k in $kids; do s=$(ps -o stat= -p $k); "
      "case \"$s\" in ''|Z*) ;; *) echo \"alive: $k $s\"; kill -KILL $k;; esac; done)";
  const auto r = run_command(script, true);
  EXPECT_NE(r.out.find("workers: "), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("workers: \n"), std::string::npos) << "no worker processes seen: " << r.out;
  EXPECT_EQ(r.out.find("alive: "), std::string::npos) << r.out;
}

}  // namespace
}  // namespace tcbench
