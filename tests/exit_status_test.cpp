// The exit status of `tcbench run` and `tcbench merge`, and `--resume` running the rows without a result
// again (docs/robustness.md, "Exit status"): a numerical failure is a result (exit 0); an `error` or a
// `crashed` row is not (exit 3, the count in the last line); --resume runs those rows again and keeps
// every other row byte for byte, also when it is killed during the rerun; --keep-failed keeps them;
// a search replays without them. The faults come from tests/support/faulty_tcbench.cpp, switched by
// its environment variables so that the very scenarios that failed can succeed on the rerun.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "tcbench/io/csv.hpp"
#include "tcbench/io/file_text.hpp"
#include "test_support.hpp"

namespace tcbench {
namespace {

using test::run_command;

std::string faulty_binary() { return TCBENCH_FAULTY_BINARY; }
// What its messages start with: the file name it runs as (tcbench's own are "tcbench: ...").
std::string faulty_name() { return std::filesystem::path(faulty_binary()).filename().string(); }

// The last line of a command's output: what a CI log shows at its end.
std::string last_line(const std::string& out) {
  std::string text = out;
  while (!text.empty() && text.back() == '\n') text.pop_back();
  return text.substr(text.rfind('\n') == std::string::npos ? 0 : text.rfind('\n') + 1);
}

std::string text_of(const std::string& path) {
  return read_file_text(path).value_or("(missing " + path + ")");
}

// The rows of DIR/results.csv by "system/terminal#x0_index[@N]" (the horizon only when `by_horizon`),
// each by column name.
using Rows = std::map<std::string, std::map<std::string, std::string>>;
Rows rows_of(const std::string& dir, bool by_horizon = false) {
  const CsvTable t = read_csv_file(dir + "/results.csv");
  Rows out;
  for (const auto& row : t.rows) {
    std::map<std::string, std::string> named;
    for (std::size_t c = 0; c < t.header.size(); ++c) named[t.header[c]] = row[c];
    std::string key = named["system"] + "/" + named["terminal"] + "#" + named["x0_index"];
    if (by_horizon) key += "@" + named["horizon"];
    out[key] = named;
  }
  return out;
}

// The lines of `text` that do not contain `needle`.
std::string lines_without(const std::string& text, const std::string& needle) {
  std::istringstream in(text);
  std::string out;
  for (std::string line; std::getline(in, line);) {
    if (line.find(needle) == std::string::npos) out += line + "\n";
  }
  return out;
}

// A CSV file without its timing columns (names ending in _s), rows in file order.
std::vector<std::vector<std::string>> without_timings(const std::string& path) {
  const CsvTable t = read_csv_file(path);
  std::vector<std::vector<std::string>> out;
  for (const auto& row : t.rows) {
    std::vector<std::string> kept;
    for (std::size_t c = 0; c < t.header.size(); ++c) {
      if (!t.header[c].ends_with("_s")) kept.push_back(t.header[c] + "=" + row[c]);
    }
    out.push_back(kept);
  }
  return out;
}

// A suite of the tests: `body` (systems, terminals, studies) on the horizon N = 5.
std::string suite(const std::string& name, const std::string& body, int steps = 150) {
  return "[suite]\nname = \"" + name + "\"\nsteps = " + std::to_string(steps) + "\n\n" + body +
         "\n[horizons]\nlist = [5]\n";
}

const std::string kOrbital = "[[system]]\nname = \"orbital\"\ninitial_states = [[0.2, -0.2, 0, 0]]\n";
const std::string kOrbitalTwice =
    "[[system]]\nname = \"orbital\"\ninitial_states = [[0.2, -0.2, 0, 0], [0.1, 0.1, 0, 0]]\n";
const std::string kLqr = "[[terminal]]\nname = \"lqr\"\n";
// A terminal whose worker is killed (SIGKILL, as by the kernel's OOM killer).
const std::string kKilled = "[[terminal]]\nname = \"faulty\"\noptions = { fault = \"kill\" }\n";

// Two initial states, an ordinary terminal and the killed one: 4 scenarios, 2 of them crashed.
const std::string kKilledSuite = suite("exit-status-test", kOrbitalTwice + kLqr + kKilled);

class ExitStatus : public ::testing::Test {
 protected:
  ExitStatus() : tmp_("tcbench-exit-status") {}

  // `tcbench run -q` of the faulty program on the suite into `out`, with `env` before it and `flags` after.
  test::CommandResult run(const std::string& env, const std::string& flags, const std::string& out = "out",
                          int jobs = 2) {
    return run_command(env + " " + faulty_binary() + " run " + suite_ + " -q --jobs " + std::to_string(jobs) +
                           " --no-trajectories --out " + dir(out) + " " + flags,
                       /*merge_stderr=*/true);
  }
  void write_suite(const std::string& text) { suite_ = tmp_.write("suite.toml", text); }
  [[nodiscard]] std::string dir(const std::string& name) const { return tmp_ / name; }
  // The last line of a `run` into `out` whose rows hold `errors` + `crashed` rows without a result.
  [[nodiscard]] std::string counted(int rows, int errors, int crashed, const std::string& out = "out") const {
    return faulty_name() + ": " + std::to_string(errors + crashed) + " of " + std::to_string(rows) +
           " scenarios did not run to a result: " + std::to_string(errors) + " error, " +
           std::to_string(crashed) + " crashed (see " + dir(out) +
           "/results.csv, status and message); rerun "
           "them with: " +
           faulty_name() + " run " + suite_ + " --out " + dir(out) + " --resume";
  }

  test::TempDir tmp_;
  std::string suite_;
};

TEST_F(ExitStatus, OnlyNumericalFailuresExitZero) {
  // Three steps are too few to converge: every row is `not_converged`, which is a result.
  write_suite(suite("not-converged", kOrbitalTwice + kLqr, 3));
  const auto r = run("", "");
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_EQ(r.out.find("did not run to a result"), std::string::npos) << r.out;
  const Rows rows = rows_of(dir("out"));
  ASSERT_EQ(rows.size(), 2u);
  for (const auto& [key, row] : rows) EXPECT_EQ(row.at("status"), "not_converged") << key;
}

TEST_F(ExitStatus, AKilledWorkerExitsThreeAndResumeRerunsItsRows) {
  write_suite(kKilledSuite);
  const auto first = run("", "");
  ASSERT_EQ(first.exit_code, 3) << first.out;
  EXPECT_EQ(last_line(first.out), counted(4, 0, 2)) << first.out;
  const Rows crashed = rows_of(dir("out"));
  ASSERT_EQ(crashed.size(), 4u);
  for (const char* x0 : {"0", "1"}) {
    const auto& row = crashed.at(std::string("orbital/faulty#") + x0);
    EXPECT_EQ(row.at("status"), "crashed");
    EXPECT_NE(row.at("message").find("was killed by signal 9 (Killed) while it ran this scenario"),
              std::string::npos)
        << row.at("message");
  }
  const std::string before = text_of(dir("out") + "/results.csv");

  // merge says the same of the merged results.
  const auto merged = run_command(faulty_binary() + " merge " + dir("out") + " --out " + dir("merged"),
                                  /*merge_stderr=*/true);
  EXPECT_EQ(merged.exit_code, 3) << merged.out;
  EXPECT_EQ(last_line(merged.out),
            faulty_name() + ": 2 of 4 scenarios did not run to a result: 0 error, 2 crashed (see " +
                dir("merged") + "/results.csv, status and message); rerun them with " + faulty_name() +
                " run --resume in their shard's directory, then merge again")
      << merged.out;

  // --keep-failed: the rows stay as finished ones, the file as it was, and the status still tells.
  const auto kept = run("FAULTY_TCBENCH_FAULT=none", "--resume --keep-failed");
  EXPECT_EQ(kept.exit_code, 3) << kept.out;
  EXPECT_EQ(last_line(kept.out), last_line(first.out));
  EXPECT_EQ(text_of(dir("out") + "/results.csv"), before);

  // --resume: the two crashed rows run again (now without the fault), every other row byte for byte.
  const auto resumed = run_command("FAULTY_TCBENCH_FAULT=none " + faulty_binary() + " run " + suite_ +
                                       " --jobs 2 --no-trajectories --resume --out " + dir("out"),
                                   /*merge_stderr=*/true);
  ASSERT_EQ(resumed.exit_code, 0) << resumed.out;
  EXPECT_NE(resumed.out.find("2 scenarios run (2 skipped, 2 rerun after an error or a crash)"),
            std::string::npos)
      << resumed.out;
  EXPECT_EQ(resumed.out.find("did not run to a result"), std::string::npos) << resumed.out;
  const std::string after = text_of(dir("out") + "/results.csv");
  EXPECT_EQ(lines_without(after, ",faulty,"), lines_without(before, ",faulty,"));
  const Rows rows = rows_of(dir("out"));
  ASSERT_EQ(rows.size(), 4u);
  for (const char* x0 : {"0", "1"}) {
    SCOPED_TRACE(x0);
    const auto& faulty = rows.at(std::string("orbital/faulty#") + x0);
    const auto& lqr = rows.at(std::string("orbital/lqr#") + x0);
    // Without its fault the cost is the LQR's x'Px: the rerun loop is the lqr loop, bit for bit.
    EXPECT_EQ(faulty.at("status"), lqr.at("status"));
    EXPECT_EQ(faulty.at("closed_loop_cost"), lqr.at("closed_loop_cost"));
    EXPECT_EQ(faulty.at("cost_ratio"), lqr.at("cost_ratio"));
    EXPECT_EQ(faulty.at("message"), lqr.at("message"));
  }
  const auto merged_again = run_command(faulty_binary() + " merge " + dir("out") + " --out " + dir("merged2"),
                                        /*merge_stderr=*/true);
  EXPECT_EQ(merged_again.exit_code, 0) << merged_again.out;
}

// The rows to rerun leave results.csv in one rename before the rerun starts: a kill during the rerun
// leaves every other row as it was, and the next --resume completes the run.
TEST_F(ExitStatus, AKillDuringTheRerunLosesNoRow) {
  write_suite(kKilledSuite);
  ASSERT_EQ(run("", "").exit_code, 3);
  const std::string before = text_of(dir("out") + "/results.csv");
  const std::string results = dir("out") + "/results.csv";
  // The rerun hangs in its first closed loop (no time limit): once the rows are gone from results.csv
  // and a worker runs (its V_inf solves come first), kill the sweep there.
  const std::string script =
      "(FAULTY_TCBENCH_FAULT=hang " + faulty_binary() + " run " + suite_ +
      " -q --jobs 2 --no-trajectories --resume --out " + dir("out") +
      " & pid=$!; for i in $(seq 400); do grep -q ',crashed,' " + results +
      " || break; sleep 0.05; done; for i in $(seq 400); do [ -n \"$(pgrep -P $pid)\" ] && break; "
      "sleep 0.05; done; sleep 2; kill -KILL $pid; wait $pid; echo \"status $?\")";
  const auto killed = run_command(script, /*merge_stderr=*/true);
  EXPECT_NE(killed.out.find("status 137"), std::string::npos) << "the rerun was not killed: " << killed.out;
  EXPECT_EQ(text_of(results), lines_without(before, ",crashed,"));

  const auto resumed = run("FAULTY_TCBENCH_FAULT=none", "--resume");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.out;
  const std::string after = text_of(results);
  EXPECT_EQ(lines_without(after, ",faulty,"), lines_without(before, ",faulty,"));
  for (const auto& [key, row] : rows_of(dir("out"))) EXPECT_NE(row.at("status"), "crashed") << key;
  EXPECT_EQ(rows_of(dir("out")).size(), 4u);
}

// A user's program whose workers lack its registrations (the issue's 84 `error` rows):
// the first worker says what it knows, and the sweep stops before its first scenario with one line
// naming what the workers lack and how to register for every mode. Nothing is created, an existing
// directory stays as it was, and a back end without workers runs as before.
TEST_F(ExitStatus, WorkersWithoutTheRegistrationsStopTheSweepBeforeItsFirstScenario) {
  const std::string integrator = "[[system]]\nname = \"faulty-integrator\"\ninitial_states = [[1, 0]]\n";
  write_suite(suite(
      "unregistered",
      kOrbital + integrator + kLqr + "[[terminal]]\nname = \"faulty\"\noptions = { fault = \"abort\" }\n"));
  const std::string how =
      ": register every system and strategy in the setup function of TCBENCH_MAIN(setup), which runs for "
      "every verb and in the worker processes, not only for some verbs; nothing was run\n";
  const auto lacking = run("FAULTY_TCBENCH_WORKERS_UNREGISTERED=1", "");
  EXPECT_EQ(lacking.exit_code, 2) << lacking.out;
  EXPECT_EQ(lacking.out, faulty_name() +
                             ": the sweep's worker processes lack system 'faulty-integrator' and strategy "
                             "'faulty', which this program registered" +
                             how);
  EXPECT_FALSE(std::filesystem::exists(dir("out")));
  const auto differing = run("FAULTY_TCBENCH_WORKERS_DIFFER=1", "");
  EXPECT_EQ(differing.exit_code, 2) << differing.out;
  EXPECT_EQ(differing.out, faulty_name() +
                               ": the sweep's worker processes declare strategy 'faulty' differently from "
                               "this program (parameters, options or version)" +
                               how);
  EXPECT_FALSE(std::filesystem::exists(dir("out")));

  // With the registrations (and the fault off) the suite runs; a --resume whose workers lack them
  // changes nothing in the directory.
  const auto fixed = run("FAULTY_TCBENCH_FAULT=none", "");
  ASSERT_EQ(fixed.exit_code, 0) << fixed.out;
  const std::string results = text_of(dir("out") + "/results.csv");
  const std::string record = text_of(dir("out") + "/shard.json");
  const auto resumed = run("FAULTY_TCBENCH_WORKERS_UNREGISTERED=1", "--resume");
  EXPECT_EQ(resumed.exit_code, 2) << resumed.out;
  EXPECT_EQ(text_of(dir("out") + "/results.csv"), results);
  EXPECT_EQ(text_of(dir("out") + "/shard.json"), record);
  for (const auto& [key, row] : rows_of(dir("out"))) EXPECT_EQ(row.at("status"), "converged") << key;

  // The Riccati back end solves in this process's threads: no workers to disagree.
  const auto threads =
      run("FAULTY_TCBENCH_WORKERS_UNREGISTERED=1 FAULTY_TCBENCH_FAULT=none", "--backend riccati", "threads");
  EXPECT_EQ(threads.exit_code, 0) << threads.out;
  EXPECT_EQ(rows_of(dir("threads")).size(), 4u);
}

// A search takes a crashed loop as one that did not converge; after --resume reruns it, the search
// replays from its real outcome: horizons.csv equals that of a run that never crashed.
TEST_F(ExitStatus, ASearchReplaysTheRerunLoop) {
  write_suite(suite("search-rerun",
                    kOrbital + kKilled + "[studies]\nmin_horizon = { n_min = 5, n_max = 12, verify = 1 }\n"));
  ASSERT_EQ(run("FAULTY_TCBENCH_FAULT=none", "", "clean").exit_code, 0);
  // One job: the grid's N = 5, the search's first horizon, is the first loop and the only one killed.
  const std::string once = "FAULTY_TCBENCH_FAULT_FILE=" + dir("struck");
  const auto first = run(once, "", "out", 1);
  ASSERT_EQ(first.exit_code, 3) << first.out;
  EXPECT_NE(last_line(first.out).find("did not run to a result: 0 error, 1 crashed"), std::string::npos)
      << first.out;
  EXPECT_EQ(rows_of(dir("out"), true).at("orbital/faulty#0@5").at("status"), "crashed");
  // The crash misled the search: otherwise this test would show nothing.
  EXPECT_NE(without_timings(dir("out") + "/horizons.csv"), without_timings(dir("clean") + "/horizons.csv"));

  const auto resumed = run(once, "--resume");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.out;
  EXPECT_EQ(without_timings(dir("out") + "/horizons.csv"), without_timings(dir("clean") + "/horizons.csv"));
  // Every loop of the clean run is there; what else is there is a loop the misled search ran.
  const Rows clean = rows_of(dir("clean"), true), got = rows_of(dir("out"), true);
  const auto drop_timings = [](std::map<std::string, std::string> row) {
    std::erase_if(row, [](const auto& field) { return field.first.ends_with("_s"); });
    return row;
  };
  for (const auto& [key, row] : clean) {
    ASSERT_TRUE(got.contains(key)) << key;
    EXPECT_EQ(drop_timings(got.at(key)), drop_timings(row)) << key;
  }
  for (const auto& [key, row] : got) {
    if (!clean.contains(key)) {
      EXPECT_EQ(row.at("origin"), "search") << key;
    }
  }
}

}  // namespace
}  // namespace tcbench
