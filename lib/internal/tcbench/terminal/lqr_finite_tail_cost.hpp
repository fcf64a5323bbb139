#pragma once
/// \file terminal/lqr_finite_tail_cost.hpp
/// The Koehler & Allgower (2021) finite-tail terminal cost of strategy "lqr-tail" (theory §4.1) [R]:
///   V_f(x) = sum_{k<M} l(xi_k, K xi_k),  xi_0 = x,  xi_{k+1} = f(xi_k, K xi_k)
/// on the NONLINEAR model, K the LQR gain of the linearisation at the origin (tcbench/lqr.hpp, u = Kx).
/// The tail itself is not constrained (theory §9 item 4: whether Koehler & Allgower constrain it is
/// not known; the stability argument of theory §4.3 only needs (x_N, K x_N) in D).

#include <memory>
#include <string>

#include "tcbench/linalg.hpp"
#include "tcbench/stage_cost.hpp"
#include "tcbench/system.hpp"
#include "tcbench/terminal/terminal_cost.hpp"

namespace tcbench {

/// V_f(x) = sum_{k<M} l(xi_k, K xi_k) with the closed loop xi_{k+1} = g(xi_k) := f(xi_k, K xi_k) of the
/// nonlinear model (theory §4.1), with exact gradient and Hessian.
///
/// Derivatives [D]. Let W = Q + K'RK (so l(xi, K xi) = xi'W xi), T = [I; K] (so z_k = (xi_k, K xi_k) =
/// T xi_k), G_k = A_k + B_k K the closed-loop Jacobian at z_k (A_k, B_k from System::linearize), and
/// S_k = d xi_k / dx = G_{k-1} ... G_0 the forward sensitivities. With the costate of the tail
///   p_M = 0,  p_k = 2 W xi_k + G_k' p_{k+1}   (p_k = gradient of sum_{j>=k} l(xi_j, K xi_j) w.r.t. xi_k)
/// the gradient is grad V_f(x) = p_0 = sum_k S_k' 2 W xi_k, and the Hessian is the second-order adjoint
///   Hess V_f(x) = sum_{k<M} S_k' [ 2W + T' H(z_k; p_{k+1}) T ] S_k,
/// where H(z; lambda) = System::lambda_hessian at z = (xi_k, K xi_k) with lambda = p_{k+1}: differentiating
/// p_k = 2W xi_k + G_k(xi_k)' p_{k+1}(xi_{k+1}) once more in xi_k gives the recursion
///   Hess_k = 2W + T' H(z_k; p_{k+1}) T + G_k' Hess_{k+1} G_k,   Hess_M = 0,
/// (the middle term is the derivative of G_k(xi)' with p_{k+1} frozen: d/dxi [g(xi)' p] = T' H T because
/// z = T xi is linear in xi), whose unrolling is the sum above. The implementation runs this recursion
/// backwards together with the costate (one forward rollout storing xi_k and G_k, one backward sweep),
/// which equals the S_k-sum without forming the S_k. Cost per evaluation: value M - 1 steps of f;
/// gradient M - 1 linearisations; Hessian M - 1 linearisations and M - 1 lambda-Hessians.
/// Outside the region where the unconstrained K-loop of the model converges, the rollout may grow without
/// bound and the value becomes huge or NaN (e.g. chen-allgower from |x_i| ~ 0.4). Ipopt cuts back a
/// line-search step whose trial value is not finite, and a non-finite value at the starting point ends
/// the solve with SolveStatus::kInvalidNumberDetected.
///
/// Thread safety and allocation: the object is immutable and shared by many threads at once. Scratch
/// storage (the stored rollout xi_0..xi_{M-1}, the Jacobians G_k, two costate vectors and a few small
/// matrices) lives in one thread_local buffer per thread (a std::vector<double> that only ever grows,
/// viewed through Eigen::Map). It is sized on a thread's first evaluation (the only allocation) and
/// reused by every later evaluation on that thread, also across different LqrFiniteTailCost objects
/// (it grows to the largest nx, nu, M seen). Evaluations do not nest, so one buffer per thread
/// suffices.
class LqrFiniteTailCost final : public TerminalCost {
 public:
  /// Throws tcbench::Error on inconsistent dimensions (K must be nu x nx) or tail < 1.
  LqrFiniteTailCost(std::shared_ptr<const System> system, StageCost cost, Matrix K, int tail);

  [[nodiscard]] double value(const VectorView& x) const override;
  void gradient(const VectorView& x, VectorOut g) const override;
  void hessian(const VectorView& x, MatrixOut H) const override;
  [[nodiscard]] std::string describe() const override;

  [[nodiscard]] int tail() const { return tail_; }
  [[nodiscard]] const Matrix& K() const { return K_; }
  /// W = Q + K'RK, the closed-loop stage-cost matrix.
  [[nodiscard]] const Matrix& W() const { return W_; }

 private:
  std::shared_ptr<const System> system_;
  StageCost cost_;
  Matrix K_;
  Matrix W_;
  Matrix T_;  // [I; K], (nx + nu) x nx
  int tail_;
};

}  // namespace tcbench
