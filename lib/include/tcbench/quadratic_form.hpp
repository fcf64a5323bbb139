#pragma once
/// \file quadratic_form.hpp
/// x'Px without a heap temporary. `x.dot(P * x)` evaluates P x into a heap-allocated vector on every
/// call, which the OCP callbacks (stage and terminal costs, every iteration) must not do.

#include "tcbench/linalg.hpp"

namespace tcbench {

/// x'Px for a square P of x's size. P x goes through the same matrix-vector kernel as in
/// `x.dot(P * x)`, so the result is the same to the last bit, but into stack storage for sizes up to
/// kQuadraticFormStackSize (every catalog system); larger sizes fall back to the heap temporary.
inline constexpr int kQuadraticFormStackSize = 16;

[[nodiscard]] inline double quadratic_form(const Matrix& P, const VectorView& x) {
  if (x.size() > kQuadraticFormStackSize) return x.dot(P * x);
  Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kQuadraticFormStackSize, 1> px(x.size());
  px.noalias() = P * x;
  return x.dot(px);
}

}  // namespace tcbench
