#pragma once
/// \file horizon.hpp
/// Theoretical minimal stabilising horizons: pure functions of the certificate constants.
/// Every formula cites theory.md (the project's shared theory note) by section; the tags [S] (stated
/// in the seed paper), [R] (reconstructed) and [D] (derived) follow that note.
///
/// Conventions shared by all bounds (theory §4.3 and §5.1):
///   rho_gamma = (gamma - 1) / gamma,  L_gamma = ln(gamma) - ln(gamma - 1),
///   N_0 = ceil(max{0, (vbar - gamma * epsilon) / epsilon}),
///   gamma_lower = min{gamma, vbar / epsilon},  gamma_vbar = max{gamma, vbar / epsilon}.
/// All functions throw tcbench::Error on inputs outside their domain (gamma <= 1, epsilon <= 0,
/// vbar < 0, rho outside (0, 1), C < 1, c outside [0, 1), non-finite values, ...).

#include <vector>

namespace tcbench::horizon {

/// The two readings of the seed's Theorem 5 (theory §5.2).
enum class Reading {
  kA,  ///< as printed: gamma_star = gamma_vbar = max{gamma, vbar/epsilon}
  kB,  ///< logically derived: gamma_star = gamma_lower = min{gamma, vbar/epsilon}
};

/// N_0 of theory §4.3 / §5.1.
int n0(double gamma, double epsilon, double vbar);

/// Köhler-Allgower finite tail, theory §4.3: gamma = C / (1 - rho) and
/// N_KA(M) = N_0 + ceil(max{ln gamma_lower, ln(C rho^M gamma), 0} / L_gamma).
/// Published check (theory §4.4): C = 3.66, rho = 0.91, eps = 0.5, M >= 14, vbar in (50.33, 50.83] -> 210.
int ka_horizon(double C, double rho, double epsilon, double vbar, int tail);

/// The seed's Theorem 5 (theory §5.1, §5.2): with c = c_e + c_delta and c_N = c / (1 - c),
/// N_vbar = N_0 + ceil(max{ln gamma_star, ln c_N + ln gamma, 0} / L_gamma).
/// c = 0 is allowed (then the c_N term is absent). Reproduces both fitted rows of theory §5.4.
int seed_horizon(double gamma, double epsilon, double vbar, double c, Reading reading);

/// Grune's sharp alpha_N (theory §6) for V_k <= gamma_k l* with gamma_k given for k = 1..N
/// (gammas[k-1] = gamma_k, gammas.size() >= N). Products are evaluated in log space.
double grune_alpha(const std::vector<double>& gammas, int N);

/// alpha_N for a constant gamma (closed form of theory §6).
double grune_alpha_constant(double gamma, int N);

/// Smallest N in [1, gammas.size()] with grune_alpha(gammas, N) > 0; -1 if none.
int grune_min_horizon(const std::vector<double>& gammas);

/// Smallest N with alpha_N > 0 for constant gamma: the smallest integer N > 1 + ln(gamma)/L_gamma.
int grune_min_horizon_constant(double gamma);

/// Seed's performance bound (theory §5.1, with the typo corrected): alpha = c_V / (1 + c_e) with
/// c_V = 1 - c_N rho_gamma^{N - N_0} gamma; the closed-loop cost is at most V_inf / alpha when alpha > 0.
/// Returns alpha (may be <= 0 when N is too short for the bound to apply).
double seed_performance_alpha(double gamma, double epsilon, double vbar, double c_e, double c_delta, int N);

}  // namespace tcbench::horizon
