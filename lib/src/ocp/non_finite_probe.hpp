#pragma once
// Private: where in problem (7) an OCP back end's evaluation met a value that is not finite
// (tcbench/non_finite.hpp). A back end calls this only after one of its finiteness tests failed, so
// that a solve whose values are all finite spends nothing on it.

#include <functional>
#include <optional>

#include "tcbench/non_finite.hpp"

namespace tcbench::detail {

/// The point of stage k of problem (7) at the current iterate: x_k, u_k and, for the Hessian,
/// lambda_k (k < N); for k = N only x (x_N, where V_f is evaluated).
struct OcpPoint {
  Vector x, u, lambda;
};

/// The first non-finite value among `which`: stage by stage from k = 0 to N - 1 (f, its derivatives,
/// l at (x_k, u_k)), then V_f and its derivatives at x_N; nothing when the evaluation that failed
/// does not fail again function by function (a sum that overflowed, say).
std::optional<NonFiniteValue> first_non_finite_in_ocp(const Problem& problem, const TerminalCost& terminal,
                                                      int horizon,
                                                      const std::function<OcpPoint(int)>& point_of,
                                                      ModelFunctions which);

}  // namespace tcbench::detail
