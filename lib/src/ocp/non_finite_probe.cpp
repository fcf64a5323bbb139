#include "ocp/non_finite_probe.hpp"

namespace tcbench::detail {

std::optional<NonFiniteValue> first_non_finite_in_ocp(const Problem& problem, const TerminalCost& terminal,
                                                      int horizon,
                                                      const std::function<OcpPoint(int)>& point_of,
                                                      ModelFunctions which) {
  if ((which & kModelFunctions) != 0) {
    for (int k = 0; k < horizon; ++k) {
      const OcpPoint p = point_of(k);
      const Vector lambda = p.lambda.size() > 0 ? p.lambda : Vector::Zero(problem.nx());
      if (auto v = first_non_finite_at(problem, p.x, p.u, lambda, which & kModelFunctions)) return v;
    }
  }
  if ((which & kTerminalFunctions) == 0) return std::nullopt;
  return first_non_finite_of_terminal(terminal, point_of(horizon).x, which & kTerminalFunctions);
}

}  // namespace tcbench::detail
