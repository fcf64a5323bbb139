#pragma once
// Private: problem (7) as the interior-point method sees it, in the Ipopt back end's flat layout
// z = [u_0, x_1, u_1, x_2, ..., u_{N-1}, x_N] (n = N (nx + nu)) with constraints
// g_k = f(x_k, u_k) - x_{k+1} (m = N nx): function values, first and second derivatives, and the solve of
// the condensed KKT system by a Riccati sweep. The interior-point code never sees stages; this interface
// is the seam between the two (a handful of virtual calls per iteration, none per stage).

#include <memory>
#include <optional>

#include "tcbench/linalg.hpp"
#include "tcbench/non_finite.hpp"
#include "tcbench/problem.hpp"
#include "tcbench/terminal/terminal_cost.hpp"

namespace tcbench::detail {

class OcpStructure {
 public:
  virtual ~OcpStructure() = default;

  [[nodiscard]] virtual int num_variables() const = 0;
  [[nodiscard]] virtual int num_constraints() const = 0;

  /// The problem of the next evaluations; the references must outlive them. Does not allocate.
  virtual void bind(const Problem& problem, const TerminalCost& terminal, const VectorView& x0) = 0;
  /// The barrier parameter of the coming evaluations. True when the objective depends on it (the
  /// restoration problem's proximity term), so that the caller must evaluate it again.
  virtual bool set_barrier_parameter(double /*mu*/) { return false; }

  /// g(z) and the (unscaled) objective; false when either is not finite.
  virtual bool values(const Vector& z, Vector& g, double& objective) = 0;
  /// values() plus the objective's gradient, and the constraint Jacobian at z, which is kept for
  /// jacobian_transpose_times() and the next factorisations. False when anything is not finite.
  virtual bool first_order(const Vector& z, Vector& g, double& objective, Vector& gradient) = 0;
  /// out = J' y with the Jacobian of the last first_order() call.
  virtual void jacobian_transpose_times(const Vector& y, Vector& out) const = 0;
  /// Keeps W = objective_factor * Hessian(objective) + sum_k lambda_k' Hessian(g_k) at z (the Hessian of
  /// the scaled Lagrangian) for the next factorisations. False when it is not finite.
  virtual bool hessian(const Vector& z, const Vector& lambda, double objective_factor) = 0;

  /// Factorises the condensed KKT matrix [H J'; J -D] with H = W + diag(sigma) + delta_w I (or, with
  /// identity_hessian, H = I) and D = diag(*dual_regularization) (nullptr: D = 0; the restoration phase
  /// eliminates its slacks into D > 0) by the backward Riccati recursion. False when a stage's reduced
  /// Hessian is not positive definite: then the KKT matrix does not have the inertia (n, m, 0), and the
  /// interior-point method must raise delta_w.
  virtual bool factor(const Vector& sigma, double delta_w, bool identity_hessian,
                      const Vector* dual_regularization) = 0;
  /// With the last successful factorisation: the solution of
  ///   H dz + J' lambda_plus = -gradient,  J dz - D lambda_plus = -g.
  virtual void solve(const Vector& gradient, const Vector& g, Vector& dz, Vector& lambda_plus) = 0;
  /// With the matrices of the last factorisation, but without D: out_z = H dz + J' lambda, out_g = J dz.
  /// For the residuals of iterative refinement.
  virtual void multiply(const Vector& dz, const Vector& lambda, Vector& out_z, Vector& out_g) const = 0;

  /// The first non-finite value of f, its derivatives, l or V_f that an evaluation met since bind()
  /// (tcbench/non_finite.hpp), looked for when values(), first_order() or hessian() returned false.
  [[nodiscard]] const std::optional<NonFiniteValue>& non_finite() const { return non_finite_; }

 protected:
  std::optional<NonFiniteValue> non_finite_;
};

/// A structure for this shape, with fixed-size stage matrices for the shapes of the catalog systems
/// (nx, nu) in {(1, 1), (2, 1), (4, 2)} and dynamic ones otherwise. Allocates all its workspace here.
std::unique_ptr<OcpStructure> make_ocp_structure(int nx, int nu, int horizon);

}  // namespace tcbench::detail
