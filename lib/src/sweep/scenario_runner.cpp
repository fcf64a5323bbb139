#include "tcbench/sweep/scenario_runner.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "tcbench/error.hpp"
#include "tcbench/non_finite.hpp"
#include "tcbench/stopwatch.hpp"

namespace tcbench {

ResultRecord scenario_record(const Scenario& s) {
  ResultRecord r;
  r.scenario_id = s.id;
  r.system = s.system_label;
  r.terminal = s.terminal_label;
  r.strategy = s.terminal_name;
  r.solver_profile = s.solver_profile;
  r.backend = std::string(to_string(s.solver.backend));
  r.horizon = s.horizon;
  r.x0_index = s.x0_index;
  r.x0.assign(s.x0.data(), s.x0.data() + s.x0.size());
  r.steps = s.closed_loop.steps;
  r.origin = s.from_search ? kSearchOrigin : kGridOrigin;
  r.status = ScenarioStatus::kError;
  return r;
}

double cost_ratio(double closed_loop_cost, const ReferenceResult& reference) {
  if (!is_usable(reference.status) || !(reference.v_inf > 0)) return kMissingNumber;
  return closed_loop_cost / reference.v_inf;
}

namespace {

void fill_outcome(const ClosedLoopResult& loop, const ReferenceResult& reference, ResultRecord& r) {
  r.status = scenario_status(loop.status);
  r.converged = loop.converged;
  r.closed_loop_cost = loop.closed_loop_cost;
  r.v_inf = is_usable(reference.status) ? reference.v_inf : kMissingNumber;
  r.v_inf_status = std::string(to_string(reference.status));
  // A ratio of a loop that did not converge compares nothing: it is left out (the status says why).
  r.cost_ratio = loop.converged ? cost_ratio(loop.closed_loop_cost, reference) : kMissingNumber;
  r.steps_run = loop.steps_run;
  if (loop.first_converged_step >= 0) r.first_converged_step = loop.first_converged_step;
  r.final_state_norm = loop.final_state_norm;
  r.max_constraint_violation = loop.max_constraint_violation;
  r.solver_failures = loop.solver_failures;
  r.ipopt_iterations_median = summarize_solves(loop.steps).iterations_median;
  r.slow = loop.slow;
  if (loop.tail && loop.tail->decreasing) r.more_steps = loop.tail->more_steps;
}

// The loop's message, and what made the V_inf solve fail when a non-finite model value did.
std::string row_message(const ClosedLoopResult& loop, const ClosedLoopSettings& settings,
                        const ReferenceResult& reference) {
  std::string message = describe_outcome(loop, settings);
  if (reference.non_finite.empty()) return message;
  return fmt::format("{}{}V_inf solve {}: {}{}", message, message.empty() ? "" : "; ",
                     to_string(reference.status), kNonFiniteModelMarker, reference.non_finite);
}

// A terminal cost that is not finite at x0 fails the first solve of every loop from there (a cold
// start puts every state, x_N too, at x0): said up front, by function and component, rather than as
// a failed solve. Checked here, in the process that runs the loop, so that a terminal cost that
// crashes when evaluated crashes a worker, not the sweep.
void check_terminal_at_x0(const TerminalCost& terminal, const Scenario& s) {
  if (const auto bad = first_non_finite_of_terminal(terminal, s.x0)) {
    throw Error(fmt::format("{}{} (terminal '{}' at initial state {}, checked before its closed loops)",
                            kNonFiniteModelMarker, describe(*bad), s.terminal_label, s.x0_index));
  }
}

double total_mumps_wait(const ClosedLoopResult& loop) {
  double wait = 0.0;
  for (const auto& step : loop.steps) wait += step.mumps_wait_s;
  return wait;
}

}  // namespace

ScenarioOutcome run_scenario(const Scenario& scenario, const Problem& problem, const TerminalCost& terminal,
                             OcpSolver& solver, const ReferenceResult& reference,
                             const ScenarioRunOptions& options) {
  const Stopwatch watch;
  check_terminal_at_x0(terminal, scenario);
  ScenarioOutcome out{scenario_record(scenario), {}};
  const int repeats = std::max(1, options.repeats);
  std::vector<double> medians, p95s, cpus, waits;
  for (int rep = 0; rep < repeats; ++rep) {
    out.loop =
        simulate_closed_loop(problem, terminal, solver, scenario.x0, scenario.horizon, scenario.closed_loop);
    const SolveTimeSummary t = summarize_solves(out.loop.steps);
    medians.push_back(t.wall_median_s);
    p95s.push_back(t.wall_p95_s);
    cpus.push_back(t.cpu_median_s);
    waits.push_back(total_mumps_wait(out.loop));
  }
  ResultRecord& r = out.record;
  fill_outcome(out.loop, reference, r);
  r.message = row_message(out.loop, scenario.closed_loop, reference);
  r.solve_time_median_s = quantile(medians, 0.5);
  r.solve_time_p95_s = quantile(p95s, 0.5);
  r.solve_cpu_median_s = quantile(cpus, 0.5);
  r.mumps_wait_s = quantile(waits, 0.5);
  r.scenario_wall_s = watch.wall_s();
  return out;
}

}  // namespace tcbench
