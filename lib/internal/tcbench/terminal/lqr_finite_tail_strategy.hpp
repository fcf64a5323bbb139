#pragma once
/// \file terminal/lqr_finite_tail_strategy.hpp
/// Strategy "lqr-tail": the finite-tail terminal cost (terminal/lqr_finite_tail_cost.hpp, theory §4)
/// and its certificate (theory §4.2, §4.3) from the local LQR analysis
/// (terminal/local_lqr_analysis.hpp): constants of local exponential stability
///   l(xi_k, K xi_k) <= C rho^k l(x, 0)  for all k >= 0 and x in B_eps = {x : x'Qx <= eps},
/// gamma = C / (1 - rho), N_0, vbar, and the horizon N_KA(M) = horizon::ka_horizon(C, rho, eps, vbar, M)
/// of theory §4.3.

#include <cstdint>
#include <optional>
#include <string>

#include "tcbench/problem.hpp"
#include "tcbench/terminal/option_table.hpp"
#include "tcbench/terminal/strategy.hpp"
#include "tcbench/terminal/tabled_strategy.hpp"

namespace tcbench {

/// The fields of the options of "lqr-tail". Use LqrFiniteTailStrategy::Options: these fields with the
/// defaults of LqrFiniteTailStrategy::option_table(), where each key's default and meaning are declared.
struct LqrFiniteTailOptionFields {
  /// M; nullopt: auto, max(1, tail_min) with the C, rho of the certificate (docs/theory.md §8.2).
  std::optional<int> tail;
  /// nullopt: max over the state box of l(x, 0).
  std::optional<double> vbar;
  int samples;
  int check_samples;
  std::uint64_t seed;
  int rho_grid;
  int max_steps;
  double decay;
  double epsilon_tol;
  /// "sampled" (trajectory bisection) or "invariant-ellipsoid".
  std::string epsilon_source;
};

/// Strategy "lqr-tail" (theory §4): trains the finite-tail cost and certifies C, rho, epsilon, gamma,
/// N_0, vbar and the horizon N_KA(M) (theory §4.3 via horizon::ka_horizon).
///
/// Certification steps:
///  1. K, P from the DARE of the linearisation (lqr_at_origin); rho_min = rho(A + BK)^2.
///  2. epsilon: bisection (lqr_local::bisect_epsilon) on `samples` probe points of B_eps plus the
///     extremal points, requiring every sampled K-trajectory to stay in X x U (upper end: the exact
///     one-step value epsilon_one_step (1 - 1e-12), as trajectory admissibility implies one-step
///     admissibility). Also reported: epsilon_one_step and the certified invariant-ellipsoid value
///     epsilon_invariant_ellipsoid. Option epsilon_source chooses which enters the horizon (default: the
///     sampled trajectories).
///  3. C(rho) from the same probe points at the chosen epsilon (nonlinear simulation until the cost has
///     decayed by `decay`), rho from a grid in (rho_min, 1) minimising gamma = C / (1 - rho). The
///     extremal probe v_W attains the k = 0 term lambda_max(Q^{-1/2} W Q^{-1/2}) exactly, so where the sup
///     is at k = 0 (orbital, theory §4.2: C = 1 + sigma_max(K)^2 / 50 = 3.738) the estimate is that value,
///     not the lower 3.67-3.72 of plain sampling. C_linear (the exact C of the linearisation at the same
///     rho) is reported alongside.
///  4. vbar: option, default max_X l(x, 0) (theory §9 item 1; with the seed's constants it gives
///     N_KA = 209, whose smallest integer strictly above is the seed's 210, theory §4.4).
///  5. horizon = ka_horizon(C, rho, epsilon, vbar, M); N_0 = n0(gamma, epsilon, vbar).
///  6. Self-checks on `check_samples` independent points of B_eps (another seed): "decay_bound"
///     l(xi_k, K xi_k) <= C rho^k l(x, 0) with worst margin min_{x,k} [1 - l_k / (C rho^k l(x, 0))];
///     "trajectories_admissible" with worst margin -max violation.
///
/// Default tail M = auto: max(1, tail_min), tail_min the smallest M with C rho^M <= 1 for the C, rho
/// estimated in step 3 (which do not depend on M), so that the tail term of N_KA does not exceed
/// ln gamma and V_f itself decreases along Kx on B_eps (docs/theory.md §8.2). For the orbital problem
/// it is 14, the value the seed's C = 3.66, rho = 0.91 give (theory §4.4). Where the certificate ends
/// before C and rho (no admissible epsilon), the exact C, rho of the linearised loop give it. Note
/// that when vbar / epsilon < gamma the first term is ln(vbar / epsilon) < ln gamma and the tail term
/// ln(C rho^M gamma) can still decide N_KA for M >= tail_min. bound = kKohlerAllgowerTail, bound_set =
/// B_eps with the chosen epsilon.
using LqrFiniteTailStrategy = TabledStrategy<LqrFiniteTailOptionFields>;
const OptionTable<LqrFiniteTailOptionFields>& option_table_of(std::type_identity<LqrFiniteTailOptionFields>);
TrainedTerminal train_terminal(const Problem& problem, const LqrFiniteTailStrategy::Options& options);

}  // namespace tcbench
