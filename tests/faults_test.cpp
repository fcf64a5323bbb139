// Numerical faults injected into real sweeps through the tcbench binary (docs/robustness.md,
// "Numerical faults"): a state at the model's singularity, iteration and CPU-time limits (on both OCP
// back ends), a per-scenario time limit, training that does not converge and training that fails. Each
// becomes a documented status in its rows, the sweep goes on and finishes with status 0 (3 for the
// training that fails: its `error` rows hold no result), and the report counts and lists the rows.
#include <gtest/gtest.h>

#include <fmt/format.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <tuple>

#include "tcbench/io/csv.hpp"
#include "test_support.hpp"

namespace tcbench {
namespace {
namespace fs = std::filesystem;
using test::run_command;
using test::tcbench_binary;

// results.csv rows keyed by (terminal, solver_profile, x0_index).
using Rows = std::map<std::tuple<std::string, std::string, std::string>, std::map<std::string, std::string>>;

class Faults : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("tcbench-faults-" + std::to_string(::getpid()) + "-" +
                                         ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }

  // Runs the suite text (with `flags` for tcbench run), expecting exit status `exit_status`; returns
  // results.csv keyed by (terminal, solver_profile, x0_index).
  Rows sweep(const std::string& suite, const std::string& flags = "", int exit_status = 0) {
    std::ofstream(root_ / "suite.toml") << suite;
    fs::remove_all(root_ / "out");  // each sweep starts afresh (a test may run several)
    const auto r = run_command(tcbench_binary() + " run " + (root_ / "suite.toml").string() +
                                   " -q --jobs 2 --out " + (root_ / "out").string() + flags,
                               true);
    EXPECT_EQ(r.exit_code, exit_status) << r.out;
    last_output_ = r.out;
    const CsvTable t = read_csv_file((root_ / "out" / "results.csv").string());
    Rows rows;
    for (const auto& row : t.rows) {
      std::map<std::string, std::string> named;
      for (std::size_t c = 0; c < t.header.size(); ++c) named[t.header[c]] = row[c];
      rows[{named["terminal"], named["solver_profile"], named["x0_index"]}] = named;
    }
    return rows;
  }
  [[nodiscard]] std::string report() const {
    std::ifstream in(root_ / "out" / "report.md");
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
  }

  fs::path root_;
  std::string last_output_;  ///< what the last sweep printed (stdout and stderr)
};

// x0 index 0 sits exactly at the orbital model's singularity r = 0 (x1 = -1, admitted by x_max = 1.5):
// the dynamics give inf/NaN there. Index 1 is an ordinary state.
const char* kSolverFaults = R"([suite]
name = "faults"
steps = 30

[solver.one-iter]
max_iter = 1

[solver.no-time]
max_cpu_time = 1e-9

[[system]]
name = "orbital"
params = { x_max = 1.5 }
initial_states = [[0.3, 0.2, 0, 0], [0.4, -0.4, 0, 0]]

[[terminal]]
name = "lqr"

[horizons]
list = [5]

[studies]
solver_profiles = ["default", "one-iter", "no-time"]
)";

// The statuses of kSolverFaults's rows, the same on both back ends.
void expect_fault_statuses(Rows& rows) {
  ASSERT_EQ(rows.size(), 6u);
  for (const char* profile : {"default", "one-iter", "no-time"}) {
    SCOPED_TRACE(profile);
    // Index 0, an ordinary state too, stands where the singular state r = 0 stood: suite validation
    // now refuses that one (SingularInitialStateIsRefusedAtValidation).
    EXPECT_NE((rows[{"lqr", profile, "0"}]["status"]), "");
  }
  // The ordinary state: a normal loop with the default profile (30 steps are too few to converge) ...
  EXPECT_EQ((rows[{"lqr", "default", "1"}]["status"]), "not_converged");
  EXPECT_EQ((rows[{"lqr", "default", "1"}]["v_inf_status"]), "success");
  EXPECT_EQ((rows[{"lqr", "default", "1"}]["solver_failures"]), "0");
  // ... and the solver limits: a cold first solve cannot finish in one iteration or in 1e-9 s of CPU.
  EXPECT_EQ((rows[{"lqr", "one-iter", "1"}]["status"]), "stopped");
  EXPECT_EQ((rows[{"lqr", "one-iter", "1"}]["v_inf_status"]), "max_iterations");
  EXPECT_EQ((rows[{"lqr", "no-time", "1"}]["status"]), "stopped");
  EXPECT_EQ((rows[{"lqr", "no-time", "1"}]["v_inf_status"]), "max_cpu_time");
}

TEST_F(Faults, DomainExitAndIpoptLimitsBecomeStatusesAndTheSweepGoesOn) {
  auto rows = sweep(kSolverFaults);
  expect_fault_statuses(rows);
  const std::string md = report();
  EXPECT_NE(md.find("| `stopped`             |         4 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| `not_converged`       |         2 |"), std::string::npos) << md;
  EXPECT_NE(md.find("6 grid scenarios did not converge:"), std::string::npos) << md;
}

// At r = 0 the orbital model is not finite (r^-3): such an initial state is refused at validation,
// naming the function, the state and the component, instead of running loops that stop at step 0.
TEST_F(Faults, ASingularInitialStateIsRefusedAtValidation) {
  std::string suite = kSolverFaults;
  suite.replace(suite.find("[[0.3, 0.2, 0, 0]"), 17, "[[-1, 0, 0, 0]");
  const std::string path = (root_ / "singular.toml").string();
  std::ofstream(path) << suite;
  const auto r =
      run_command(tcbench_binary() + " run " + path + " --out " + (root_ / "refused").string() + " --quiet",
                  /*merge_stderr=*/true);
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_NE(
      r.out.find("singular.toml:14:19: 'system[0].initial_states[0]': the model of system 'orbital' is not "
                 "finite at this initial state: f(x, u) is nan in x3 at x = [-1, 0, 0, 0], u = [0, 0]"),
      std::string::npos)
      << r.out;
}

// The same faults on the Riccati back end (every profile, by tcbench run --backend): the same statuses,
// never a crash.
TEST_F(Faults, TheRiccatiBackEndGivesTheSameStatuses) {
  auto rows = sweep(kSolverFaults, " --backend riccati");
  expect_fault_statuses(rows);
  for (auto& [key, row] : rows) EXPECT_EQ(row["backend"], "riccati") << std::get<1>(key);
}

TEST_F(Faults, AScenarioTimeLimitStopsTheLoopWithItsOwnStatus) {
  std::string suite = kSolverFaults;
  suite.replace(suite.find("steps = 30"), 10, "steps = 30\nscenario_time_limit = 1e-6");
  auto rows = sweep(suite);
  ASSERT_EQ(rows.size(), 6u);
  // The ordinary state's first solve takes far longer than a microsecond, so the loop stops before
  // step 1 at the latest; index 0 is an ordinary state too.
  auto& limited = rows[{"lqr", "default", "1"}];
  EXPECT_EQ(limited["status"], "time_limit");
  EXPECT_EQ(limited["converged"], "false");
  EXPECT_EQ(limited["v_inf_status"], "success");  // the reference solve is not limited
  // Which of the two limits ends the no-time profile's loop (its per-solve max_cpu_time or the
  // scenario limit) depends on timing, so the report is checked against the rows, not a fixed count.
  std::size_t limited_rows = 0;
  for (auto& [key, row] : rows) limited_rows += row["status"] == "time_limit" ? 1 : 0;
  const std::string md = report();
  // Not one of the seven statuses the table always lists: it is added because it occurred.
  const std::size_t line = md.find("| `time_limit`");
  ASSERT_NE(line, std::string::npos) << md;
  const std::string status_row = md.substr(line, md.find('\n', line) - line);
  EXPECT_NE(status_row.find(fmt::format("| {:>9} |", limited_rows)), std::string::npos) << status_row;
}

TEST_F(Faults, TrainingThatDoesNotConvergeOrFailsIsRecordedAndTheSweepGoesOn) {
  auto rows = sweep(R"([suite]
name = "training-faults"
steps = 20

[[system]]
name = "orbital"
initial_states = [[0.4, -0.4, 0, 0]]

[[terminal]]
name = "avi"
label = "avi-one-iteration"
options = { max_iterations = 1, eval_samples = 50, epsilon_directions = 50, sphere_samples = 20 }

[[terminal]]
name = "avi"
label = "avi-underdetermined"
options = { train_samples = 5 }

[[terminal]]
name = "adp-pi"
label = "pi-one-iteration"
options = { max_iterations = 1, eval_samples = 50, epsilon_directions = 50, sphere_samples = 20 }

[[terminal]]
name = "lqr"

[horizons]
list = [5]
)",
                    "", /*exit_status=*/3);
  ASSERT_EQ(rows.size(), 4u);
  // The row of the training that threw has no result: the exit status says so, and the last line.
  EXPECT_NE(last_output_.find("tcbench: 1 of 4 scenarios did not run to a result: 1 error, 0 crashed"),
            std::string::npos)
      << last_output_;
  // Value (or policy) iteration stopped by max_iterations: the loops run with the cost it reached, and the
  // certificate says the tolerance was not reached.
  EXPECT_EQ((rows[{"avi-one-iteration", "default", "0"}]["status"]), "not_converged");
  EXPECT_EQ((rows[{"pi-one-iteration", "default", "0"}]["status"]), "not_converged");
  // Training that throws: an error row naming the cause, for every scenario of that terminal.
  auto& failed = rows[{"avi-underdetermined", "default", "0"}];
  EXPECT_EQ(failed["status"], "error");
  EXPECT_EQ(
      failed["message"],
      "training failed: strategy 'avi': option 'train_samples' (5) must be >= the number of basis functions "
      "(30) for a well-posed fit");
  EXPECT_EQ((rows[{"lqr", "default", "0"}]["status"]), "not_converged");

  const CsvTable certs = read_csv_file((root_ / "out" / "certificates.csv").string());
  const std::size_t c_term = certs.require_column("terminal"), c_ok = certs.require_column("checks_passed"),
                    c_err = certs.require_column("error");
  std::map<std::string, std::pair<std::string, std::string>> by_terminal;
  for (const auto& row : certs.rows) by_terminal[row[c_term]] = {row[c_ok], row[c_err]};
  EXPECT_EQ(by_terminal["avi-one-iteration"].first, "false");
  EXPECT_EQ(by_terminal["avi-one-iteration"].second, "");
  EXPECT_EQ(by_terminal["pi-one-iteration"].first, "false");
  EXPECT_EQ(by_terminal["pi-one-iteration"].second, "");
  EXPECT_EQ(by_terminal["avi-underdetermined"].first, "false");
  EXPECT_NE(by_terminal["avi-underdetermined"].second.find("train_samples"), std::string::npos);
  EXPECT_EQ(by_terminal["lqr"].first, "true");
  EXPECT_NE(report().find("| `error`               |         1 |"), std::string::npos);
}

}  // namespace
}  // namespace tcbench
