// tcbench simulate: one closed loop from one initial state, with its reference cost V_inf.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <nlohmann/json.hpp>

#include <cmath>

#include "cli_common.hpp"
#include "io/json_number.hpp"
#include "plural.hpp"
#include "tcbench/closed_loop.hpp"
#include "tcbench/error.hpp"
#include "tcbench/io/file_text.hpp"
#include "tcbench/io/trajectory_csv.hpp"
#include "tcbench/ocp/ipopt_solver.hpp"
#include "tcbench/reference.hpp"
#include "tcbench/sweep/scenario_runner.hpp"
#include "tcbench/systems/catalog.hpp"
#include "terminal_file_args.hpp"

namespace tcbench::cli {
namespace {

struct SimulateArgs : ProblemArgs {
  int horizon = 0;
  std::string x0;
  int steps = 150;
  bool json = false;
  double convergence_tol = 1e-3;
  int reference_horizon = 300;
  bool no_warm_start = false;
  std::string backend{to_string(kDefaultOcpBackend)};
  std::vector<std::string> ipopt_options;
  std::string terminal_file;  ///< --terminal-file: the trained cost instead of training
  std::string trajectory;     ///< --trajectory: the closed loop as CSV
};

std::vector<double> to_std(const Vector& v) { return {v.data(), v.data() + v.size()}; }

// Names the first component outside X as results.csv names its column (x1, x2, ...).
void check_inside_state_box(const Vector& x0, const Box& X) {
  for (Eigen::Index i = 0; i < x0.size(); ++i) {
    if (x0[i] >= X.lower[i] && x0[i] <= X.upper[i]) continue;
    throw UsageError(fmt::format("--x0 [{}] is outside the state box X: x{} = {} must lie in [{}, {}]",
                                 fmt::join(to_std(x0), ","), i + 1, x0[i], X.lower[i], X.upper[i]));
  }
}

// The scenario the command line describes, as a suite would expand it.
Scenario simulated_scenario(const SimulateArgs& a, const Problem& problem, const Vector& x0,
                            const SolverSettings& solver, const ClosedLoopSettings& loop,
                            const ReferenceSettings& reference) {
  Scenario s;
  s.system_label = s.system_name = a.system;
  for (const auto& p : problem.system->parameters()) s.system_params[p.name] = p.value;
  s.terminal_label = s.terminal_name = a.terminal;
  s.terminal_options = a.options();
  s.horizon = a.horizon;
  s.solver_profile = "default";
  s.solver = solver;
  s.x0 = x0;
  s.closed_loop = loop;
  s.reference = reference;
  return s;
}

nlohmann::json outcome_json(const SimulateArgs& a, const ResultRecord& r, const TrainedTerminal& trained,
                            const ClosedLoopSettings& loop) {
  nlohmann::json j;
  j["system"] = a.system;
  j["terminal"] = a.terminal;
  j["horizon"] = a.horizon;
  j["steps"] = a.steps;
  j["steps_run"] = r.steps_run;
  j["message"] = r.message;
  j["x0"] = r.x0;
  j["closed_loop_cost"] = r.closed_loop_cost;
  j["v_inf"] = json_number_or_null(r.v_inf);
  j["v_inf_status"] = r.v_inf_status;
  j["cost_ratio"] = json_number_or_null(r.cost_ratio);
  j["converged"] = r.converged;
  j["slow"] = r.slow;
  j["more_steps"] = r.more_steps ? nlohmann::json(*r.more_steps) : nlohmann::json(nullptr);
  j["status"] = std::string(to_string(r.status));
  j["first_converged_step"] =
      r.first_converged_step ? nlohmann::json(*r.first_converged_step) : nlohmann::json(nullptr);
  j["final_state_norm"] = r.final_state_norm;
  j["max_constraint_violation"] = r.max_constraint_violation;
  j["solver_failures"] = r.solver_failures.value_or(0);
  j["solve_time_median_s"] = r.solve_time_median_s;
  j["solve_time_p95_s"] = r.solve_time_p95_s;
  j["solve_cpu_median_s"] = r.solve_cpu_median_s;
  j["ipopt_iterations_median"] = r.ipopt_iterations_median;
  j["offline_time_s"] = trained.offline_time_s;
  j["convergence_tol"] = a.convergence_tol;
  j["reference_horizon"] = a.reference_horizon;
  j["warm_start"] = loop.warm_start;
  j["backend"] = r.backend;
  return j;
}

void print_outcome(const SimulateArgs& a, const ResultRecord& r) {
  fmt::print("{} with terminal '{}' at N = {} from x0 = [{}], {} steps\n", a.system, a.terminal, a.horizon,
             fmt::join(r.x0, ", "), a.steps);
  fmt::print("  status            {}\n", to_string(r.status));
  if (!r.message.empty()) fmt::print("  why               {}\n", r.message);
  // Told apart from a loop that stalls: this one would converge with more steps (docs/metrics.md).
  if (r.slow) {
    fmt::print("  slow              still falling geometrically: about {} more steps to the tolerance\n",
               r.more_steps.value_or(0));
  }
  fmt::print("  steps run         {} of {}\n", r.steps_run, r.steps);
  fmt::print("  OCP back end      {}\n", r.backend);
  fmt::print("  closed-loop cost  {:.6f}\n", r.closed_loop_cost);
  if (std::isfinite(r.v_inf)) {
    fmt::print("  V_inf (N={})     {:.6f}\n", a.reference_horizon, r.v_inf);
    // A loop that did not converge has not paid its full cost: a ratio would mislead.
    if (r.converged) {
      fmt::print("  cost ratio        {:.6f}\n", r.cost_ratio);
    } else {
      fmt::print("  cost ratio        none (the loop did not converge)\n");
    }
  } else {
    fmt::print("  V_inf             unavailable (reference solve: {})\n", r.v_inf_status);
  }
  fmt::print("  first ||x||<{:g}   {}\n", a.convergence_tol,
             r.first_converged_step ? fmt::format("step {}", *r.first_converged_step) : "never");
  fmt::print("  final ||x||       {:.3e}\n", r.final_state_norm);
  fmt::print("  max violation     {:.3e}\n", r.max_constraint_violation);
  fmt::print("  solver failures   {}\n", r.solver_failures.value_or(0));
  fmt::print(
      "  solve time        median {:.3f} ms, p95 {:.3f} ms (wall); median {:.3f} ms CPU; {} iterations "
      "median\n",
      1e3 * r.solve_time_median_s, 1e3 * r.solve_time_p95_s, 1e3 * r.solve_cpu_median_s,
      r.ipopt_iterations_median);
}

// --backend and --ipopt as solver settings; a usage error names the flag.
SolverSettings simulate_solver_settings(const SimulateArgs& a) {
  SolverSettings s;
  s.backend = parse_backend_flag(a.backend);
  for (const auto& [k, v] : parse_key_values(a.ipopt_options, "--ipopt")) {
    if (auto problem_text = ipopt_option_problem(k, v)) throw UsageError("--ipopt: " + *problem_text);
    s.ipopt_options[k] = v;
  }
  if (s.backend != OcpBackend::kIpopt && !s.ipopt_options.empty()) {
    throw UsageError(fmt::format("--ipopt sets Ipopt options, which --backend {} does not use", a.backend));
  }
  return s;
}

int run_simulate(const SimulateArgs& a) {
  const Problem problem = a.problem();
  const auto strategy = make_strategy(a.terminal, a.options());
  if (a.horizon < 1) throw UsageError(fmt::format("--horizon must be >= 1, got {}", a.horizon));
  if (a.steps < 1) throw UsageError(fmt::format("--steps must be >= 1, got {}", a.steps));
  if (a.reference_horizon < 1) {
    throw UsageError(fmt::format("--reference-horizon must be >= 1, got {}", a.reference_horizon));
  }
  const Vector x0 = parse_vector(a.x0, "--x0");
  if (x0.size() != problem.nx()) {
    throw UsageError(fmt::format("--x0 has {}, system '{}' has {}", counted(x0.size(), "entry", "entries"),
                                 a.system, counted(problem.nx(), "state", "states")));
  }
  check_inside_state_box(x0, problem.system->state_box());
  ClosedLoopSettings loop;
  loop.steps = a.steps;
  loop.convergence_tol = a.convergence_tol;
  loop.warm_start = !a.no_warm_start;
  if (auto msg = loop.validate()) throw UsageError(*msg);
  if (!a.trajectory.empty()) check_writable(a.trajectory, "--trajectory");

  // Checked before training, which can take seconds.
  const SolverSettings solver_settings = simulate_solver_settings(a);
  ReferenceSettings reference;
  reference.horizon = a.reference_horizon;
  const Scenario scenario = simulated_scenario(a, problem, x0, solver_settings, loop, reference);
  const auto owned_solver = make_ocp_solver(scenario.solver);
  OcpSolver& solver = *owned_solver;
  const TrainedTerminal trained =
      a.terminal_file.empty() ? strategy->train(problem) : load_terminal_file(a, a.terminal_file, problem);
  const ReferenceResult ref = infinite_horizon_cost(problem, solver, x0, scenario.reference);
  const ScenarioOutcome out = run_scenario(scenario, problem, *trained.cost, solver, ref);
  if (!a.trajectory.empty())
    write_file_text(a.trajectory, trajectory_csv(out.loop, TrajectoryColumns::kWithSolves));
  if (a.json) {
    fmt::print("{}\n", outcome_json(a, out.record, trained, loop).dump(2));
  } else {
    print_outcome(a, out.record);
  }
  return kExitOk;
}

}  // namespace

Runner add_simulate_command(CLI::App& app) {
  auto args = std::make_shared<SimulateArgs>();
  auto* cmd = app.add_subcommand("simulate", "Run one receding-horizon closed loop and compare with V_inf");
  add_problem_options(*cmd, *args);
  cmd->add_option("--horizon,-N", args->horizon, "Prediction horizon N >= 1")->required();
  cmd->add_option("--x0", args->x0, "Initial state, comma-separated, inside X")->required();
  cmd->add_option("--steps,-K", args->steps, "Closed-loop steps")->capture_default_str();
  cmd->add_flag("--json", args->json, "Print one JSON object");
  cmd->add_option("--convergence-tol", args->convergence_tol, "Converged once ||x|| < this")
      ->capture_default_str();
  cmd->add_option("--reference-horizon", args->reference_horizon, "Horizon of the V_inf solve")
      ->capture_default_str();
  cmd->add_flag("--no-warm-start", args->no_warm_start, "Solve every step from a cold start");
  cmd->add_option("--backend", args->backend, "OCP back end: ipopt or riccati")->capture_default_str();
  cmd->add_option("--ipopt", args->ipopt_options,
                  "Ipopt option key=value for the closed-loop solves (repeatable)");
  cmd->get_option("--terminal")->required(false);
  cmd->add_option(
      "--terminal-file", args->terminal_file,
      "Use the trained cost in this file (tcbench train --save) instead of --terminal and training");
  cmd->add_option(
      "--trajectory", args->trajectory,
      "Write the closed loop to this CSV file: k, x, u, stage cost, solve status, iterations, solve time");
  // The file names its system: --system is needed only without one (and must agree with it).
  cmd->get_option("--system")->required(false);
  return [args] {
    if (!args->terminal_file.empty()) take_terminal_from_file(*args, args->terminal_file);
    if (args->system.empty()) throw UsageError("--system or --terminal-file is required");
    if (args->terminal.empty()) throw UsageError("--terminal or --terminal-file is required");
    return run_simulate(*args);
  };
}

}  // namespace tcbench::cli
