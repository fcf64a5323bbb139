// The two OCP back ends agree on whole sweeps, run through the tcbench binary: a small suite with the back
// end as a solver-profile axis gives every closed loop the same status and the same results (cost to 1e-6
// relative) on both; and `tcbench run --backend riccati` runs an Ipopt suite on the other back end, so that
// `tcbench compare` between the two runs is the cross-check of docs/benchmarking.md (exit status 0).
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "compare/results_comparison.hpp"
#include "tcbench/io/csv.hpp"
#include "tcbench/io/results_schema.hpp"
#include "test_support.hpp"

namespace tcbench {
namespace {
namespace fs = std::filesystem;

// The grid both tests run: states near the box (orbital's second one) and a loop that hits its
// constraints (chen-allgower at N = 3) included; 16 closed loops per back end.
const std::string kGrid = R"(
[[system]]
name = "orbital"
initial_states = [[0.4, -0.4, 0, 0], [-0.45, 0.45, 0.05, 0]]

[[system]]
name = "chen-allgower"
initial_states = [[-0.68, -0.86], [0.5, 0.5]]

[[terminal]]
name = "none"

[[terminal]]
name = "lqr"
options = { samples = 100, check_samples = 100, refine = 0 }

[horizons]
list = [3, 10]
)";

// An Ipopt suite (its one profile, default) ...
const std::string kIpoptSuite = R"(
[suite]
name = "crosscheck"
steps = 100

[solver.default]
tol = 1e-8
max_iter = 200
)" + kGrid;

// ... and the same with both back ends as profiles of the same settings.
const std::string kAxisSuite = kIpoptSuite + R"(
[solver.riccati]
backend = "riccati"
tol = 1e-8
max_iter = 200

[studies]
solver_profiles = ["default", "riccati"]
)";

std::string scratch_dir() {
  return (fs::temp_directory_path() / ("tcbench-crosscheck-" + std::to_string(::getpid()))).string();
}

TEST(BackendCrossCheck, ProfileAxisGivesTheSameClosedLoopsOnBothBackEnds) {
  const std::string dir = scratch_dir();
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string suite = dir + "/suite.toml";
  std::ofstream(suite) << kAxisSuite;
  const auto r = test::run_command(
      test::tcbench_binary() + " run " + suite + " -q --no-trajectories --out " + dir + "/out",
      /*merge_stderr=*/true);
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const CsvTable t = read_csv_file(dir + "/out/results.csv");
  const std::size_t profile = t.require_column("solver_profile"), backend = t.require_column("backend");
  // Rows of one closed loop on the two back ends share (system, terminal, horizon, x0_index).
  std::map<std::string, std::map<std::string, std::size_t>> loops;
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    const auto& row = t.rows[i];
    EXPECT_EQ(row[backend], row[profile] == "riccati" ? "riccati" : "ipopt");
    const std::string key = row[t.require_column("system")] + "/" + row[t.require_column("terminal")] + "/" +
                            row[t.require_column("horizon")] + "/" + row[t.require_column("x0_index")];
    loops[key][row[backend]] = i;
  }
  ASSERT_EQ(loops.size(), 16u);
  for (const auto& [key, by_backend] : loops) {
    ASSERT_EQ(by_backend.size(), 2u) << key;
    const auto& a = t.rows[by_backend.at("ipopt")];
    const auto& b = t.rows[by_backend.at("riccati")];
    for (std::size_t c = 0; c < t.header.size(); ++c) {
      const std::string& name = t.header[c];
      // A failed loop's message names its first failed solve's status in the back end's own words.
      if (is_timing_column(name) || name == "scenario_id" || name == "solver_profile" || name == "backend" ||
          name == "message")
        continue;
      EXPECT_TRUE(fields_agree(a[c], b[c], 1e-6, 1e-9))
          << key << " " << name << ": " << a[c] << " vs " << b[c];
    }
  }
  fs::remove_all(dir);
}

std::vector<std::string> column(const CsvTable& t, const char* name) {
  std::vector<std::string> out;
  for (const auto& row : t.rows) out.push_back(row[t.require_column(name)]);
  return out;
}

TEST(BackendCrossCheck, BackendFlagRunsASuiteOnTheOtherBackEndAndCompareAgrees) {
  const std::string dir = scratch_dir() + "-flag";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string suite = dir + "/suite.toml";
  std::ofstream(suite) << kIpoptSuite;
  const std::string run = test::tcbench_binary() + " run " + suite + " -q --no-trajectories --out " + dir;
  const auto ipopt = test::run_command(run + "/ipopt", true);
  ASSERT_EQ(ipopt.exit_code, 0) << ipopt.out;
  const auto riccati = test::run_command(run + "/riccati --backend riccati", true);
  ASSERT_EQ(riccati.exit_code, 0) << riccati.out;

  const CsvTable a = read_csv_file(dir + "/ipopt/results.csv");
  const CsvTable b = read_csv_file(dir + "/riccati/results.csv");
  ASSERT_EQ(a.rows.size(), 16u);
  ASSERT_EQ(b.rows.size(), a.rows.size());
  EXPECT_EQ(column(a, "backend"), std::vector<std::string>(a.rows.size(), "ipopt"));
  EXPECT_EQ(column(b, "backend"), std::vector<std::string>(b.rows.size(), "riccati"));
  // The grid is the suite's, in its order; only the ids, which hash the non-default back end, differ.
  for (const char* name : {"system", "terminal", "solver_profile", "horizon", "x0_index"}) {
    EXPECT_EQ(column(a, name), column(b, name)) << name;
  }
  const auto ids_a = column(a, "scenario_id"), ids_b = column(b, "scenario_id");
  for (std::size_t i = 0; i < ids_a.size(); ++i) EXPECT_NE(ids_a[i], ids_b[i]) << i;

  const auto compare = test::run_command(test::tcbench_binary() + " compare " + dir + "/ipopt/results.csv " +
                                             dir + "/riccati/results.csv --rtol 1e-6 --no-timing-gate",
                                         true);
  EXPECT_EQ(compare.exit_code, 0) << compare.out;
  EXPECT_NE(compare.out.find("rows paired by"), std::string::npos) << compare.out;
  fs::remove_all(dir);
}

TEST(BackendCrossCheck, BackendFlagRefusesAProfileTheBackEndCannotRunAndCreatesNothing) {
  const std::string dir = scratch_dir() + "-refused";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::string text = kIpoptSuite;
  text.replace(text.find("max_iter = 200\n"), 15, "max_iter = 200\nmumps_scaling = true\n");
  std::ofstream(dir + "/suite.toml") << text;
  const auto r = test::run_command(
      test::tcbench_binary() + " run " + dir + "/suite.toml -q --backend riccati --out " + dir + "/out",
      true);
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_NE(r.out.find("--backend riccati: solver profile 'default'"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("mumps_scaling"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(dir + "/out"));
  const auto typo =
      test::run_command(test::tcbench_binary() + " run " + dir + "/suite.toml --backend ricati", true);
  EXPECT_EQ(typo.exit_code, 2) << typo.out;
  EXPECT_NE(typo.out.find("did you mean 'riccati'?"), std::string::npos) << typo.out;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace tcbench
