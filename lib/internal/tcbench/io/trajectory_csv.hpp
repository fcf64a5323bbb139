#pragma once
/// \file io/trajectory_csv.hpp
/// A closed loop as a table, one line per step k = 0..K: k, x1..xn, u1..um, stage_cost (the inputs
/// and the stage cost are empty on the last line, x(K) has none). A sweep writes it as
/// trajectories/<scenario_id>.csv; `tcbench simulate --trajectory` adds the step's solve: its
/// status, iterations and wall time (docs/metrics.md).

#include <string>

#include "tcbench/closed_loop.hpp"

namespace tcbench {

enum class TrajectoryColumns {
  kStatesAndInputs,  ///< k, x.., u.., stage_cost
  kWithSolves,       ///< and solve_status, iterations, solve_time_s
};

std::string trajectory_csv(const ClosedLoopResult& loop, TrajectoryColumns columns);

}  // namespace tcbench
