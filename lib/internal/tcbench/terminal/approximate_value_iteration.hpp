#pragma once
/// \file terminal/approximate_value_iteration.hpp
/// Strategy "avi": the seed paper's learning-based terminal cost by approximate value iteration
/// (theory §2), V^i(x) = w_i'phi(x) on the monomial basis of theory §1.1.
///
/// Algorithm (theory §2.1): w_0 = 0; training set S and evaluation set E drawn once, i.i.d. uniform on
/// Omega = [-omega, omega]^n with a fixed seed (tcbench/terminal/sampling.hpp), E extended by points on
/// the spheres ||x|| = 1e-3 and 1e-2. For i = 0, 1, ...:
///   1. greedy inner minimisation u*(x) = argmin_u l(x, u) + V^i(f(x, u)) at every x in S and E
///      (tcbench/terminal/greedy_policy.hpp, warm-started from iteration i-1's u*);
///   2. targets y(x) = (T V^i)(x) = l(x, u*) + V^i(f(x, u*)) on S;
///   3. least-squares fit w_{i+1} = argmin_w sum_S (w'phi(x) - y(x))^2 (complete orthogonal
///      decomposition of the fixed design matrix, factored once);
///   4. diagnostics on E: c_e(i) = max_E |V^{i+1} - T V^i| / l(x, 0) (generalisation error, target
///      recomputed on E), c_delta(i) = max_E |V^{i+1} - V^i| / l(x, 0);
///   5. stop at the first i with c_delta(i) <= tolerance (criterion (5)), i* = i.
/// The terminal cost is V^{i*} (w_{i*}; w_{i*+1} is kept too, theory §2.1 step 3). Constants:
/// c_e = max_{j <= i*} c_e(j), c_delta = c_delta(i*), c = c_e + c_delta, iterations = i*, and gamma,
/// epsilon, vbar, n0, horizon_a, horizon_b from tcbench/terminal/learned_certificate.hpp (theory §5);
/// certificate.horizon = horizon_b (reading B). Self-checks: Lemma 2 decrease and lower bound on
/// E plus the vertices of Omega (the vertices are not in E, so there the check is out of sample),
/// tolerance reached, all inner solves converged, gamma rollouts admissible.
///
/// Default tolerance 0.01: theory §2.2 gives the iterations it costs on the orbital problem; it keeps
/// c_delta a small part of c.
///
/// Determinism: the per-sample inner solves run in parallel (TBB) but each writes its own slot and
/// all reductions are serial, so the result is identical at any thread count.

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

/// What the value iteration itself produced (before certification); returned by
/// ApproximateValueIteration::run for tests and reports.
struct AviRun {
  /// The half-width of Omega the run trained on (the option, or its auto value).
  OmegaChoice omega;
  std::shared_ptr<const MonomialBasis> basis;
  /// w_0 .. w_{i*+1} (w_0 = 0), weights of the features of `basis`.
  std::vector<Vector> weights;
  /// c_e(i) and c_delta(i) for i = 0..i*.
  std::vector<double> c_e_history;
  std::vector<double> c_delta_history;
  int i_star = 0;
  /// Whether c_delta(i*) <= tolerance (false: stopped at max_iterations).
  bool tolerance_reached = false;
  double c_e = 0.0;        ///< max_{j <= i*} c_e(j)
  double c_delta = 0.0;    ///< c_delta(i*)
  int inner_failures = 0;  ///< non-converged inner solves over all iterations and samples
  int max_newton_iterations = 0;
  int design_rank = 0;  ///< numerical rank of the training design matrix (nb when well posed)
  Matrix train;         ///< S, nx x train_samples
  Matrix eval;          ///< E (uniform samples, then the sphere points), nx x (eval + 2 sphere)
  double run_time_s = 0.0;
  [[nodiscard]] const Vector& w_star() const { return weights[static_cast<std::size_t>(i_star)]; }
  [[nodiscard]] const Vector& w_star_next() const { return weights[static_cast<std::size_t>(i_star) + 1]; }
};

/// The fields of the options of "avi": the shared ones (LearnedTerminalOptions) and the value iteration's
/// stopping rule. Use ApproximateValueIteration::Options: these fields with the defaults of
/// ApproximateValueIteration::option_table(), where each key's default and meaning are declared.
struct AviOptionFields : LearnedTerminalOptions {
  double tolerance;  ///< stop when c_delta(i) <= tolerance
  int max_iterations;
};

using ApproximateValueIteration = TabledStrategy<AviOptionFields>;
const OptionTable<AviOptionFields>& option_table_of(std::type_identity<AviOptionFields>);
TrainedTerminal train_terminal(const Problem& problem, const ApproximateValueIteration::Options& options);
/// The iteration alone (no certification). Throws tcbench::Error when the problem and the options do
/// not fit (fewer training samples than features).
AviRun run_value_iteration(const Problem& problem, const ApproximateValueIteration::Options& options);
/// Certification of a finished run (train_terminal = certify(problem, options, run(problem,
/// options))); the offline time includes run.run_time_s.
TrainedTerminal certify_value_iteration(const Problem& problem,
                                        const ApproximateValueIteration::Options& options, const AviRun& run);

}  // namespace tcbench
