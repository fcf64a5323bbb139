#include "tcbench/terminal/none_strategy.hpp"

#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "tcbench/error.hpp"
#include "tcbench/horizon.hpp"
#include "tcbench/lqr.hpp"
#include "tcbench/ocp/ipopt_solver.hpp"
#include "tcbench/random.hpp"
#include "tcbench/stopwatch.hpp"
#include "tcbench/terminal/auto_defaults.hpp"
#include "tcbench/terminal/local_lqr_analysis.hpp"
#include "terminal/strategy_support.hpp"

namespace tcbench {

const OptionTable<NoneOptionFields>& option_table_of(std::type_identity<NoneOptionFields>) {
  using O = NoneOptionFields;
  static const OptionTable<O> table(
      "none", "no terminal cost, V_f = 0 (certificate: Grune's alpha_N bound)",
      {integer_option<O>(
           "riccati_steps", "1000",
           "length of the gamma_k list of the Riccati and LQR-decay recipes (docs/theory.md §6)",
           &O::riccati_steps, at_least(2)),
       integer_option<O>("ocp_samples", "0",
                         "sampled recipe of docs/theory.md §6: number of uniform points of Omega with OCP "
                         "solves of V_k (0 = off)",
                         &O::ocp_samples, at_least(0)),
       integer_option<O>("ocp_horizon", "60", "largest horizon k of the sampled recipe", &O::ocp_horizon,
                         at_least(2)),
       auto_option<O>(
           "omega",
           fmt::format("{}; half-width of Omega = [-omega, omega]^nx for the sampled recipe", kAutoOmegaRule),
           &O::omega, positive()),
       seed_option<O>("seed", "1", "seed of the sampled points", &O::seed)});
  return table;
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The certificate under construction and what its recipes share.
struct NoneCertification {
  const Problem& problem;
  const NoneOptionFields& o;
  Matrix A, B;                 // linearisation at the origin
  std::vector<double> gammas;  // Riccati gamma_1..gamma_riccati_steps
  Certificate& c;
  std::vector<std::string> notes;  // appended to horizon_source
};

// Exact local recipe: Grune's alpha_N with the Riccati gamma_k of the linearisation.
void riccati_recipe(NoneCertification& t) {
  Certificate& c = t.c;
  const std::vector<double>& gammas = t.gammas;
  const double gamma_sup = *std::max_element(gammas.begin(), gammas.end());
  c.set("gamma_2", gammas[1],
        "lambda_max(Q^-1/2 P_2 Q^-1/2), Riccati iterate of the linearisation from P_0 = 0");
  if (gammas.size() > 2) c.set("gamma_3", gammas[2], "the same for P_3");
  c.set("gamma_sup", gamma_sup,
        fmt::format("max over k <= {} of the Riccati gamma_k (limit: lambda_max(Q^-1/2 P Q^-1/2), P the DARE "
                    "solution)",
                    t.o.riccati_steps));
  try {
    const int n_riccati = horizon::grune_min_horizon(gammas);
    if (n_riccati > 0) {
      c.horizon = n_riccati;
      c.set("horizon_riccati", n_riccati,
            "smallest N with Grune's alpha_N > 0, gamma_k = Riccati gamma_k of the linearisation "
            "(docs/theory.md §6)");
      c.set("gamma_at_horizon", gammas[static_cast<std::size_t>(n_riccati - 1)],
            "gamma_N at N = horizon_riccati");
      c.set("alpha_at_horizon", horizon::grune_alpha(gammas, n_riccati), "alpha_N at N = horizon_riccati");
      c.horizon_source =
          "Grune's sharp alpha_N > 0 (docs/theory.md §6) with gamma_k = lambda_max(Q^-1/2 P_k Q^-1/2) from "
          "the "
          "Riccati iterates P_k of the linearisation at the origin (P_0 = 0): exact local recipe";
    } else {
      c.horizon_source =
          fmt::format("not computed: no N <= {} has alpha_N > 0 with the Riccati gamma_k", t.o.riccati_steps);
    }
    c.set("horizon_gamma_sup", horizon::grune_min_horizon_constant(gamma_sup),
          "smallest N with alpha_N > 0 for the constant gamma = gamma_sup (docs/theory.md §6)");
  } catch (const Error& e) {
    t.notes.push_back(e.what());
  }
}

// Exponential controllability by the LQR law of the linearisation: gamma_k = C (1 - rho^k) / (1 - rho).
void lqr_decay_recipe(NoneCertification& t) {
  const Matrix& Q = t.problem.cost.Q();
  const LqrSolution lqr = lqr_at_origin(t.problem);
  const Matrix A_K = t.A + t.B * lqr.K;
  const Matrix W = Q + lqr.K.transpose() * t.problem.cost.R() * lqr.K;
  const std::vector<double> ratios = lqr_local::linear_decay_ratios(A_K, W, Q, 100000, 1e-12);
  const double rho_min = lqr.closed_loop_spectral_radius * lqr.closed_loop_spectral_radius;
  const lqr_local::DecayFit fit = lqr_local::fit_decay(ratios, rho_min, 200);
  std::vector<double> decay_gammas(t.gammas.size());
  for (std::size_t k = 0; k < decay_gammas.size(); ++k) {
    decay_gammas[k] =
        std::max(1.0, fit.C * (1.0 - std::pow(fit.rho, static_cast<double>(k + 1))) / (1.0 - fit.rho));
  }
  t.c.set("C_linear", fit.C, "exact C(rho) of the LQR law on the linearisation (docs/theory.md §4.2 step 2)");
  t.c.set("rho_linear", fit.rho, "rho on a 200-point grid in (rho(A_K)^2, 1) minimising C / (1 - rho)");
  const int n_decay = horizon::grune_min_horizon(decay_gammas);
  if (n_decay > 0) {
    t.c.set("horizon_lqr_decay", n_decay,
            "smallest N with alpha_N > 0 for gamma_k = C_linear (1 - rho_linear^k) / (1 - rho_linear) "
            "(docs/theory.md §6)");
  }
}

// Points of [-omega, omega]^n where V_k / l(x, 0) of the linearisation is largest: +-v_k, v_k the top
// generalised eigenvector of (P_k, Q) (Riccati iterates from P_0 = 0) for k in {2, 3, 5, 8, 13, ...} and
// k = horizon, and of the DARE solution; each scaled onto the boundary of the box (max-norm omega).
Matrix riccati_extremal_points(const Matrix& A, const Matrix& B, const Matrix& Q, const Matrix& R,
                               int horizon, double omega) {
  const auto n = A.rows();
  std::vector<Vector> dirs;
  auto push = [&](const Matrix& P) {
    const Eigen::GeneralizedSelfAdjointEigenSolver<Matrix> ges(0.5 * (P + P.transpose()), Q);
    const Vector v = ges.eigenvectors().col(n - 1);
    const double scale = v.cwiseAbs().maxCoeff();
    if (scale > 0.0) dirs.push_back(omega * v / scale);
  };
  Matrix P = Matrix::Zero(n, n);
  int fib_a = 2, fib_b = 3;  // 2, 3, 5, 8, ...
  for (int k = 1; k <= horizon; ++k) {
    P = lqr_local::riccati_step(P, A, B, Q, R);
    if (k == fib_a || k == horizon) push(P);
    if (k == fib_a) {
      const int next = fib_a + fib_b;
      fib_a = fib_b;
      fib_b = next;
    }
  }
  try {
    push(solve_dare(A, B, Q, R).P);
  } catch (const Error&) {
    // not stabilisable: the Riccati directions suffice
  }
  Matrix out(n, static_cast<Eigen::Index>(2 * dirs.size()));
  for (std::size_t i = 0; i < dirs.size(); ++i) {
    out.col(static_cast<Eigen::Index>(2 * i)) = dirs[i];
    out.col(static_cast<Eigen::Index>(2 * i + 1)) = -dirs[i];
  }
  return out;
}

// max over the points of V_k(x) / l(x, 0) (at least 1) for k = 1..H, from OCP solves with V_f = 0.
struct SampledGammas {
  std::vector<double> gamma;  // entry k - 1
  int solves = 0, failures = 0;
};

SampledGammas solve_sampled_gammas(const Problem& problem, const Matrix& points, int horizon) {
  const auto H = static_cast<std::size_t>(horizon);
  std::vector<double> sampled(H, 1.0);
  std::vector<int> failures_k(H, 0), solves_k(H, 0);
  tbb::enumerable_thread_specific<std::unique_ptr<IpoptOcpSolver>> solvers;
  // Parallel over horizons; each task solves all points with its thread's solver, so consecutive solves
  // share the horizon and Ipopt reuses its structures.
  tbb::parallel_for(tbb::blocked_range<int>(1, horizon + 1, 1), [&](const tbb::blocked_range<int>& r) {
    auto& solver = solvers.local();
    if (!solver) solver = std::make_unique<IpoptOcpSolver>();
    const ZeroTerminalCost zero;
    for (int k = r.begin(); k != r.end(); ++k) {
      const auto slot = static_cast<std::size_t>(k - 1);
      for (int j = 0; j < points.cols(); ++j) {
        const Vector x = points.col(j);
        const double l0 = problem.cost.state_part(x);
        if (!(l0 > 0.0)) continue;
        const OcpSolution sol = solver->solve(problem, zero, x, k);
        ++solves_k[slot];
        if (!is_usable(sol.status)) {
          ++failures_k[slot];
          continue;
        }
        sampled[slot] = std::max(sampled[slot], sol.objective / l0);
      }
    }
  });
  SampledGammas out{sampled, 0, 0};
  for (std::size_t k = 0; k < H; ++k) {
    out.failures += failures_k[k];
    out.solves += solves_k[k];
  }
  return out;
}

// The self-checks of the sampled recipe: usable solves, and the Riccati gamma_k cover the sampled ones.
void add_sampled_checks(NoneCertification& t, const SampledGammas& s) {
  t.c.checks.push_back({"ocp_solves_usable", s.failures == 0, -static_cast<double>(s.failures),
                        fmt::format("{} of {} OCP solves of the sampled recipe failed; margin = -failures",
                                    s.failures, s.solves)});
  double margin = kInf;
  bool covered = true;
  for (std::size_t k = 0; k < s.gamma.size() && k < t.gammas.size(); ++k) {
    margin = std::min(margin, (t.gammas[k] - s.gamma[k]) / t.gammas[k]);
    covered = covered && s.gamma[k] <= t.gammas[k] * (1.0 + 1e-6);
  }
  t.c.checks.push_back({"riccati_gammas_cover_samples", covered, margin,
                        "sampled gamma_k <= Riccati gamma_k (1 + 1e-6) for k <= ocp_horizon, i.e. the local "
                        "recipe behind `horizon` holds on the sampled part of Omega; margin = min_k "
                        "(gamma_k^riccati - gamma_k^sampled) / gamma_k^riccati"});
}

// Sampled recipe: V_k(x) / l(x, 0) from OCP solves at uniform and extremal points of Omega.
void sampled_recipe(NoneCertification& t) {
  const NoneOptionFields& o = t.o;
  const int n = t.problem.nx();
  const OmegaChoice omega = choose_omega(t.problem, o.omega, NoneStrategy::option_table().strategy());
  if (omega.automatic) t.c.set_auto("omega", omega.omega);
  SeededGenerator rng(o.seed);
  const Matrix uniform = uniform_cube_points(rng, n, omega.omega, o.ocp_samples);
  const Matrix extremal =
      riccati_extremal_points(t.A, t.B, t.problem.cost.Q(), t.problem.cost.R(), o.ocp_horizon, omega.omega);
  Matrix points(n, uniform.cols() + extremal.cols());
  points << uniform, extremal;
  const SampledGammas s = solve_sampled_gammas(t.problem, points, o.ocp_horizon);
  t.c.set("ocp_points", static_cast<double>(points.cols()),
          fmt::format(
              "{} uniform points of Omega plus {} extremal points (+-top eigenvector of (P_k, Q) for k in "
              "2, 3, 5, 8, ... and k = ocp_horizon, and of (P, Q), scaled onto the boundary of Omega)",
              uniform.cols(), extremal.cols()));
  t.c.set("ocp_solves", s.solves, "OCP solves of the sampled recipe");
  t.c.set("ocp_failures", s.failures, "solves whose status was not usable (left out of the maxima)");
  t.c.set("gamma_sampled_sup", *std::max_element(s.gamma.begin(), s.gamma.end()),
          fmt::format("max over k <= {} and the ocp_points of [-{}, {}]^nx of V_k(x) / l(x, 0) (OCP solves)",
                      o.ocp_horizon, omega.omega, omega.omega));
  try {
    const int n_sampled = horizon::grune_min_horizon(s.gamma);
    if (n_sampled > 0) {
      t.c.set(
          "horizon_sampled", n_sampled,
          "smallest N with alpha_N > 0 for the sampled gamma_k = max_x V_k(x) / l(x, 0) (docs/theory.md §6)");
    } else {
      t.notes.push_back(fmt::format("sampled recipe: no N <= {} has alpha_N > 0", o.ocp_horizon));
    }
  } catch (const Error& e) {
    t.notes.push_back(e.what());
  }
  add_sampled_checks(t, s);
}

// The Riccati iterates converge to the DARE solution.
void dare_convergence_check(NoneCertification& t) {
  const LqrSolution lqr = lqr_at_origin(t.problem);
  const double limit = lqr_local::max_generalized_eigenvalue(lqr.P, t.problem.cost.Q());
  const double rel = std::abs(t.gammas.back() - limit) / limit;
  t.c.checks.push_back({"riccati_converges_to_dare", rel <= 1e-8, 1e-8 - rel,
                        fmt::format("|gamma_K - lambda_max(Q^-1/2 P Q^-1/2)| / lambda_max = {:.3g} at K = {} "
                                    "(<= 1e-8 required; margin = 1e-8 - that)",
                                    rel, t.o.riccati_steps)});
}

// Runs `step`, turning a tcbench::Error into a note of the certificate.
template <class Step>
void noting_errors(NoneCertification& t, Step step) {
  try {
    step(t);
  } catch (const Error& e) {
    t.notes.push_back(e.what());
  }
}

}  // namespace

TrainedTerminal train_terminal(const Problem& problem, const NoneStrategy::Options& options) {
  const Stopwatch watch;
  TrainedTerminal t =
      detail::trained_terminal(NoneStrategy::option_table().strategy(), std::make_shared<ZeroTerminalCost>());
  Certificate& c = t.certificate;
  const Matrix& Q = problem.cost.Q();
  if (!detail::is_positive_definite(Q)) {
    c.horizon_source = "not computed: Q is not positive definite, so V_k / l(x, 0) is unbounded";
    return detail::with_offline_time(std::move(t), watch);
  }
  auto [A, B] = linearize_at_origin(*problem.system);
  std::vector<double> gammas = riccati_gammas(A, B, Q, problem.cost.R(), options.riccati_steps);
  c.bound = kGruneAlphaN;
  c.bound_set = "linearisation at the origin (local)";
  NoneCertification cert{problem, options, A, B, std::move(gammas), c, {}};
  riccati_recipe(cert);
  noting_errors(cert, lqr_decay_recipe);
  if (options.ocp_samples > 0) sampled_recipe(cert);
  noting_errors(cert, dare_convergence_check);
  for (const auto& note : cert.notes) c.horizon_source += "; note: " + note;
  return detail::with_offline_time(std::move(t), watch);
}

}  // namespace tcbench
