#pragma once
/// \file sweep/scenario_runner.hpp
/// One scenario from start to row: the closed loop of a trained terminal cost from one initial
/// state, its comparison with the reference cost V_inf, and the results.csv record that reports
/// both. `tcbench run` (every scenario of a suite) and `tcbench simulate` (one, from the command line)
/// both go through run_scenario, so a row of a sweep and the output of simulate for the same scenario
/// agree field for field, timings aside.

#include <optional>
#include <string>

#include "tcbench/closed_loop.hpp"
#include "tcbench/io/results_schema.hpp"
#include "tcbench/reference.hpp"
#include "tcbench/suite/scenario.hpp"
#include "tcbench/terminal/terminal_cost.hpp"

namespace tcbench {

struct ScenarioRunOptions {
  /// Timing mode: the closed loop runs this many times (results are identical across repeats) and
  /// the solve-time columns are the medians over the repeats.
  int repeats = 1;
};

/// What one scenario produced: its results.csv record and the closed loop it describes (of the
/// last repeat).
struct ScenarioOutcome {
  ResultRecord record;
  ClosedLoopResult loop;
};

/// The record of a scenario with only what identifies it filled in (id, labels, horizon, x0,
/// steps) and status `error`: the row of a scenario that could not run, once `message` says why.
ResultRecord scenario_record(const Scenario& scenario);

/// closed-loop cost / V_inf when the reference solve is usable and V_inf > 0, else NaN.
double cost_ratio(double closed_loop_cost, const ReferenceResult& reference);

/// Runs the scenario's closed loop on `problem` with `terminal` and `solver` (a closed loop starts
/// with a cold solve, so nothing the solver solved before leaks into it) and fills the record with
/// the loop's outcome, `reference` and the solve-time summary. scenario_wall_s is the wall time of
/// the whole call. Numerical trouble is a status in the record; configuration errors throw.
ScenarioOutcome run_scenario(const Scenario& scenario, const Problem& problem, const TerminalCost& terminal,
                             OcpSolver& solver, const ReferenceResult& reference,
                             const ScenarioRunOptions& options = {});

}  // namespace tcbench
