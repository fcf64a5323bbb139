#include "tcbench/reference.hpp"

#include <fmt/format.h>

#include "tcbench/error.hpp"
#include "tcbench/lqr.hpp"

namespace tcbench {

std::optional<std::string> ReferenceSettings::validate() const {
  if (horizon < 1) return fmt::format("reference horizon must be >= 1, got {}", horizon);
  return std::nullopt;
}

ReferenceResult infinite_horizon_cost(const Problem& problem, OcpSolver& solver, const VectorView& x0,
                                      const ReferenceSettings& settings) {
  if (auto msg = settings.validate()) throw Error(*msg);
  const QuadraticTerminalCost tail(lqr_at_origin(problem).P);
  const OcpSolution sol = solver.solve(problem, tail, x0, settings.horizon);
  ReferenceResult r;
  r.status = sol.status;
  r.iterations = sol.iterations;
  r.wall_time_s = sol.wall_time_s;
  if (!is_usable(sol.status) && sol.non_finite) r.non_finite = describe(*sol.non_finite);
  if (sol.x.cols() > 0) {
    r.v_inf = sol.objective;
    r.terminal_state_norm = sol.x.col(sol.x.cols() - 1).norm();
  }
  return r;
}

}  // namespace tcbench
