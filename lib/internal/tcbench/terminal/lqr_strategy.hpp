#pragma once
/// \file terminal/lqr_strategy.hpp
/// Strategy "lqr": V_f = x'Px, P from the DARE of the linearisation at the origin, horizon from the
/// seed's Theorem 5 with c = c_lqr (theory §5, with the argument of theory §3).

#include <cstdint>
#include <optional>

#include "tcbench/problem.hpp"
#include "tcbench/terminal/option_table.hpp"
#include "tcbench/terminal/strategy.hpp"
#include "tcbench/terminal/tabled_strategy.hpp"

namespace tcbench {

/// The fields of the options of "lqr". Use LqrStrategy::Options: these fields with the defaults of
/// LqrStrategy::option_table(), where each key's default and meaning are declared.
struct LqrOptionFields {
  /// Half-width of Omega; nullopt: auto (terminal/auto_defaults.hpp).
  std::optional<double> omega;
  int samples;
  /// Number of largest-defect samples refined by a local search (0 = off).
  int refine;
  int check_samples;
  std::uint64_t seed;
  /// nullopt: max over the state box of l(x, 0).
  std::optional<double> vbar;
};

/// Strategy "lqr" (V_f = x'Px, P the DARE solution of the linearisation at the origin, K its gain) with
/// the constants of the seed's Theorem 5 (theory §5.1-5.3) and c = c_lqr.
///
/// Reasoning [D] (theory §3's argument with c = c_lqr): with the decrease defect measured on Omega,
///   V_f(f(x, Kx)) - V_f(x) + l(x, Kx) <= c_lqr l(x, 0),
/// and l(x, Kx) >= l(x, 0), the terminal cost satisfies V_f(f(x, Kx)) - V_f(x) <= (c_lqr - 1) l(x, 0), the
/// seed's decrease condition (6) with c = c_lqr and the law h = K; so the seed's horizon formula applies
/// with c = c_lqr. For a linear model c_lqr = 0 (the DARE identity (A+BK)'P(A+BK) - P = -(Q + K'RK)); on a
/// nonlinear model it measures the linearisation error of x'Px.
///
/// Constants:
///  * omega: the option, or auto (auto_omega: the smallest box around the largest B_eps on which Kx is
///    admissible and converges, docs/theory.md §8.2), recorded as the constant omega and, when auto, in
///    the certificate's auto_options; bound = kSeedTheorem5ReadingB, bound_set = Omega.
///  * c_lqr_sampled = max over the evaluation samples (samples uniform points of Omega = [-omega, omega]^nx
///    plus its 2^nx vertices) of [V_f(f(x, Kx)) - V_f(x) + l(x, Kx)] / l(x, 0); c_lqr = that maximum refined
///    by a projected coordinate pattern search in Omega from the `refine` largest samples (theory §5.3
///    item 3, "refine the worst samples by local search": the sup may lie on a face of Omega, where
///    neither the samples nor the vertices reach it). c_used = max(c_lqr, 0) enters the formula
///    (the seed's c >= 0).
///  * gamma = sup_x x'Px / l(x, 0) = lambda_max(Q^{-1/2} P Q^{-1/2}) (exact; = lambda_max(P) / q for Q = qI;
///    Assumption 3 with N = 0); also gamma_sampled (max over the samples) and gamma_uniform =
///    gamma / (1 - c_used), the bound of V_N' / l for every horizon N' along admissible K-rollouts
///    (theory §5.3 item 4), reported, not used.
///  * epsilon = min{epsilon_omega, epsilon_one_step}: B_eps inside Omega (theory §5.3, epsilon item 1) and
///  one-step
///    admissibility (x, Kx) in X x U on B_eps (Assumption 4; exact closed form, lqr_local::epsilon_one_step).
///  * vbar: option, default max over the state box of l(x, 0) (theory §9 item 1).
///  * n0, horizon = seed_horizon(gamma, epsilon, vbar, c_used, reading B) when c_used < 1 (theory §5.2,
///    reading B as recommended), and the constant horizon_reading_A.
/// Self-check "decrease_on_check_samples": on check_samples independent uniform points of Omega the
/// defect ratio stays <= c_lqr (worst margin min_x (c_lqr - ratio(x)); passed when every ratio is within a
/// round-off allowance 64 eps_mach (V_f(x+) + V_f(x) + l(x, Kx)) / l(x, 0) of the bound).
using LqrStrategy = TabledStrategy<LqrOptionFields>;
const OptionTable<LqrOptionFields>& option_table_of(std::type_identity<LqrOptionFields>);
TrainedTerminal train_terminal(const Problem& problem, const LqrStrategy::Options& options);

}  // namespace tcbench
