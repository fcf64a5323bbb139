#include "sweep/scenario_row.hpp"

#include "tcbench/io/trajectory_csv.hpp"
#include "tcbench/stopwatch.hpp"
#include "tcbench/sweep/scenario_runner.hpp"

namespace tcbench::detail {

OcpSolver& ProfileSolvers::for_scenario(const Scenario& s) {
  auto& slot = solvers_[s.solver_profile];
  if (!slot) slot = make_ocp_solver(s.solver);
  return *slot;
}

ResultRecord error_record(const Scenario& s, std::string message, double wall_s) {
  ResultRecord r = scenario_record(s);
  r.message = std::move(message);
  r.scenario_wall_s = wall_s;
  return r;
}

ScenarioRow scenario_row(const Scenario& s, const Problem& problem, const TerminalCost& cost,
                         OcpSolver& solver, const ReferenceResult& reference, int repeats,
                         bool with_trajectory) {
  const Stopwatch watch;
  try {
    ScenarioOutcome out = run_scenario(s, problem, cost, solver, reference, ScenarioRunOptions{repeats});
    ScenarioRow row{std::move(out.record), {}};
    if (with_trajectory) row.trajectory_csv = trajectory_csv(out.loop, TrajectoryColumns::kStatesAndInputs);
    return row;
  } catch (const std::exception& e) {
    return {error_record(s, e.what(), watch.wall_s()), {}};
  }
}

}  // namespace tcbench::detail
