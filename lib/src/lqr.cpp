#include "tcbench/lqr.hpp"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>

#include "tcbench/error.hpp"

namespace tcbench {

LqrSolution solve_dare(const Matrix& A, const Matrix& B, const Matrix& Q, const Matrix& R) {
  const auto n = A.rows();
  if (A.cols() != n || B.rows() != n || Q.rows() != n || Q.cols() != n || R.rows() != B.cols() ||
      R.cols() != B.cols()) {
    throw Error("solve_dare: inconsistent dimensions");
  }
  // Structured doubling: A_{k+1} = A_k (I + G_k H_k)^{-1} A_k,
  // G_{k+1} = G_k + A_k (I + G_k H_k)^{-1} G_k A_k', H_{k+1} = H_k + A_k' H_k (I + G_k H_k)^{-1} A_k,
  // with H_k -> P quadratically (Chu, Fan, Lin 2005).
  Matrix Ak = A;
  Matrix G = B * R.ldlt().solve(B.transpose());
  Matrix H = Q;
  const Matrix I = Matrix::Identity(n, n);
  bool converged = false;
  for (int k = 0; k < 100; ++k) {
    Eigen::PartialPivLU<Matrix> W(I + G * H);
    const Matrix WA = W.solve(Ak);
    const Matrix WG = W.solve(G);
    const Matrix H_next = H + Ak.transpose() * H * WA;
    G = G + Ak * WG * Ak.transpose();
    Ak = Ak * WA;
    const double change = (H_next - H).norm();
    H = 0.5 * (H_next + H_next.transpose());
    if (!H.allFinite()) break;
    if (change <= 1e-14 * (1.0 + H.norm())) {
      converged = true;
      break;
    }
  }
  if (!converged)
    throw Error("solve_dare: the doubling iteration did not converge ((A,B) not stabilisable?)");

  LqrSolution out;
  out.P = H;
  const Matrix S = R + B.transpose() * H * B;
  out.K = -S.ldlt().solve(B.transpose() * H * A);
  const Matrix residual =
      Q + A.transpose() * H * A - A.transpose() * H * B * S.ldlt().solve(B.transpose() * H * A) - H;
  out.residual = residual.norm();
  out.closed_loop_spectral_radius = (A + B * out.K).eigenvalues().cwiseAbs().maxCoeff();
  if (!(out.closed_loop_spectral_radius < 1.0)) {
    throw Error(fmt::format("solve_dare: closed loop not stable (spectral radius {:.6g})",
                            out.closed_loop_spectral_radius));
  }
  return out;
}

std::pair<Matrix, Matrix> linearize_at_origin(const System& system) {
  const int nx = system.nx(), nu = system.nu();
  Vector xn(nx);
  Matrix A(nx, nx), B(nx, nu);
  system.linearize(Vector::Zero(nx), Vector::Zero(nu), xn, A, B);
  return {A, B};
}

LqrSolution lqr_at_origin(const Problem& problem) {
  auto [A, B] = linearize_at_origin(*problem.system);
  return solve_dare(A, B, problem.cost.Q(), problem.cost.R());
}

}  // namespace tcbench
