// End to end: `tcbench train --save` and `tcbench simulate --terminal-file` give the closed loop of
// `simulate` with training, bit for bit; every bad file exits 2 with one line naming the file and the
// field, and runs nothing; `simulate --trajectory` writes the closed loop with its solves.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "tcbench/io/csv.hpp"
#include "tcbench/io/file_text.hpp"
#include "test_support.hpp"

namespace tcbench {
namespace {
namespace fs = std::filesystem;
using test::run_command;
using test::tcbench_binary;

constexpr const char* kProblem = " --system orbital --x0 0.4,-0.4,0,0 --horizon 8 --steps 60";
constexpr const char* kLqr = " --terminal lqr --set samples=50 --set check_samples=50";

// A trajectory file without its solve-time column (the only one that differs between runs).
CsvTable without_times(const std::string& path) {
  CsvTable t = read_csv_file(path);
  const auto column = std::find(t.header.begin(), t.header.end(), "solve_time_s") - t.header.begin();
  for (auto& row : t.rows) row.erase(row.begin() + column);
  t.header.erase(t.header.begin() + column);
  return t;
}

// The JSON of simulate without what is timed.
nlohmann::json without_timings(nlohmann::json j) {
  for (const char* k : {"solve_time_median_s", "solve_time_p95_s", "solve_cpu_median_s", "offline_time_s"})
    j.erase(k);
  return j;
}

class CliTerminalFile : public ::testing::Test {
 protected:
  // Trains lqr on orbital once per test and saves it to cost.json.
  void SetUp() override {
    const auto r =
        run_command(tcbench_binary() + " train --system orbital" + kLqr + " --save " + cost_, true);
    ASSERT_EQ(r.exit_code, 0) << r.out;
    ASSERT_NE(r.out.find("saved to " + cost_), std::string::npos) << r.out;
  }
  // `simulate` with the file after `edit` was applied to it; output with stderr.
  template <class Edit>
  test::CommandResult simulate_edited(Edit edit, const std::string& extra = "") {
    nlohmann::json j = nlohmann::json::parse(*read_file_text(cost_));
    edit(j);
    const std::string path = dir_.write("edited.json", j.dump(2));
    return run_command(tcbench_binary() + " simulate" + kProblem + " --terminal-file " + path + extra, true);
  }

  test::TempDir dir_{"tcbench-cli-terminal-file"};
  std::string cost_ = dir_ / "cost.json";
};

TEST_F(CliTerminalFile, TheLoadedCostGivesTheClosedLoopOfTraining) {
  const auto trained = run_command(tcbench_binary() + " simulate" + kProblem + kLqr +
                                   " --json --trajectory " + (dir_ / "trained.csv"));
  const auto loaded = run_command(tcbench_binary() + " simulate" + kProblem + " --terminal-file " + cost_ +
                                  " --json --trajectory " + (dir_ / "loaded.csv"));
  ASSERT_EQ(trained.exit_code, 0) << trained.out;
  ASSERT_EQ(loaded.exit_code, 0) << loaded.out;
  EXPECT_EQ(without_timings(nlohmann::json::parse(loaded.out)),
            without_timings(nlohmann::json::parse(trained.out)));
  const CsvTable a = without_times(dir_ / "trained.csv"), b = without_times(dir_ / "loaded.csv");
  EXPECT_EQ(a.header, b.header);
  EXPECT_EQ(a.rows, b.rows);  // every state, input and stage cost as printed with round-trip precision
}

// The file names its system and parameters: --system and --param may be left out, and give the same
// closed loop; a cost trained with other parameters brings them along.
TEST_F(CliTerminalFile, TheFileGivesTheSystemAndItsParameters) {
  constexpr const char* kLoop = " --x0 0.4,-0.4,0,0 --horizon 8 --steps 60 --json";
  const auto with_system =
      run_command(tcbench_binary() + " simulate" + kProblem + " --terminal-file " + cost_ + " --json");
  const auto without = run_command(tcbench_binary() + " simulate" + kLoop + " --terminal-file " + cost_);
  ASSERT_EQ(with_system.exit_code, 0) << with_system.out;
  ASSERT_EQ(without.exit_code, 0) << without.out;
  EXPECT_EQ(without_timings(nlohmann::json::parse(without.out)),
            without_timings(nlohmann::json::parse(with_system.out)));

  const std::string other = dir_ / "dt.json";
  ASSERT_EQ(
      run_command(tcbench_binary() + " train --system orbital --param dt=0.04" + kLqr + " --save " + other)
          .exit_code,
      0);
  const auto given =
      run_command(tcbench_binary() + " simulate --system orbital --param dt=0.04" + kLoop + kLqr);
  const auto taken = run_command(tcbench_binary() + " simulate" + kLoop + " --terminal-file " + other);
  ASSERT_EQ(given.exit_code, 0) << given.out;
  ASSERT_EQ(taken.exit_code, 0) << taken.out;
  EXPECT_EQ(without_timings(nlohmann::json::parse(taken.out)),
            without_timings(nlohmann::json::parse(given.out)));
  // A --param given must agree with the file, as --system must.
  const auto disagreeing =
      run_command(tcbench_binary() + " simulate --param dt=0.05" + kLoop + " --terminal-file " + other, true);
  EXPECT_EQ(disagreeing.exit_code, 2);
  EXPECT_EQ(disagreeing.out,
            "tcbench: " + other +
                ": field 'system.parameters.dt': the file was trained with dt = 0.04, not 0.05\n");
}

TEST_F(CliTerminalFile, TheTrajectoryFileHasEveryStepWithItsSolve) {
  const auto r = run_command(tcbench_binary() + " simulate" + kProblem + " --terminal-file " + cost_ +
                             " --json --trajectory " + (dir_ / "t.csv"));
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  const CsvTable t = read_csv_file(dir_ / "t.csv");
  EXPECT_EQ(t.header, (std::vector<std::string>{"k", "x1", "x2", "x3", "x4", "u1", "u2", "stage_cost",
                                                "solve_status", "iterations", "solve_time_s"}));
  ASSERT_EQ(t.rows.size(), 61u);  // k = 0..60
  EXPECT_EQ(t.rows[0][1], "0.4");
  EXPECT_EQ(t.rows[0][2], "-0.4");
  double cost = 0.0;
  for (std::size_t k = 0; k < 60; ++k) {
    EXPECT_EQ(t.rows[k][0], std::to_string(k));
    EXPECT_EQ(t.rows[k][8], "success") << k;
    EXPECT_GE(std::stoi(t.rows[k][9]), 1) << k;
    EXPECT_GT(std::stod(t.rows[k][10]), 0.0) << k;
    cost += std::stod(t.rows[k][7]);
  }
  EXPECT_NEAR(cost, j["closed_loop_cost"].get<double>(), 1e-12 * cost);
  // x(K) has no input, stage cost or solve.
  for (std::size_t c = 5; c < t.header.size(); ++c) EXPECT_EQ(t.rows[60][c], "") << t.header[c];
  EXPECT_EQ(t.rows[60][0], "60");
}

// Each bad file: exit 2, exactly this one line, and nothing run (no trajectory written).
struct BadFile {
  std::string name;
  std::function<void(nlohmann::json&)> edit;
  std::string extra_args;
  std::string message;  // after "tcbench: FILE: "
};

class CliBadTerminalFile : public CliTerminalFile, public ::testing::WithParamInterface<BadFile> {};

TEST_P(CliBadTerminalFile, ExitsTwoWithOneLineNamingTheFileAndTheField) {
  const std::string trajectory = dir_ / "never.csv";
  const auto r = simulate_edited(GetParam().edit, GetParam().extra_args + " --trajectory " + trajectory);
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_EQ(r.out, "tcbench: " + (dir_ / "edited.json") + ": " + GetParam().message + "\n");
  EXPECT_FALSE(fs::exists(trajectory));
}

using J = nlohmann::json;
INSTANTIATE_TEST_SUITE_P(
    Cases, CliBadTerminalFile,
    ::testing::Values(
        BadFile{"OtherSystem", [](J& j) { j["system"]["name"] = "linear-orbital"; }, "",
                "field 'system.name': the file is for system 'linear-orbital', not 'orbital'"},
        BadFile{"OtherParameterValue", [](J&) {}, " --param dt=0.1",
                "field 'system.parameters.dt': the file was trained with dt = 0.05, not 0.1"},
        BadFile{"OtherDimensions", [](J& j) { j["cost"]["P"].erase(3); }, "",
                "field 'cost.P': must have 4 entries, got 3"},
        BadFile{"OtherStateCount", [](J& j) { j["system"]["nx"] = 3; }, "",
                "field 'system.nx': the file has 3 states, system 'orbital' has 4"},
        BadFile{"NaN", [](J& j) { j["cost"]["P"][0][0] = nullptr; }, "",
                "field 'cost.P[0][0]': must be a finite number, got null"},
        BadFile{"Infinity", [](J& j) { j["cost"]["P"][2][2] = "inf"; }, "",
                "field 'cost.P[2][2]': must be a number, got string"},
        BadFile{"MissingField", [](J& j) { j["cost"].erase("P"); }, "", "field 'cost.P': missing"},
        BadFile{"MissingParameter", [](J& j) { j["system"]["parameters"].erase("q"); }, "",
                "field 'system.parameters.q': missing (system 'orbital' has this parameter)"},
        BadFile{"UnknownFormatVersion", [](J& j) { j["format_version"] = 2; }, "",
                "field 'format_version': unknown format version 2 (this tcbench reads version 1)"}),
    [](const auto& p) { return p.param.name; });

TEST_F(CliTerminalFile, NotJsonAndFlagMistakesExitTwo) {
  const std::string junk = dir_.write("junk.json", "not json");
  auto r = run_command(tcbench_binary() + " simulate" + kProblem + " --terminal-file " + junk, true);
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_EQ(r.out.rfind("tcbench: " + junk + ": not a valid JSON file (", 0), 0u) << r.out;
  EXPECT_EQ(r.out.find('\n'), r.out.size() - 1) << r.out;
  r = run_command(tcbench_binary() + " simulate" + kProblem + kLqr + " --terminal-file " + cost_, true);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.out,
            "tcbench: --terminal-file gives the strategy and its options: drop --terminal and --set\n");
  r = run_command(tcbench_binary() + " simulate" + kProblem, true);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.out, "tcbench: --terminal or --terminal-file is required\n");
  r = run_command(tcbench_binary() + " simulate --x0 0.4,-0.4,0,0 --horizon 8" + kLqr, true);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.out, "tcbench: --system or --terminal-file is required\n");
  r = run_command(tcbench_binary() + " train --system orbital --terminal lqr --save /nonexistent/dir/c.json",
                  true);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.out, "tcbench: --save: no directory /nonexistent/dir\n");
}

}  // namespace
}  // namespace tcbench
