#pragma once
/// \file ocp/ocp_solver.hpp
/// The finite-horizon OCP of the seed paper, problem (7):
///
///   min_{u_0..u_{N-1}}  sum_{j<N} l(x_j, u_j) + V_f(x_N)
///   s.t. x_0 = given, x_{j+1} = f(x_j, u_j), x_j in X and u_j in U for j = 0..N-1, x_N free,
///
/// by direct multiple shooting (states and inputs are both decision variables and the dynamics are
/// equality constraints). An OcpSolver owns mutable workspace: use one per thread.

#include <memory>
#include <optional>
#include <string>

#include "tcbench/linalg.hpp"
#include "tcbench/non_finite.hpp"
#include "tcbench/ocp/solve_status.hpp"
#include "tcbench/ocp/solver_settings.hpp"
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
