#pragma once
/// \file ocp/ocp_solver.hpp
/// The finite-horizon OCP of the seed paper, problem (7):
///
///   min_{u_0..u_{N-1}}  sum_{j<N} l(x_j, u_j) + V_f(x_N)
///   s.t. x_0 = given, x_{j+1} = f(x_j, u_j), x_j in X and u_j in U for j = 0..N-1, x_N free,
///
/// by direct multiple shooting (states and inputs are both decision variables and the dynamics are
/// equality constraints). An OcpSolver owns mutable workspace: use one per thread.

#include <map>
#include <memory>
#include <optional>
#include <string>

#include "tcbench/linalg.hpp"
#include "tcbench/non_finite.hpp"
#include "tcbench/ocp/ocp_backend.hpp"
#include "tcbench/ocp/solve_status.hpp"
#include "tcbench/problem.hpp"
#include "tcbench/terminal/terminal_cost.hpp"

namespace tcbench {

/// Primal-dual point in the solver's variable layout z = [u_0, x_1, u_1, x_2, ..., u_{N-1}, x_N].
struct PrimalDual {
  Vector z;        ///< primal, size N (nu + nx)
  Vector z_lower;  ///< multipliers of the lower bounds, size of z
  Vector z_upper;  ///< multipliers of the upper bounds, size of z
  Vector lambda;   ///< multipliers of the dynamics x_{j+1} = f(x_j, u_j), size N nx
};

struct OcpSolution {
  SolveStatus status = SolveStatus::kInvalidInput;
  int horizon = 0;
  double objective = 0.0;
  Matrix x;  ///< nx x (N+1), x.col(0) = x0
  Matrix u;  ///< nu x N
  PrimalDual iterate;
  int iterations = 0;
  double wall_time_s = 0.0;   ///< wall time of the whole solve, including waits for the MUMPS lock
  double cpu_time_s = 0.0;    ///< CPU time of the calling thread during the solve
  double mumps_wait_s = 0.0;  ///< wall time spent waiting for the process-wide MUMPS lock
  bool warm_started = false;
  /// The first value of f, its derivatives, l or V_f that was not finite in an evaluation of this
  /// solve, whether or not the solve recovered from it (Ipopt cuts such a step back); empty if none.
  std::optional<NonFiniteValue> non_finite;
};

/// Solver settings; validate() names the first invalid field. Every field but `backend` configures the
/// Ipopt back end; the Riccati back end uses `backend`, tol, acceptable_tol, max_iter, max_cpu_time,
/// warm_start_mu_init and warm_start_bound_push, and validate() refuses the Ipopt-only fields away from
/// their defaults (and mu_strategy "adaptive") together with it.
struct SolverSettings {
  /// Which OcpSolver make_ocp_solver builds.
  OcpBackend backend = kDefaultOcpBackend;
  double tol = 1e-8;
  double acceptable_tol = 1e-6;
  int max_iter = 500;
  double max_cpu_time = 1e6;  ///< seconds per solve
  std::string mu_strategy = "monotone";
  int print_level = 0;  ///< Ipopt's console output, 0 = silent
  /// Warm start: initial barrier parameter and bound pushes used when a warm start is given.
  double warm_start_mu_init = 1e-6;
  double warm_start_bound_push = 1e-6;
  /// Reuse Ipopt's problem structures and MUMPS's symbolic factorisation between warm-started solves
  /// of the same shape (consecutive closed-loop steps). Cold solves always start fresh, so that a
  /// solve's result never depends on what the solver object solved before it.
  bool reuse_structure = true;
  /// Iterative-refinement steps Ipopt always performs per linear solve. Ipopt's default is 1; 0 lets
  /// it refine only when the residual test asks for it, which saves one MUMPS solve per iteration.
  int min_refinement_steps = 0;
  /// MUMPS's scaling (Ipopt's mumps_scaling/mumps_permuting_scaling). Off by default: the MPC KKT
  /// systems here are well scaled, and computing the scaling is a sizeable share of each factorisation.
  bool mumps_scaling = false;
  /// Any further Ipopt option by name, its value as text, applied last (after the per-solve
  /// warm-start options), e.g. {"min_refinement_steps", "0"}. validate() checks each name and value
  /// against Ipopt's registry of options (ipopt_option_problem), so a misspelt one is an error.
  std::map<std::string, std::string> ipopt_options;

  [[nodiscard]] std::optional<std::string> validate() const;
};

class OcpSolver {
 public:
  virtual ~OcpSolver() = default;
  /// Solves from x0 with horizon N >= 1. A warm start, when given, must come from a solve of the
  /// same problem and horizon (see shift_warm_start). Numerical failures are statuses, never throws.
  virtual OcpSolution solve(const Problem& problem, const TerminalCost& terminal, const VectorView& x0,
                            int horizon, const PrimalDual* warm_start = nullptr) = 0;
};

/// A new solver of `settings.backend` with `settings` (IpoptOcpSolver or RiccatiOcpSolver). Throws
/// tcbench::Error when the settings are invalid.
std::unique_ptr<OcpSolver> make_ocp_solver(const SolverSettings& settings);

/// The previous solution shifted by one step: u_j <- u_{j+1}, x_j <- x_{j+1}, multipliers likewise;
/// the last block repeats the last input and predicts x_N = f(x_N, u_{N-1}).
PrimalDual shift_warm_start(const OcpSolution& previous, const System& system);

}  // namespace tcbench
