#pragma once
/// \file terminal/greedy_policy.hpp
/// The greedy law of a terminal cost, h(x) = argmin_u l(x, u) + V(f(x, u)), unconstrained in u
/// (theory §2, greedy law (4); the inner minimisation of AVI, theory §2.1 step 2.1, and the policy
/// improvement of PI, theory §3 step 2).
///
/// Solved by Newton's method on u with the exact derivatives
///   gradient  g = 2Ru + B' grad V(x+),
///   Hessian   H = 2R + B' HessV(x+) B + [Hessian of lambda'f]_uu with lambda = grad V(x+),
/// where x+ = f(x, u) and B = df/du(x, u). The last term (from System::lambda_hessian) vanishes for
/// control-affine models with constant input matrix such as the orbital one, and keeps the Hessian
/// exact for the others. If H is not positive definite, mu I is added (mu grows tenfold until a
/// Cholesky factorisation succeeds); the step is backtracked (Armijo) on the objective. The iteration
/// stops when ||du|| <= step_tol (1 + ||u||). Non-convergence is a status, never an exception.

#include <string_view>
#include <vector>

#include <Eigen/Cholesky>

#include "tcbench/problem.hpp"
#include "tcbench/terminal/terminal_cost.hpp"

namespace tcbench {

enum class GreedyStatus {
  kConverged,         ///< ||du|| <= step_tol (1 + ||u||)
  kMaxIterations,     ///< max_iterations Newton steps without meeting the step tolerance
  kLineSearchFailed,  ///< no step length decreased the objective (u is the best point found)
  kNonFinite,         ///< the objective or a derivative became NaN/inf (e.g. outside the model's domain)
};
std::string_view to_string(GreedyStatus status);

struct GreedySettings {
  int max_iterations = 50;
  double step_tol = 1e-12;
  /// Throws tcbench::Error naming the first invalid field.
  void validate() const;
};

struct GreedyResult {
  GreedyStatus status = GreedyStatus::kNonFinite;
  int iterations = 0;
  /// l(x, u) + V(f(x, u)) at the returned u.
  double objective = 0.0;
  [[nodiscard]] bool converged() const { return status == GreedyStatus::kConverged; }
};

/// Scratch storage of one GreedySolver call sequence; construct once per thread (allocates), reuse
/// for any number of solves of the same dimensions (solves then do not allocate).
struct GreedyWorkspace {
  GreedyWorkspace(int nx, int nu);
  Vector x_next, grad_v, qx, ru, g, du, u_trial;
  Matrix A, B, hess_v, lambda_hess, bt_hess, H, H_reg;
  Eigen::LLT<Matrix> llt;
};

class GreedySolver {
 public:
  /// Keeps references: `problem` and `V` must outlive the solver. Throws tcbench::Error on invalid
  /// settings.
  GreedySolver(const Problem& problem, const TerminalCost& V, GreedySettings settings = {});

  /// Minimises l(x, u) + V(f(x, u)) over u, starting from the value in `u` and overwriting it with the
  /// result. Throws tcbench::Error only on wrong dimensions.
  GreedyResult solve(const VectorView& x, VectorOut u, GreedyWorkspace& ws) const;

  /// The objective l(x, u) + V(f(x, u)).
  [[nodiscard]] double objective(const VectorView& x, const VectorView& u, GreedyWorkspace& ws) const;

  [[nodiscard]] const Problem& problem() const { return problem_; }
  [[nodiscard]] const TerminalCost& terminal() const { return V_; }

 private:
  // Objective with the state part x'Qx precomputed.
  double objective_with(double state_cost, const VectorView& x, const VectorView& u,
                        GreedyWorkspace& ws) const;
  // The gradient ws.g and Hessian ws.H of the objective at u; false when not finite.
  bool newton_system(const VectorView& x, const VectorView& u, GreedyWorkspace& ws) const;
  // The Newton step ws.du = -H_reg^-1 g, H regularised until positive definite; false when impossible.
  bool newton_step(GreedyWorkspace& ws) const;
  // Armijo backtracking along ws.du from u (objective J); on success u and J take the accepted point.
  bool line_search(const VectorView& x, double state_cost, VectorOut u, double& J, GreedyWorkspace& ws) const;

  const Problem& problem_;
  const TerminalCost& V_;
  GreedySettings settings_;
};

/// The greedy law at many states: columns of `states` (nx x M). Samples are solved in parallel with
/// TBB, each writing only its own slot, so the result does not depend on the thread count.
struct GreedyBatch {
  Matrix u;                          ///< nu x M
  Vector objective;                  ///< size M: l(x, h(x)) + V(f(x, h(x)))
  std::vector<GreedyStatus> status;  ///< size M
  int failures = 0;                  ///< samples whose status is not kConverged
  int max_iterations_used = 0;
};

/// `warm_start` (nu x M) gives the initial u per sample; nullptr starts from u = 0.
GreedyBatch solve_greedy_batch(const Problem& problem, const TerminalCost& V, const Matrix& states,
                               const Matrix* warm_start = nullptr, const GreedySettings& settings = {});

}  // namespace tcbench
