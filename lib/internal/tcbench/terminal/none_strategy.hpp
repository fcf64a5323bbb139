#pragma once
/// \file terminal/none_strategy.hpp
/// Strategy "none": V_f = 0, horizon from Grune's sharp alpha_N bound (theory §6).

#include <cstdint>
#include <optional>

#include "tcbench/problem.hpp"
#include "tcbench/terminal/option_table.hpp"
#include "tcbench/terminal/strategy.hpp"
#include "tcbench/terminal/tabled_strategy.hpp"

namespace tcbench {

/// The fields of the options of "none". Use NoneStrategy::Options: these fields with the defaults of
/// NoneStrategy::option_table(), where each key's default and meaning are declared.
struct NoneOptionFields {
  /// Length of the gamma_k list for the Riccati and LQR-decay recipes (k = 1..riccati_steps).
  int riccati_steps;
  /// Number of sampled initial states for the OCP-based recipe (0 = off).
  int ocp_samples;
  /// Largest horizon k of the OCP-based recipe.
  int ocp_horizon;
  /// Half-width of Omega for the sampled recipe; nullopt: auto (terminal/auto_defaults.hpp), resolved
  /// only when the sampled recipe runs.
  std::optional<double> omega;
  std::uint64_t seed;
};

/// Strategy "none" (V_f = 0) with the certificate of theory §6 (Grune 2009, sharp alpha_N):
/// V_k <= gamma_k l* for k = 1..N implies the relaxed DP inequality with alpha_N > 0, and the reported
/// horizon is the smallest N with alpha_N > 0 (horizon::grune_min_horizon).
///
/// Which gamma_k are used (named in the certificate):
///  * horizon (= constant horizon_riccati): gamma_k from riccati_gammas of the linearisation at the origin
///    (exact local recipe of theory §6; local, i.e. valid near the origin where the constraints are
///    inactive and the model is close to its linearisation). (Theory §6 gives the orbital values.)
///  * horizon_gamma_sup: the constant gamma_sup = sup_k gamma_k (= lambda_max(Q^{-1/2} P Q^{-1/2}), the DARE
///    limit).
///  * horizon_lqr_decay: gamma_k = C (1 - rho^k) / (1 - rho) from exponential controllability by the LQR law
///    of the linearisation, with the exact linear C, rho of theory §4.2 (lqr_local::linear_decay_ratios,
///    rho from the grid minimising C / (1 - rho)); theory §6 quotes 128 for the seed's C = 3.66, rho = 0.91.
///  * horizon_sampled (only with ocp_samples > 0): gamma_k = max over the ocp_points of
///    Omega = [-omega, omega]^nx of V_k(x) / l(x, 0), V_k from OCP solves (IpoptOcpSolver, V_f = 0, one
///    solver per TBB thread, parallel over k) for k = 1..ocp_horizon: the general recipe of theory §6, which
///    includes constraints and nonlinearity. The points are ocp_samples uniform ones plus extremal ones:
///    +-the top generalised eigenvector of (P_k, Q) for k in {2, 3, 5, 8, 13, ...} and k = ocp_horizon and
///    of (P, Q), scaled onto the boundary of Omega (where the linearised V_k / l is largest, which uniform
///    samples alone miss).
///    Reported when some N <= ocp_horizon has alpha_N > 0. Self-checks: "ocp_solves_usable" and
///    "riccati_gammas_cover_samples" (gamma_k^sampled <= gamma_k^riccati (1 + 1e-6) for every k, the
///    allowance covering the solver tolerance; margin = min_k (gamma_k^riccati - gamma_k^sampled) /
///    gamma_k^riccati).
/// bound = kGruneAlphaN, bound_set "linearisation at the origin (local)": the reported horizon rests on
/// the Riccati gamma_k, which no set of the nonlinear problem enters.
/// Always: the self-check "riccati_converges_to_dare" (||P_K - P|| / ||P|| <= 1e-8 at K = riccati_steps).
using NoneStrategy = TabledStrategy<NoneOptionFields>;
const OptionTable<NoneOptionFields>& option_table_of(std::type_identity<NoneOptionFields>);
TrainedTerminal train_terminal(const Problem& problem, const NoneStrategy::Options& options);

}  // namespace tcbench
