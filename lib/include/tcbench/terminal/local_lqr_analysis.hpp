#pragma once
/// \file terminal/local_lqr_analysis.hpp
/// Local analysis of the LQR law u = Kx of the linearisation at the origin (theory §4.2, §5.3, §6):
/// closed-form constants of the linearised loop (generalised eigenvalues, admissible balls B_eps,
/// Riccati iterates, decay ratios), rollouts of the law on the nonlinear model and the estimates of
/// C, rho and epsilon built on them. Shared by the certificates of "none", "lqr" and "lqr-tail". All
/// functions are pure; sampling is deterministic for a given seed (tcbench/random.hpp).

#include <cstdint>
#include <vector>

#include "tcbench/box.hpp"
#include "tcbench/linalg.hpp"
#include "tcbench/problem.hpp"
#include "tcbench/stage_cost.hpp"

namespace tcbench {

/// gamma_k of theory §6 from the exact local recipe [N]: for the (unconstrained) linearisation (A, B)
/// with stage cost x'Qx + u'Ru and V_f = 0, the k-step value is V_k(x) = x'P_k x with the Riccati
/// iterates P_0 = 0, P_{k+1} = lqr_local::riccati_step(P_k, ...), so
///   gamma_k = sup_x V_k(x) / l(x, 0) = lambda_max(Q^{-1/2} P_k Q^{-1/2})   (= lambda_max(P_k) / q for
///   Q = qI).
/// Returns gamma_1..gamma_count (gamma_1 = 1; values are clamped to >= 1, which they are
/// mathematically, to absorb round-off). Throws tcbench::Error when Q is not positive definite or
/// count < 1.
std::vector<double> riccati_gammas(const Matrix& A, const Matrix& B, const Matrix& Q, const Matrix& R,
                                   int count);

namespace lqr_local {

/// One Riccati iterate of the linearisation, symmetrised:
///   P+ = Q + A'PA - A'PB (R + B'PB)^{-1} B'PA.
Matrix riccati_step(const Matrix& P, const Matrix& A, const Matrix& B, const Matrix& Q, const Matrix& R);

/// lambda_max(Q^{-1/2} M Q^{-1/2}), the largest generalised eigenvalue of (M, Q), for symmetric M and
/// symmetric positive definite Q (e.g. sup_x x'Px / x'Qx). Throws tcbench::Error when Q is not positive
/// definite.
double max_generalized_eigenvalue(const Matrix& M, const Matrix& Q);

/// The smallest eigenvalue of the symmetric matrix M (its lower triangle is read), e.g. to check that
/// a quadratic V_f = x'Px is positive definite. Compiled in the library, as the function above: Eigen's
/// eigensolvers are among its costliest templates to instantiate in a user's file.
double min_eigenvalue(const Matrix& M);

/// max over the state box of l(x, 0) = x'Qx (a convex function: attained at a vertex, all 2^nx are
/// enumerated). The default vbar of "lqr-tail" and "lqr", the plausible choice of theory §9 item 1
/// (vbar = 50 for the orbital problem). +inf for an unbounded box; throws tcbench::Error for nx > 20.
double max_state_cost(const Matrix& Q, const Box& X);

/// The largest eps with B_eps = {x'Qx <= eps} inside the box (the box must contain 0):
/// min_i min(upper_i, -lower_i)^2 / (Q^{-1})_ii (theory §5.3, epsilon item 1). Q positive definite.
double epsilon_in_box(const Matrix& Q, const Box& box);

/// One-step admissibility of the LQR law (seed's Assumption 4 with h = K, theory §5.3): the largest eps
/// with x in X and Kx in U for every x in B_eps. Exact, because (x, Kx) is linear in x and B_eps is a
/// centred ellipsoid: min{ epsilon_in_box(Q, X), min_r min(u_r^+, -u_r^-)^2 / (K_r Q^{-1} K_r') }.
/// Orbital: 1.468 (theory §4.2).
double epsilon_one_step(const Matrix& Q, const Matrix& K, const Box& X, const Box& U);

/// Certified alternative of theory §4.2 step 3: the largest input- and state-admissible sublevel set
/// {x'Px <= c} of the DARE matrix P, c = min{ min_r u_r^2 / (K_r P^{-1} K_r'), min_i x_i^2 / (P^{-1})_ii }
/// (u_r, x_i the smaller half-widths of the boxes), and eps = c / lambda_max(Q^{-1/2} P Q^{-1/2}), so that
/// B_eps lies in it. The ellipsoid is invariant for the linearisation (x'Px is its Lyapunov function);
/// for a nonlinear model this is a certificate of the linearised loop only. Orbital: 0.542.
double epsilon_invariant_ellipsoid(const Matrix& Q, const Matrix& P, const Matrix& K, const Box& X,
                                   const Box& U);

/// Probe points of the unit ellipsoid {v'Qv <= 1} (Q, R of `cost`), one per column (scale by sqrt(eps) for
/// B_eps). When `extremal` is set, the first columns are the boundary points that maximise +-x_i, +-(Kx)_r (x
/// = +-Q^{-1}a / sqrt(a'Q^{-1}a) for a = e_i, K_r') and +-v_W, the maximiser of x'Wx/x'Qx (W = Q + K'RK, so
/// the k = 0 term of C is attained exactly): 2 (nx + nu + 1) points. Then `count` random points:
/// even-numbered ones on the boundary, odd-numbered ones uniform in the interior (direction from normals,
/// radius U^{1/nx}). Q positive definite.
Matrix unit_ellipsoid_probes(const StageCost& cost, const Matrix& K, int count, std::uint64_t seed,
                             bool extremal);

struct RolloutSettings {
  int max_steps = 10000;  ///< trajectory cap
  double decay = 1e-12;   ///< stop a trajectory once l(xi_k, K xi_k) <= decay * l(x, 0) (theory §4.2)
  /// Stop a trajectory at its first constraint violation (enough for the epsilon bisection).
  bool stop_on_violation = false;
};

/// Summary of closed-loop rollouts xi_{k+1} = f(xi_k, K xi_k) from a set of initial points.
struct RolloutSummary {
  /// max_ratio[k] = max over the trajectories that reached step k of l(xi_k, K xi_k) / l(x, 0).
  std::vector<double> max_ratio;
  /// Largest violation of X (states xi_k) or U (inputs K xi_k) along any trajectory, steps 0..end.
  double max_violation = 0.0;
  int trajectories = 0;  ///< initial points with l(x, 0) > 0 (points at the origin are skipped)
  int inadmissible = 0;  ///< trajectories with a state outside X or an input outside U
  int undecayed = 0;     ///< trajectories that hit max_steps before decaying
  int nonfinite = 0;     ///< trajectories that produced NaN/inf (left the model's domain)
  int longest = 0;       ///< largest number of steps simulated
  /// Every trajectory stayed in D, decayed and stayed finite.
  [[nodiscard]] bool all_admissible() const { return inadmissible == 0 && undecayed == 0 && nonfinite == 0; }
};

/// Simulates the LQR closed loop of the problem's nonlinear model from every column of `points`
/// (parallel over points; the result does not depend on the thread count).
RolloutSummary simulate_lqr(const Problem& problem, const Matrix& K, const Matrix& points,
                            const RolloutSettings& settings);

/// C(rho) = max_k max_ratio[k] / rho^k (theory §4.2 step 2), evaluated in log space.
double decay_constant(const std::vector<double>& max_ratio, double rho);

/// For a linear model (or the linearisation) the exact ratios of theory §4.2 step 2,
///   r_k = sup_x l(xi_k, K xi_k) / l(x, 0) = ||W^{1/2} A_K^k Q^{-1/2}||_2^2,
/// i.e. the largest generalised eigenvalue of ((A_K^k)' W A_K^k, Q), for k = 0, 1, ... until
/// r_k <= decay * r_0 or k = max_steps - 1. Then decay_constant(r, rho) is the exact C(rho) =
/// sup_k rho^{-k} r_k (up to the truncation) and fit_decay(r, ...) the exact local fit.
std::vector<double> linear_decay_ratios(const Matrix& A_K, const Matrix& W, const Matrix& Q, int max_steps,
                                        double decay);

/// rho on the grid rho_j = a + (1 - a) j / (points + 1), j = 1..points, a = rho(A_K)^2, minimising
/// gamma = C(rho) / (1 - rho) (theory §4.2 step 1). rho_min_squared = a.
struct DecayFit {
  double C = 0.0;
  double rho = 0.0;
  double gamma = 0.0;
};
DecayFit fit_decay(const std::vector<double>& max_ratio, double rho_min_squared, int points);

/// The epsilon bisection of theory §4.2 step 3 [D]+[N]: the largest eps in (0, eps_max] such that the
/// LQR trajectories from all points sqrt(eps) * unit_probes stay in D = X x U (and decay). Starts at
/// eps_max (accepted at once if admissible), halves until admissible (at most 60 times), then bisects
/// until the bracket is narrower than rel_tol * eps. Returns the largest accepted value (0 if none).
struct EpsilonSearch {
  double epsilon = 0.0;
  int iterations = 0;
  bool at_upper_end = false;  ///< eps_max itself was admissible
};
EpsilonSearch bisect_epsilon(const Problem& problem, const Matrix& K, const Matrix& unit_probes,
                             double eps_max, double rel_tol, const RolloutSettings& settings);

/// The smallest M >= 0 with C rho^M <= 1 (then the tail term of N_KA(M) no longer exceeds ln gamma,
/// theory §4.4): ceil(ln C / -ln rho), 0 for C <= 1.
int min_tail(double C, double rho);

}  // namespace lqr_local

}  // namespace tcbench
