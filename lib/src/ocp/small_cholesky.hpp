#pragma once
// Private: Cholesky factorisation and triangular solves for the tiny dense blocks of the Riccati recursion
// (nu x nu reduced Hessians, nx x nx regularised cost-to-go matrices), in place and allocation-free for
// fixed and dynamic Eigen sizes alike.

#include <Eigen/Core>

#include <algorithm>
#include <cmath>

namespace tcbench::detail {

/// Lower Cholesky factor of the symmetric matrix `a` in place (the upper triangle is left as it was).
/// False when a pivot is not positive, relative to the largest diagonal entry: the matrix is then not
/// (numerically) positive definite. NaN pivots fail too.
template <class M>
bool cholesky_in_place(M& a) {
  const Eigen::Index n = a.rows();
  double scale = 0.0;
  for (Eigen::Index j = 0; j < n; ++j) scale = std::max(scale, std::abs(a(j, j)));
  const double tiny = 1e-14 * scale;
  for (Eigen::Index j = 0; j < n; ++j) {
    double d = a(j, j);
    for (Eigen::Index k = 0; k < j; ++k) d -= a(j, k) * a(j, k);
    if (!(d > tiny)) return false;
    const double l = std::sqrt(d);
    a(j, j) = l;
    for (Eigen::Index i = j + 1; i < n; ++i) {
      double v = a(i, j);
      for (Eigen::Index k = 0; k < j; ++k) v -= a(i, k) * a(j, k);
      a(i, j) = v / l;
    }
  }
  return true;
}

/// b <- L^{-1} b for lower-triangular L, column by column. The stage systems are tiny (nu x nu), where
/// this loop beats Eigen's blocked triangular solver for matrix right-hand sides.
template <class L, class M>
void solve_lower(const L& l, M& b) {
  const Eigen::Index n = l.rows();
  for (Eigen::Index j = 0; j < b.cols(); ++j) {
    for (Eigen::Index i = 0; i < n; ++i) {
      double v = b(i, j);
      for (Eigen::Index k = 0; k < i; ++k) v -= l(i, k) * b(k, j);
      b(i, j) = v / l(i, i);
    }
  }
}

/// b <- L^{-T} b for lower-triangular L.
template <class L, class M>
void solve_lower_transposed(const L& l, M& b) {
  const Eigen::Index n = l.rows();
  for (Eigen::Index j = 0; j < b.cols(); ++j) {
    for (Eigen::Index i = n - 1; i >= 0; --i) {
      double v = b(i, j);
      for (Eigen::Index k = i + 1; k < n; ++k) v -= l(k, i) * b(k, j);
      b(i, j) = v / l(i, i);
    }
  }
}

}  // namespace tcbench::detail
