#pragma once
/// \file terminal/adp_policy_iteration.hpp
/// Strategy "adp-pi": a learning-based terminal cost by approximate policy iteration from an initial
/// stabilising controller, V^i(x) = w_i'phi(x) on the monomial basis of theory §1.1.
///
/// Provenance (theory §3): this strategy stands for Beckenbach & Streif (2022), whose text was not
/// available (arXiv 2111.08319 is in no corpus we could reach). What is implemented is the consistent
/// **[D]** version that theory §3 derives from textbook policy iteration (Liu & Wei 2014; Bertsekas
/// 2015), not a reproduction of that paper; its constants and horizon are comparable with "avi"
/// because the same seed horizon formula applies with c = c_pi.
///
/// Algorithm (theory §3):
///   0. h^0(x) = K x, the LQR law of the linearisation at the origin (or a given gain); admissibility is
///      checked by simulating x+ = f(x, K x) from every sample of S and E (finite cost: the trajectory
///      stays in X and l(x_k, 0) falls below 1e-12 l(x_0, 0) within `admissibility_steps` steps).
///   1. Policy evaluation of h^i by Bellman-residual least squares on the training set S:
///      w_i = argmin_w sum_S (w'[phi(x) - phi(f(x, h^i(x)))] - l(x, h^i(x)))^2; on E the residual
///      e^i(x) = V^i(x) - l(x, h^i(x)) - V^i(f(x, h^i(x))) gives c_pi(i) = max_E |e^i| / l(x, 0).
///   2. Policy improvement h^{i+1}(x) = argmin_u l(x, u) + V^i(f(x, u)) with the greedy Newton solver
///      (tcbench/terminal/greedy_policy.hpp), warm-started from h^i(x) so that the objective cannot
///      exceed its value at h^i.
///   3. Stop at the first i >= 1 with max_E |V^i - V^{i-1}| / l(x, 0) <= tolerance, or max_iterations.
/// The terminal cost is V^{i_f} of the last evaluated policy; the key inequality of theory §3,
/// V^i(f(x, h^{i+1}(x))) - V^i(x) <= (c_pi - 1) l(x, 0), has the form of the seed's (6), so gamma,
/// epsilon, vbar and the horizon come from tcbench/terminal/learned_certificate.hpp with c = c_pi(i_f)
/// and h the greedy law of V^{i_f}. Constants: c_pi, iterations (= i_f), gamma, epsilon, vbar, n0,
/// horizon_a, horizon_b; certificate.horizon = horizon_b (reading B, theory §5.2).
/// (Köhler-Allgöwer's alternative gamma = C/(1 - rho) of the initial law, theory §3 last paragraph, is
/// not computed here.)
///
/// Determinism: per-sample work runs in parallel (TBB) with one slot per sample and serial reductions,
/// so the result is identical at any thread count.

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "tcbench/basis.hpp"
#include "tcbench/terminal/greedy_policy.hpp"
#include "tcbench/terminal/learned_terminal_options.hpp"
#include "tcbench/terminal/option_table.hpp"
#include "tcbench/terminal/strategy.hpp"
#include "tcbench/terminal/tabled_strategy.hpp"

namespace tcbench {

/// What the policy iteration itself produced (before certification).
struct PiRun {
  /// The half-width of Omega the run trained on (the option, or its auto value).
  OmegaChoice omega;
  std::shared_ptr<const MonomialBasis> basis;
  Matrix initial_gain;  ///< K of h^0(x) = K x
  /// w_0 .. w_{i_f}: w_i evaluates h^i.
  std::vector<Vector> weights;
  std::vector<double> c_pi_history;    ///< c_pi(i), i = 0..i_f
  std::vector<double> change_history;  ///< max_E |V^i - V^{i-1}| / l(x,0) for i = 1..i_f (entry i-1)
  int final_index = 0;                 ///< i_f
  bool tolerance_reached = false;
  double c_pi = 0.0;             ///< c_pi(i_f)
  int initial_inadmissible = 0;  ///< samples from which x+ = f(x, Kx) did not converge within X
  int initial_left_omega = 0;    ///< samples whose h^0 trajectory left Omega (informational)
  int inner_failures = 0;
  int min_design_rank = 0;  ///< smallest rank of the Bellman-residual design matrices
  Matrix train;
  Matrix eval;
  double run_time_s = 0.0;
  [[nodiscard]] const Vector& w_final() const { return weights.back(); }
};

/// The fields of the options of "adp-pi": the shared ones (LearnedTerminalOptions) and the policy iteration's
/// own. Use AdpPolicyIteration::Options: these fields with the defaults of
/// AdpPolicyIteration::option_table(), where each key's default and meaning are declared.
struct AdpPiOptionFields : LearnedTerminalOptions {
  double tolerance;  ///< stop when max_E |V^i - V^{i-1}| / l(x,0) <= tolerance
  int max_iterations;
  int admissibility_steps;
  /// h^0(x) = initial_gain x (nu x nx); nullopt: the LQR gain of the linearisation at the origin.
  /// Programmatic only (not a key=value option).
  std::optional<Matrix> initial_gain;
};

using AdpPolicyIteration = TabledStrategy<AdpPiOptionFields>;
const OptionTable<AdpPiOptionFields>& option_table_of(std::type_identity<AdpPiOptionFields>);
TrainedTerminal train_terminal(const Problem& problem, const AdpPolicyIteration::Options& options);
/// The iteration alone (no certification). Throws tcbench::Error when the problem and the options do
/// not fit (fewer training samples than features, initial gain of the wrong size).
PiRun run_policy_iteration(const Problem& problem, const AdpPolicyIteration::Options& options);
/// Certification of a finished run (train_terminal = certify(problem, options, run(problem,
/// options))); the offline time includes run.run_time_s.
TrainedTerminal certify_policy_iteration(const Problem& problem, const AdpPolicyIteration::Options& options,
                                         const PiRun& run);

}  // namespace tcbench
