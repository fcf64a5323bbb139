#include "tcbench/terminal/auto_defaults.hpp"

#include <fmt/format.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "tcbench/error.hpp"
#include "tcbench/lqr.hpp"
#include "tcbench/terminal/local_lqr_analysis.hpp"

namespace tcbench {

AutoOmega auto_omega(const Problem& problem) {
  const Matrix& Q = problem.cost.Q();
  const Eigen::LLT<Matrix> llt(Q);
  if (llt.info() != Eigen::Success)
    throw Error("omega = auto needs Q positive definite (B_eps = {x'Qx <= eps} is unbounded); set omega");
  LqrSolution lqr;
  try {
    lqr = lqr_at_origin(problem);
  } catch (const Error& e) {
    throw Error(fmt::format("omega = auto needs the LQR law of the linearisation ({}); set omega", e.what()));
  }
  const System& sys = *problem.system;
  const double eps_one = lqr_local::epsilon_one_step(Q, lqr.K, sys.state_box(), sys.input_box());
  if (!std::isfinite(eps_one))
    throw Error("omega = auto needs bounded boxes X and U (they bound B_eps); set omega");
  // The search of "lqr-tail" with its default options (kAutoOmegaProbes), so that both find one ball.
  const Matrix probes = lqr_local::unit_ellipsoid_probes(problem.cost, lqr.K, kAutoOmegaProbes, 1, true);
  const lqr_local::RolloutSettings rollout{10000, 1e-12, /*stop_on_violation=*/true};
  // Slightly inside epsilon_one_step: there the extremal probes touch U exactly (as in lqr-tail).
  const lqr_local::EpsilonSearch search =
      lqr_local::bisect_epsilon(problem, lqr.K, probes, eps_one * (1.0 - 1e-12), 1e-3, rollout);
  if (!(search.epsilon > 0.0))
    throw Error("omega = auto found no B_eps on which u = Kx stays admissible and converges; set omega");
  AutoOmega out;
  out.epsilon = search.epsilon;
  // max_{x'Qx <= eps} x_i = sqrt(eps (Q^-1)_ii): the bounding box of B_eps.
  const Matrix Qinv = llt.solve(Matrix::Identity(Q.rows(), Q.cols()));
  out.omega = std::sqrt(search.epsilon * Qinv.diagonal().maxCoeff());
  const Box& X = sys.state_box();
  for (int i = 0; i < X.dim(); ++i) {
    const double x_half = std::min(X.upper(i), -X.lower(i));
    if (x_half < out.omega) {
      out.omega = x_half;
      out.clipped_to_x = true;
    }
  }
  return out;
}

OmegaChoice choose_omega(const Problem& problem, const std::optional<double>& option,
                         std::string_view strategy) {
  if (option) return {*option, false};
  try {
    return {auto_omega(problem).omega, true};
  } catch (const Error& e) {
    throw Error(fmt::format("strategy '{}': {}", strategy, e.what()));
  }
}

}  // namespace tcbench
