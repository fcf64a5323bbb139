#include "sweep/scenario_row.hpp"

#include "tcbench/io/file_text.hpp"
#include "tcbench/io/trajectory_csv.hpp"
#include "tcbench/stopwatch.hpp"
#include "tcbench/sweep/scenario_runner.hpp"

namespace tcbench::detail {

ResultRecord error_record(const Scenario& s, std::string message, double wall_s) {
  ResultRecord r = scenario_record(s);
  r.message = std::move(message);
  r.scenario_wall_s = wall_s;
  return r;
}

ResultRecord scenario_row(const Scenario& s, const Problem& problem, const TerminalCost& cost,
                          OcpSolver& solver, const ReferenceResult& reference, int repeats,
                          const std::filesystem::path& trajectory_file) {
  const Stopwatch watch;
  try {
    ScenarioOutcome out = run_scenario(s, problem, cost, solver, reference, ScenarioRunOptions{repeats});
    if (!trajectory_file.empty()) {
      write_file_text(trajectory_file, trajectory_csv(out.loop, TrajectoryColumns::kStatesAndInputs));
    }
    return std::move(out.record);
  } catch (const std::exception& e) {
    return error_record(s, e.what(), watch.wall_s());
  }
}

}  // namespace tcbench::detail
