#pragma once
// One scenario from start to its results.csv record, the same in the sweep's threads and in its
// worker processes: an exception becomes an error row (a task boundary), the sweep goes on. Private.

#include <map>
#include <memory>
#include <string>

#include "tcbench/io/results_schema.hpp"
#include "tcbench/ocp/ocp_solver.hpp"
#include "tcbench/problem.hpp"
#include "tcbench/reference.hpp"
#include "tcbench/suite/scenario.hpp"
#include "tcbench/terminal/terminal_cost.hpp"

namespace tcbench::detail {

/// One solver per solver profile, made on first use by make_ocp_solver (a thread's, or a worker's).
class ProfileSolvers {
 public:
  OcpSolver& for_scenario(const Scenario& s);

 private:
  std::map<std::string, std::unique_ptr<OcpSolver>> solvers_;
};

/// The row of a scenario that could not run (status `error`), `message` saying why.
ResultRecord error_record(const Scenario& s, std::string message, double wall_s);

/// A scenario's row and, when asked for and the loop ran, its trajectory file's text.
struct ScenarioRow {
  ResultRecord record;
  std::string trajectory_csv;
};

/// Runs the closed loop (`repeats` times, timing mode) and returns its row. The caller writes the
/// files (for a worker, the parent does), so that a disk that fails is the sweep's IoError, not a row.
ScenarioRow scenario_row(const Scenario& s, const Problem& problem, const TerminalCost& cost,
                         OcpSolver& solver, const ReferenceResult& reference, int repeats,
                         bool with_trajectory);

}  // namespace tcbench::detail
