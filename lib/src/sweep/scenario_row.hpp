#pragma once
// One scenario from start to its results.csv record, the same in the sweep's threads and in its
// worker processes: an exception becomes an error row (a task boundary), the sweep goes on. Private.

#include <filesystem>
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

/// Runs the closed loop (`repeats` times, timing mode) and returns its row; writes its trajectory
/// to `trajectory_file` unless that is empty.
ResultRecord scenario_row(const Scenario& s, const Problem& problem, const TerminalCost& cost,
                          OcpSolver& solver, const ReferenceResult& reference, int repeats,
                          const std::filesystem::path& trajectory_file);

}  // namespace tcbench::detail
