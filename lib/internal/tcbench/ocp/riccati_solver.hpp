#pragma once
/// \file ocp/riccati_solver.hpp
/// Structure-exploiting back end of OcpSolver: a primal-dual interior-point method for problem (7)
/// whose Newton systems are solved by one Riccati sweep over the stages.
///
/// The NLP is exactly the one IpoptOcpSolver solves (direct multiple shooting, variables
/// z = [u_0, x_1, u_1, ..., u_{N-1}, x_N], constraints g_k = f(x_k, u_k) - x_{k+1} = 0, boxes on every u_k
/// and on x_1..x_{N-1}, x_N free), and the method follows Ipopt's (Wächter & Biegler 2006): log-barrier
/// subproblems with the monotone barrier update, exact Hessian of the Lagrangian, inertia correction,
/// fraction to the boundary, filter line search with second-order corrections and the feasibility
/// restoration phase, gradient-based objective scaling and termination on the scaled KKT error, with
/// Ipopt 3.11's default constants. (Not carried over: Ipopt's constraint scaling, the identity on every
/// catalog system, and its watchdog.) What differs is the linear algebra: the bound multipliers are
/// eliminated and the remaining stage-wise KKT system
///
///   [W + Sigma + delta_w I   J'] [dz     ]     [grad phi_mu]
///   [J                       0 ] [lambda+] = - [g          ]
///
/// is an equality-constrained LQ problem in (dx_k, du_k), solved by a backward Riccati recursion and a
/// forward rollout in O(N (nx + nu)^3). A stage whose reduced Hessian R + B'PB is not positive definite
/// means the KKT matrix has the wrong inertia: delta_w is raised by Ipopt's rules and the sweep redone.
///
/// The iterate in OcpSolution uses the Ipopt back end's layout and signs (Lagrangian obj + lambda'g,
/// grad obj + J'lambda - z_lower + z_upper = 0, z_lower, z_upper >= 0, zero for infinite bounds), so that
/// shift_warm_start() works for both back ends and a warm start may come from either.
///
/// Thread safety: no shared mutable state; use one RiccatiOcpSolver per thread (it owns its workspace).
/// After the first solve of a given (nx, nu, N), solve_into() does not allocate.

#include <memory>
#include <optional>
#include <string>

#include "tcbench/ocp/ocp_solver.hpp"

namespace tcbench {

/// Tunables of the Riccati back end that SolverSettings does not cover. Defaults are Ipopt's.
struct RiccatiSettings {
  /// Bounds are relaxed by this factor times max(1, |bound|) before solving, as Ipopt's
  /// bound_relax_factor does (the solutions of both back ends then agree to the last digits).
  double bound_relax_factor = 1e-8;
  /// Second-order corrections per line search (Ipopt's max_soc).
  int max_second_order_corrections = 4;
  /// Scale the objective so that its gradient at the starting point has max-norm <= this value
  /// (Ipopt's gradient-based nlp_scaling_max_gradient); 0 disables the scaling.
  double scaling_max_gradient = 100.0;

  [[nodiscard]] std::optional<std::string> validate() const;
};

/// What the last solve did, for diagnostics and tests. Errors are those of the final iterate.
struct RiccatiSolveStats {
  SolveStatus status = SolveStatus::kInvalidInput;
  int iterations = 0;
  double objective_scaling = 1.0;     ///< s_f: the method minimises s_f * objective
  double final_mu = 0.0;              ///< barrier parameter at termination
  double kkt_error = 0.0;             ///< Ipopt's overall NLP error (scaled problem, s_d and s_c applied)
  double dual_infeasibility = 0.0;    ///< ||grad obj + J'lambda - z_L + z_U||_inf, unscaled problem
  double primal_infeasibility = 0.0;  ///< ||g||_inf
  double complementarity = 0.0;       ///< max |slack * bound multiplier|, unscaled problem
  int factorizations = 0;             ///< Riccati sweeps (factorisations), including inertia retries
  int inertia_corrections = 0;        ///< iterations that needed delta_w > 0
  double last_delta_w = 0.0;          ///< last non-zero Hessian perturbation
  int backtracks = 0;                 ///< rejected trial points, over all line searches
  int second_order_corrections = 0;   ///< accepted second-order corrections
  int restorations = 0;               ///< calls of the restoration phase
  int restoration_iterations = 0;     ///< iterations spent in it (included in `iterations`)
};

class RiccatiOcpSolver final : public OcpSolver {
 public:
  /// Uses tol, acceptable_tol, max_iter, max_cpu_time, warm_start_mu_init and warm_start_bound_push of
  /// `settings` (the other fields configure Ipopt and MUMPS and are ignored; the barrier update is always
  /// monotone). Throws tcbench::Error when either settings object is invalid.
  explicit RiccatiOcpSolver(SolverSettings settings = {}, RiccatiSettings riccati = {});
  ~RiccatiOcpSolver() override;
  RiccatiOcpSolver(const RiccatiOcpSolver&) = delete;
  RiccatiOcpSolver& operator=(const RiccatiOcpSolver&) = delete;

  OcpSolution solve(const Problem& problem, const TerminalCost& terminal, const VectorView& x0, int horizon,
                    const PrimalDual* warm_start = nullptr) override;

  /// solve() into caller-owned storage: `out`'s matrices and vectors are reused, so a repeated solve of
  /// the same shape allocates nothing. `warm_start` may alias `out.iterate`. Throws tcbench::Error only
  /// for horizon < 1, like the Ipopt back end; every numerical outcome is a status.
  void solve_into(const Problem& problem, const TerminalCost& terminal, const VectorView& x0, int horizon,
                  const PrimalDual* warm_start, OcpSolution& out);

  /// Statistics of the most recent solve on this object.
  [[nodiscard]] const RiccatiSolveStats& last_stats() const;
  [[nodiscard]] const SolverSettings& settings() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tcbench
