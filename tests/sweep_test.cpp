// The sweeper end to end through the tcbench binary: identical results at 1 and 2 threads, merged
// shards equal the unsharded run, and an interrupted then resumed sweep equals an uninterrupted one
// (all on the non-timing columns, i.e. those whose names do not end in _s), with minimal-horizon
// searches on top of the grid.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "tcbench/io/csv.hpp"
#include "test_support.hpp"

namespace tcbench {
namespace {
namespace fs = std::filesystem;
using test::run_command;
using test::tcbench_binary;

// The suite of the sweep tests; `small` is the same on a smaller workload for the sanitizer builds
// (.ci/sanitizers sets TCBENCH_SWEEP_TEST_SUITE=small), which run 10-50 times slower: fewer steps and
// horizons and a shorter search, still a grid, searches that stop at n_max and one that bisects and
// verifies.
std::string suite_text(bool small) {
  return std::string(R"(
[suite]
name = "sweep-test"
)") + (small ? "steps = 60\nconvergence_tol = 0.05\n" : "steps = 150\n") +
         R"(
[[system]]
name = "orbital"
initial_states = [[0.4, -0.4, 0, 0], [0.2, 0.3, 0, 0]]

[[terminal]]
name = "none"

[[terminal]]
name = "lqr"

[horizons]
)" + (small ? "list = [5, 10]\n" : "list = [5, 10, 15]\n") +
         R"(
# The searches' closed loops are rows too: threads, shards and resume must keep them exact as well.
[studies]
)" +
         (small ? "min_horizon = { n_min = 1, n_max = 12, verify = 1 }\n"
                : "min_horizon = { n_min = 1, n_max = 16, verify = 2 }\n") +
         R"(
[report]
notes = "sweep-notes.md"
)";
}

bool small_suite() {
  const char* v = std::getenv("TCBENCH_SWEEP_TEST_SUITE");
  return v != nullptr && std::string(v) == "small";
}

// The notes travel with the output: the report of a merged directory has them too.
const char* kNotes = "## Notes of the sweep test\n\nA line only the notes file has.\n";

class SweepTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / fmt_name();
    fs::remove_all(root_);
    fs::create_directories(root_);
    suite_ = (root_ / "suite.toml").string();
    std::ofstream(suite_) << suite_text(small_suite());
    std::ofstream(root_ / "sweep-notes.md") << kNotes;
  }
  void TearDown() override { fs::remove_all(root_); }
  static std::string fmt_name() {
    return "tcbench-sweep-test-" + std::to_string(::getpid()) + "-" +
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
  }
  std::string run(const std::string& args, int expected_exit = 0) {
    const auto r = run_command(tcbench_binary() + " run " + suite_ + " -q " + args, /*merge_stderr=*/true);
    EXPECT_EQ(r.exit_code, expected_exit) << r.out;
    return r.out;
  }
  std::string dir(const std::string& name) const { return (root_ / name).string(); }

  // results.csv without timing columns, rows sorted.
  static std::vector<std::vector<std::string>> comparable(const std::string& d) {
    return test::results_without_timings(d);
  }

  // report.md with the timings blanked (the cells under "(ms)" headers, the rows of `*_s` quantities)
  // and runs of spaces squashed: what must agree between two runs of one suite.
  static std::string report_without_timings(const std::string& d) {
    std::ifstream in(d + "/report.md");
    std::string line, out;
    std::vector<bool> timing_column;
    while (std::getline(in, line)) {
      if (line.rfind("| ", 0) != 0) {
        timing_column.clear();
        out += line + "\n";
        continue;
      }
      std::vector<std::string> cells;
      std::stringstream row(line.substr(1));
      for (std::string cell; std::getline(row, cell, '|');) cells.push_back(cell);
      if (timing_column.empty()) {
        for (const auto& c : cells) timing_column.push_back(c.find("(ms)") != std::string::npos);
      }
      const bool timing_row = !cells.empty() && cells[0].find("_s`") != std::string::npos;
      std::string squashed = "|";
      for (std::size_t i = 0; i < cells.size(); ++i) {
        const bool blank = timing_row ? i > 0 : i < timing_column.size() && timing_column[i];
        std::stringstream words(cells[i]);
        std::string word, text;
        while (words >> word) text += (text.empty() ? "" : " ") + word;
        squashed += " " + (blank ? std::string("t") : text) + " |";
      }
      out += squashed + "\n";
    }
    return out;
  }

  fs::path root_;
  std::string suite_;
  // Rows of one complete run: 12 grid rows and 16 of the searches (small: 8 and 17).
  const std::size_t rows_ = small_suite() ? 25u : 28u;
};

TEST_F(SweepTest, SameResultsAtOneAndTwoThreads) {
  run("--jobs 1 --out " + dir("j1"));
  run("--jobs 2 --out " + dir("j2"));
  const auto a = comparable(dir("j1")), b = comparable(dir("j2"));
  ASSERT_EQ(a.size(), rows_);
  EXPECT_EQ(a, b);
  // The unsorted files agree too: results.csv is rewritten in expansion order at the end.
  EXPECT_EQ(read_csv_file(dir("j1") + "/results.csv").rows.size(), rows_);
  for (const char* f : {"certificates.csv", "horizons.csv", "report.md", "environment.json", "suite.toml"}) {
    EXPECT_TRUE(fs::exists(dir("j2") + "/" + f)) << f;
  }
}

TEST_F(SweepTest, MergedShardsEqualTheUnshardedRun) {
  run("--out " + dir("all"));
  run("--shard 1/2 --out " + dir("s1"));
  run("--shard 2/2 --out " + dir("s2"));
  const auto s1 = comparable(dir("s1")), s2 = comparable(dir("s2"));
  EXPECT_FALSE(s1.empty());
  EXPECT_FALSE(s2.empty());
  EXPECT_EQ(s1.size() + s2.size(), rows_);
  const auto m = run_command(
      tcbench_binary() + " merge " + dir("s1") + " " + dir("s2") + " --out " + dir("merged"), true);
  ASSERT_EQ(m.exit_code, 0) << m.out;
  EXPECT_EQ(comparable(dir("merged")), comparable(dir("all")));
  // The same report, timings aside, with the suite's notes (read from the shards' notes.md).
  const std::string merged_report = report_without_timings(dir("merged"));
  EXPECT_EQ(merged_report, report_without_timings(dir("all")));
  EXPECT_NE(merged_report.find("A line only the notes file has."), std::string::npos);
  // A shard given twice is refused (tests/merge_test.cpp has the other checks of the inputs).
  const auto twice = run_command(
      tcbench_binary() + " merge " + dir("s1") + " " + dir("s1") + " " + dir("s2") + " --out " + dir("m2"),
      true);
  EXPECT_EQ(twice.exit_code, 2) << twice.out;
  EXPECT_EQ(twice.out, "tcbench: shard 1 of 2 given twice: " + dir("s1") + " and " + dir("s1") + "\n");
}

TEST_F(SweepTest, InterruptedThenResumedEqualsUninterrupted) {
  run("--jobs 1 --out " + dir("full"));
  // SIGINT after a short while: finished rows stay, the command says how to resume, exit 130.
  const auto r = run_command("timeout --preserve-status -s INT 2 " + tcbench_binary() + " run " + suite_ +
                                 " --jobs 1 --out " + dir("cut"),
                             true);
  ASSERT_EQ(r.exit_code, 130) << r.out;
  EXPECT_NE(r.out.find("--resume"), std::string::npos) << r.out;
  const auto partial = comparable(dir("cut"));
  EXPECT_LT(partial.size(), rows_);
  // Without --resume the existing results are refused and left untouched.
  const auto refused = run_command(tcbench_binary() + " run " + suite_ + " -q --out " + dir("cut"), true);
  EXPECT_EQ(refused.exit_code, 2) << refused.out;
  EXPECT_EQ(comparable(dir("cut")), partial);
  run("--jobs 2 --resume --out " + dir("cut"));
  EXPECT_EQ(comparable(dir("cut")), comparable(dir("full")));
}

// One uninterrupted run is the reference for three ways of stopping a sweep hard; after each,
// --resume must give exactly the reference rows.
TEST_F(SweepTest, SecondSignalsKillsAndCutRowsLoseNothingFinished) {
  run("--jobs 2 --out " + dir("full"));
  const auto full = comparable(dir("full"));
  ASSERT_EQ(full.size(), rows_);

  // Starts a slow run of the suite in the background (timing mode repeats every closed loop 5 times,
  // so each scenario takes most of a second or more; the rows are the same), waits until its first row
  // is on disk (waiting up to 5 minutes, for the sanitizer builds), so that the scenario loop is
  // running, then runs `signals` with $pid set and the run's stderr in $err (printed after it ends).
  const auto interrupted_run = [&](const std::string& out, const std::string& signals) {
    return run_command("(err=" + out + ".stderr; " + tcbench_binary() + " run " + suite_ +
                           " --timing --timing-repeats 5 -q --out " + out +
                           " 2> $err & pid=$!; for i in $(seq 6000); do [ \"$(wc -l < " + out +
                           "/results.csv 2>/dev/null)\" -ge 2 ] && break; sleep 0.05; done; " + signals +
                           "; wait $pid; code=$?; cat $err; echo exit=$code)",
                       true);
  };

  // First SIGTERM: no new scenarios. Second, once the first has been handled (two SIGTERMs sent before
  // the process runs its handler merge into one, so a fixed delay fails on a loaded machine), while a
  // scenario is still running: drop it and exit at once with 128 + SIGTERM, saying how to resume.
  const auto r =
      interrupted_run(dir("cut"),
                      "kill -TERM $pid; for i in $(seq 3000); do grep -q 'stopping: no new scenarios' "
                      "$err && break; sleep 0.01; done; kill -TERM $pid");
  EXPECT_NE(r.out.find("exit=143"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("stopping: no new scenarios"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("resume with: tcbench run " + suite_ + " --out " + dir("cut") + " --resume"),
            std::string::npos)
      << r.out;
  const auto partial = comparable(dir("cut"));
  EXPECT_GE(partial.size(), 1u);
  EXPECT_LT(partial.size(), rows_);
  run("--jobs 2 --resume --out " + dir("cut"));
  EXPECT_EQ(comparable(dir("cut")), full);

  // SIGKILL: no handler runs, so only what was on disk survives.
  const auto k = interrupted_run(dir("killed"), "kill -KILL $pid");
  EXPECT_NE(k.out.find("exit=137"), std::string::npos) << k.out;
  EXPECT_GE(comparable(dir("killed")).size(), 1u);
  run("--jobs 2 --resume --out " + dir("killed"));
  EXPECT_EQ(comparable(dir("killed")), full);

  // What a crash in the middle of writing a row leaves: complete rows, then part of one.
  fs::create_directories(dir("crashed"));
  std::ifstream in(dir("full") + "/results.csv", std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  const std::string all_rows = text.str();
  std::size_t cut = all_rows.size() - 1;
  for (int rows = 0; rows < 4; ++rows) cut = all_rows.rfind('\n', cut - 1);
  std::ofstream(dir("crashed") + "/results.csv", std::ios::binary) << all_rows.substr(0, cut + 1 + 20);
  const std::string out = run("--jobs 2 --resume --out " + dir("crashed"));
  EXPECT_NE(out.find("dropped an unfinished last row"), std::string::npos) << out;
  EXPECT_EQ(comparable(dir("crashed")), full);
}

TEST_F(SweepTest, InvalidSuiteCreatesNothing) {
  std::ofstream(suite_) << "[suite]\nname = \"bad\"\nstpes = 3\n";
  const auto r = run_command(tcbench_binary() + " run " + suite_ + " --out " + dir("never"), true);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.out.find(":3:1: unknown key 'stpes'"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(dir("never")));
}

}  // namespace
}  // namespace tcbench
