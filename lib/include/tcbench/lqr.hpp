#pragma once
/// \file lqr.hpp
/// Discrete algebraic Riccati equation and the LQR law of a linearisation.

#include "tcbench/linalg.hpp"
#include "tcbench/problem.hpp"

namespace tcbench {

/// Solution of P = Q + A'PA - A'PB (R + B'PB)^{-1} B'PA with the stabilising gain K, u = Kx,
/// K = -(R + B'PB)^{-1} B'PA (note the sign: the law is u = Kx, not u = -Kx).
struct LqrSolution {
  Matrix P;
  Matrix K;
  /// max |eig(A + BK)|.
  double closed_loop_spectral_radius = 0.0;
  /// Residual norm of the Riccati equation at P (Frobenius), for diagnostics.
  double residual = 0.0;
};

/// Solves the DARE by the structured doubling algorithm (quadratically convergent, no inverse of A
/// needed). Throws tcbench::Error when (A, B) is not stabilisable or the iteration does not converge.
LqrSolution solve_dare(const Matrix& A, const Matrix& B, const Matrix& Q, const Matrix& R);

/// Jacobians of the problem's dynamics at the origin, (A, B).
std::pair<Matrix, Matrix> linearize_at_origin(const System& system);

/// LQR of the problem's linearisation at the origin.
LqrSolution lqr_at_origin(const Problem& problem);

}  // namespace tcbench
