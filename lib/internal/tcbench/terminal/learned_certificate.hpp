#pragma once
/// \file terminal/learned_certificate.hpp
/// Certification of a learned terminal cost V with its greedy law h (theory §5.3, §2.1 end, §3):
/// the constants gamma, epsilon and vbar of the seed's Assumptions 3-4, the horizons of Theorem 5 in
/// readings A and B (theory §5.2, via tcbench/horizon.hpp), and the Lemma 2 self-checks. Shared by
/// the strategies "avi" (c = c_e + c_delta) and "adp-pi" (c = c_pi).

#include <cstdint>
#include <optional>
#include <vector>

#include "tcbench/box.hpp"
#include "tcbench/problem.hpp"
#include "tcbench/terminal/certificate.hpp"
#include "tcbench/terminal/greedy_policy.hpp"
#include "tcbench/terminal/terminal_cost.hpp"

namespace tcbench {

/// gamma of Assumption 3, V_N <= gamma l(., 0) on Omega, by the rollout upper bound of theory §5.3
/// item 2. From every probe x0 the greedy law of V, saturated to U, u_k = clip_U(h(x_k)), is rolled out
/// for T steps and
///   r(N') = [sum_{k<N'} l(x_k, u_k) + V(x_N')] / l(x0, 0),  N' = 0..T,
/// is maximised; for N' > T the bound [sum_{k<T} l(x_k, u_k) + V(x_T) / (1 - c)] / l(x0, 0) is added
/// [D] (telescoping l(x, h) + V(f(x, h)) <= V(x) + c l(x, 0) with V(f(x, h)) - V(x) <= (c - 1) l(x, 0),
/// theory §5.3 item 4), so the estimate covers every horizon N' >= 0 as theory §5.1 requires.
/// Saturation (a harness choice) keeps the inputs in U, so the rollout is a feasible input sequence
/// of the OCP and r(N') bounds V_N'(x0) / l(x0, 0) from above whenever the states x_0..x_{N'-1} stay in
/// X (the terminal state is free). Rollouts that leave X, or are still saturated at step T (then the
/// tail bound, which needs the unsaturated law, is not justified), are counted as inadmissible.
struct GammaEstimate {
  double gamma = 0.0;         ///< max over probes and N' (including the tail bound when c < 1)
  double v_over_l_min = 0.0;  ///< min over probes of V(x0) / l(x0, 0)
  double v_over_l_max = 0.0;  ///< max over probes of V(x0) / l(x0, 0) (the N' = 0 term)
  int probes = 0;
  int inadmissible = 0;     ///< rollouts with a state outside X or still saturated at step T
  int saturated = 0;        ///< rollouts in which the saturation clip_U was active at least once
  int solver_failures = 0;  ///< rollouts in which a greedy solve did not converge
  int rollout_steps = 0;
  bool tail_bound = false;  ///< whether the N' > T bound was included (needs c < 1)
};

/// Probes are the columns of `probes`; probes with l(x0, 0) = 0 are skipped. Parallel over probes.
GammaEstimate estimate_gamma(const Problem& problem, const TerminalCost& V, const Matrix& probes,
                             int rollout_steps, double c, const GreedySettings& greedy = {});

/// The largest eps with {x : x'Qx <= eps} inside `box` (a box containing 0):
/// min_i min(upper_i, -lower_i)^2 / (Q^-1)_ii (theory §5.3, epsilon item 1). 0 when Q is singular
/// (the sublevel set is unbounded) or 0 lies on the boundary; +inf for an unbounded box.
double ellipsoid_in_box(const Matrix& Q, const Box& box);

/// epsilon of Assumption 4 (theory §5.3): epsilon = min{eps_Omega, eps_D}. eps_D is found by bisection
/// on eps over (0, min{eps_X, 1000 eps_Omega}]: eps is accepted if at every probe point of B_eps the
/// state lies in X and the greedy law converges with h(x) in U. Probe points: `directions` unit
/// directions in the Q-metric (the 2 nx axes first, then uniform ones) plus the maximisers over B_eps of
/// +-x_i and +-(K x)_r (K the LQR gain of the linearisation, when it exists), each on the boundary of
/// B_eps and at one fixed uniformly drawn radius fraction inside. Bisection stops at a relative width
/// of 1e-3 and reports the largest accepted eps.
struct EpsilonEstimate {
  double epsilon = 0.0;
  double epsilon_omega = 0.0;
  double epsilon_d = 0.0;
  double epsilon_x = 0.0;       ///< largest Q-ellipsoid inside X (upper end of the bisection)
  bool d_at_upper_end = false;  ///< eps_D reached the upper end of the bisection interval
  int points = 0;               ///< probe points per bisection step
};

EpsilonEstimate estimate_epsilon(const Problem& problem, const TerminalCost& V, const Box& omega,
                                 int directions, std::uint64_t seed, const GreedySettings& greedy = {});

/// max over the state box X of l(x, 0) = x'Qx: attained at a vertex (convex function on a box).
/// The default vbar of the learning strategies, the seed's plausible choice (theory §9 item 1).
/// Throws tcbench::Error for an unbounded X or nx > 20.
double max_state_cost_on_box(const StageCost& cost, const Box& box);

/// Lemma 2 self-checks on the columns of `samples` (theory §2.1 end; for PI the same form holds with
/// c = c_pi, theory §3), with h the greedy law of V:
///   "lemma2_decrease":  V(f(x, h(x))) - V(x) + (1 - c) l(x, 0) <= 0, worst margin
///                        min_x [-(V(f(x, h(x))) - V(x) + (1 - c) l(x, 0)) / l(x, 0)];
///   "lemma2_lower_bound": V(x) / l(x, 0) >= 1 - c, worst margin min_x V(x)/l(x, 0) - (1 - c);
///   "greedy_converged":  the inner solver converged at every sample.
/// A check passes when its worst margin is >= -1e-9 (round-off allowance; margins are relative to
/// l(x, 0)). Samples with l(x, 0) = 0 are skipped.
std::vector<SelfCheck> lemma2_checks(const Problem& problem, const TerminalCost& V, double c,
                                     const Matrix& samples, const GreedySettings& greedy = {});

/// Options of the certification step shared by "avi" and "adp-pi".
struct CertificationSettings {
  Box omega;
  int rollout_steps = 100;
  int epsilon_directions = 1000;
  std::uint64_t seed = 1;
  /// nullopt: max_state_cost_on_box(cost, X).
  std::optional<double> vbar;
  GreedySettings greedy;
};

/// Estimates gamma (probes: `gamma_probes`), epsilon and vbar, sets the constants gamma, epsilon,
/// epsilon_omega, epsilon_d, vbar, v_over_l_min, v_over_l_max, n0, horizon_a, horizon_b in `cert`,
/// sets cert.horizon = horizon_b (reading B, theory §5.2) when the seed formula applies
/// (gamma > 1, epsilon > 0, 0 <= c < 1), appends the Lemma 2 checks on `check_samples` and a check
/// "gamma_rollouts_admissible".
void certify_learned_terminal(const Problem& problem, const TerminalCost& V, double c,
                              const Matrix& gamma_probes, const Matrix& check_samples,
                              const CertificationSettings& settings, Certificate& cert);

}  // namespace tcbench
