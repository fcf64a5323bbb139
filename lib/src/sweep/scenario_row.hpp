#pragma once
// One scenario from start to its results.csv record, the same in the sweep's threads and in its
// worker processes: an exception becomes an error row (a task boundary), the sweep goes on. Private.

#include <string>

#include "tcbench/io/results_schema.hpp"
#include "tcbench/ocp/ocp_solver.hpp"
#include "tcbench/problem.hpp"
#include "tcbench/reference.hpp"
#include "tcbench/suite/scenario.hpp"
#include "tcbench/terminal/terminal_cost.hpp"

namespace tcbench::detail {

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
