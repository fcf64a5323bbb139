#include "tcbench/terminal/lqr_strategy.hpp"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <utility>
#include <vector>

#include "tcbench/error.hpp"
#include "tcbench/horizon.hpp"
#include "tcbench/lqr.hpp"
#include "tcbench/random.hpp"
#include "tcbench/stopwatch.hpp"
#include "tcbench/terminal/auto_defaults.hpp"
#include "tcbench/terminal/local_lqr_analysis.hpp"
#include "tcbench/terminal/sampling.hpp"
#include "terminal/strategy_support.hpp"

namespace tcbench {

const OptionTable<LqrOptionFields>& option_table_of(std::type_identity<LqrOptionFields>) {
  using O = LqrOptionFields;
  static const OptionTable<O> table(
      "lqr", "V_f = x'Px, P the DARE solution of the linearisation at the origin",
      {auto_option<O>("omega",
                      fmt::format("{}; half-width of Omega = [-omega, omega]^nx where c_lqr is measured",
                                  kAutoOmegaRule),
                      &O::omega, positive()),
       integer_option<O>("samples", "1000",
                         "uniform evaluation points of Omega for c_lqr (plus the 2^nx vertices)", &O::samples,
                         at_least(0)),
       integer_option<O>("refine", "8",
                         "number of largest-defect samples refined by a local pattern search (0 = off)",
                         &O::refine, at_least(0)),
       integer_option<O>("check_samples", "1000",
                         "independent uniform points of Omega for the decrease self-check", &O::check_samples,
                         at_least(1)),
       seed_option<O>("seed", "1", "seed of the evaluation points (the check points use a derived seed)",
                      &O::seed),
       vbar_option<O>("vbar",
                      "vbar of the seed's Theorem 5; 'auto' = max over the state box of l(x, 0) "
                      "(docs/theory.md §9 item 1)",
                      &O::vbar, /*says_value=*/true)},
      /*listing=*/{},
      /*check_order=*/{"omega", "samples", "check_samples", "refine", "seed", "vbar"});
  return table;
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Decrease defect of x'Px along the LQR law on the model, relative to l(x, 0), with its round-off scale.
struct Defect {
  double ratio = 0.0;
  double roundoff = 0.0;
  bool valid = false;
};

Defect lqr_defect(const Problem& problem, const LqrSolution& lqr, const VectorView& x) {
  Defect d;
  const double l0 = problem.cost.state_part(x);
  if (!(l0 > 0.0)) return d;
  const Vector u = lqr.K * x;
  const Vector xn = problem.system->f(x, u);
  const double vn = xn.dot(lqr.P * xn), v = x.dot(lqr.P * x), l = problem.cost.value(x, u);
  d.ratio = (vn - v + l) / l0;
  d.roundoff = 64.0 * std::numeric_limits<double>::epsilon() * (std::abs(vn) + std::abs(v) + l) / l0;
  d.valid = std::isfinite(d.ratio);
  if (!d.valid) d.ratio = kInf;
  return d;
}

// The defects at the evaluation samples: uniform points of Omega, then its vertices (none for nx > 20).
struct SampledDefects {
  Matrix points;
  Eigen::Index vertices = 0;
  std::vector<std::pair<double, int>> ranked;  // (ratio, column)
  double c_sampled = -kInf;
  double gamma_sampled = 0.0;  // max of x'Px / l(x, 0)
  int invalid = 0;             // samples where the model was not finite
};

SampledDefects sample_defects(const Problem& problem, const LqrSolution& lqr, const LqrOptionFields& o,
                              double omega) {
  const int n = problem.nx();
  const Matrix vertices = n > 20 ? Matrix(n, 0) : box_vertices(Box::uniform(n, -omega, omega));
  SeededGenerator rng(o.seed);
  SampledDefects s;
  s.vertices = vertices.cols();
  s.points.resize(n, o.samples + vertices.cols());
  s.points << uniform_cube_points(rng, n, omega, o.samples), vertices;
  for (int j = 0; j < s.points.cols(); ++j) {
    const Defect d = lqr_defect(problem, lqr, s.points.col(j));
    if (!d.valid) ++s.invalid;
    s.ranked.emplace_back(d.ratio, j);
    const double l0 = problem.cost.state_part(s.points.col(j));
    if (l0 > 0.0)
      s.gamma_sampled = std::max(s.gamma_sampled, s.points.col(j).dot(lqr.P * s.points.col(j)) / l0);
  }
  for (const auto& r : s.ranked) s.c_sampled = std::max(s.c_sampled, r.first);
  return s;
}

// The largest defect a projected coordinate pattern search in Omega finds from x (defect `best`).
double refine_defect(const Problem& problem, const LqrSolution& lqr, double omega, Vector x, double best) {
  for (double step = 0.25 * omega; step >= 1e-6 * omega;) {
    bool improved = false;
    for (int i = 0; i < x.size() && !improved; ++i) {
      for (double sign : {1.0, -1.0}) {
        Vector y = x;
        y(i) = std::clamp(y(i) + sign * step, -omega, omega);
        const Defect d = lqr_defect(problem, lqr, y);
        if (d.valid && d.ratio > best) {
          best = d.ratio;
          x = y;
          improved = true;
          break;
        }
      }
    }
    if (!improved) step *= 0.5;
  }
  return best;
}

// c_lqr: the sampled maximum refined from the `refine` largest samples (theory §5.3 item 3).
double refined_c_lqr(const Problem& problem, const LqrSolution& lqr, const LqrOptionFields& o, double omega,
                     SampledDefects& s) {
  double c_lqr = s.c_sampled;
  if (o.refine <= 0 || s.invalid != 0) return c_lqr;
  std::sort(s.ranked.begin(), s.ranked.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  const std::size_t starts = std::min(s.ranked.size(), static_cast<std::size_t>(o.refine));
  for (std::size_t k = 0; k < starts; ++k) {
    c_lqr = std::max(c_lqr,
                     refine_defect(problem, lqr, omega, s.points.col(s.ranked[k].second), s.ranked[k].first));
  }
  return c_lqr;
}

// The certificate under construction and the constants its steps hand on.
struct LqrCertification {
  const Problem& problem;
  const LqrOptionFields& o;
  const LqrSolution& lqr;
  Certificate& c;
  OmegaChoice omega;
  double c_lqr = 0.0, c_used = 0.0, gamma = 0.0, eps = 0.0, vbar = 0.0;
};

void set_dare_constants(Certificate& c, const LqrSolution& lqr) {
  const Eigen::VectorXd eig = Eigen::SelfAdjointEigenSolver<Matrix>(lqr.P).eigenvalues();
  c.set("lambda_min_P", eig.minCoeff(), "smallest eigenvalue of the DARE solution P");
  c.set("lambda_max_P", eig.maxCoeff(), "largest eigenvalue of P");
  c.set("spectral_radius", lqr.closed_loop_spectral_radius, "max |eig(A + BK)| of the linearisation");
  c.set("dare_residual", lqr.residual, "Frobenius norm of the Riccati residual at P");
}

// c_lqr and gamma from the evaluation samples.
void set_decrease_constants(LqrCertification& t, const SampledDefects& s) {
  const LqrOptionFields& o = t.o;
  Certificate& c = t.c;
  t.c_used = std::max(t.c_lqr, 0.0);
  c.set("omega", t.omega.omega,
        t.omega.automatic ? fmt::format("Omega = [-omega, omega]^nx, omega = {}", kAutoOmegaRule)
                          : "Omega = [-omega, omega]^nx (option omega)");
  if (t.omega.automatic) c.set_auto("omega", t.omega.omega);
  c.set("c_lqr_sampled", s.c_sampled,
        fmt::format(
            "max over {} uniform points and {} vertices of Omega of [V_f(f(x, Kx)) - V_f(x) + l(x, Kx)] / "
            "l(x, 0) (decrease defect of x'Px on the model; 0 for a linear model)",
            o.samples, s.vertices));
  c.set("c_lqr", t.c_lqr,
        fmt::format(
            "c_lqr_sampled refined by a projected coordinate search in Omega from the {} largest samples",
            o.refine));
  c.set("c_used", t.c_used, "max(c_lqr, 0), the c of the seed's Theorem 5");
  t.gamma = lqr_local::max_generalized_eigenvalue(t.lqr.P, t.problem.cost.Q());
  c.set("gamma", t.gamma,
        "sup_x x'Px / l(x, 0) = lambda_max(Q^-1/2 P Q^-1/2) (exact; Assumption 3 at N = 0)");
  c.set("gamma_sampled", s.gamma_sampled, "max over the evaluation samples of x'Px / l(x, 0)");
  if (t.c_used < 1.0) {
    c.set("gamma_uniform", t.gamma / (1.0 - t.c_used),
          "gamma / (1 - c_used): bound of V_N' / l for all N' along admissible K-rollouts (docs/theory.md "
          "§5.3 item "
          "4); "
          "reported only");
  }
}

// epsilon (theory §5.3) and vbar.
void set_ball_constants(LqrCertification& t) {
  const Matrix& Q = t.problem.cost.Q();
  const System& sys = *t.problem.system;
  const double eps_omega =
      lqr_local::epsilon_in_box(Q, Box::uniform(t.problem.nx(), -t.omega.omega, t.omega.omega));
  const double eps_one = lqr_local::epsilon_one_step(Q, t.lqr.K, sys.state_box(), sys.input_box());
  t.eps = std::min(eps_omega, eps_one);
  t.c.set("epsilon_omega", eps_omega,
          "largest eps with B_eps inside Omega (docs/theory.md §5.3, epsilon item 1)");
  t.c.set("epsilon_one_step", eps_one, "largest eps with (x, Kx) in X x U on B_eps (exact, Assumption 4)");
  t.c.set("epsilon", t.eps, "min{epsilon_omega, epsilon_one_step} (docs/theory.md §5.3)");
  t.vbar = t.o.vbar.value_or(lqr_local::max_state_cost(Q, sys.state_box()));
  t.c.set("vbar", t.vbar,
          t.o.vbar ? "option vbar" : "max over the state box of l(x, 0) (default; docs/theory.md §9 item 1)");
  if (!t.o.vbar) t.c.set_auto("vbar", t.vbar);
}

// The seed's Theorem 5 with c = c_used, where it applies.
void set_horizon(LqrCertification& t, int invalid) {
  Certificate& c = t.c;
  if (invalid > 0) {
    c.horizon_source =
        fmt::format("not computed: the model was not finite at {} evaluation samples", invalid);
    return;
  }
  if (!(t.c_used < 1.0)) {
    c.horizon_source =
        fmt::format("not computed: c_lqr = {:.6g} >= 1, x'Px does not decrease along Kx on Omega", t.c_lqr);
    return;
  }
  try {
    c.set("n0", horizon::n0(t.gamma, t.eps, t.vbar),
          "N_0 = ceil(max{0, (vbar - gamma eps) / eps}) (docs/theory.md §5.1)");
    c.horizon = horizon::seed_horizon(t.gamma, t.eps, t.vbar, t.c_used, horizon::Reading::kB);
    c.set("horizon_reading_A", horizon::seed_horizon(t.gamma, t.eps, t.vbar, t.c_used, horizon::Reading::kA),
          "the seed's Theorem 5 as printed (reading A, docs/theory.md §5.2)");
    c.horizon_source =
        "seed's Theorem 5, reading B (docs/theory.md §5.2): horizon::seed_horizon(gamma, epsilon, vbar, "
        "c_used, kB) "
        "with c = c_lqr (docs/theory.md §3's argument)";
  } catch (const Error& e) {
    c.horizon.reset();
    c.horizon_source = fmt::format("not computed: {}", e.what());
  }
}

// Self-check "decrease_on_check_samples" on independent uniform points of Omega.
void add_decrease_check(LqrCertification& t) {
  const LqrOptionFields& o = t.o;
  SeededGenerator rng(detail::check_seed(o.seed));
  const Matrix check = uniform_cube_points(rng, t.problem.nx(), t.omega.omega, o.check_samples);
  double worst = kInf;
  bool passed = true;
  int evaluated = 0;
  for (int j = 0; j < check.cols(); ++j) {
    const Defect d = lqr_defect(t.problem, t.lqr, check.col(j));
    if (t.problem.cost.state_part(check.col(j)) <= 0.0) continue;
    ++evaluated;
    worst = std::min(worst, t.c_lqr - d.ratio);
    passed = passed && d.valid && d.ratio <= t.c_lqr + d.roundoff;
  }
  t.c.checks.push_back(
      {"decrease_on_check_samples", passed, worst,
       fmt::format("[V_f(f(x, Kx)) - V_f(x) + l(x, Kx)] / l(x, 0) <= c_lqr on {} independent uniform "
                   "points of Omega (round-off allowance 64 eps_mach (|V_f(x+)| + |V_f(x)| + l) / "
                   "l(x, 0)); margin = min_x (c_lqr - ratio)",
                   evaluated)});
}

}  // namespace

TrainedTerminal train_terminal(const Problem& problem, const LqrStrategy::Options& options) {
  const Stopwatch watch;
  const LqrSolution lqr = lqr_at_origin(problem);
  TrainedTerminal t = detail::trained_terminal(LqrStrategy::option_table().strategy(),
                                               std::make_shared<QuadraticTerminalCost>(lqr.P));
  Certificate& c = t.certificate;
  set_dare_constants(c, lqr);
  if (!detail::is_positive_definite(problem.cost.Q())) {
    c.horizon_source = "not computed: Q is not positive definite, so x'Px / l(x, 0) is unbounded";
    return detail::with_offline_time(std::move(t), watch);
  }
  const OmegaChoice omega = choose_omega(problem, options.omega, LqrStrategy::option_table().strategy());
  c.bound = kSeedTheorem5ReadingB;
  c.bound_set = box_set_text(omega.omega, problem.nx());
  SampledDefects samples = sample_defects(problem, lqr, options, omega.omega);
  LqrCertification cert{problem, options, lqr, c, omega};
  cert.c_lqr = refined_c_lqr(problem, lqr, options, omega.omega, samples);
  set_decrease_constants(cert, samples);
  set_ball_constants(cert);
  set_horizon(cert, samples.invalid);
  add_decrease_check(cert);
  return detail::with_offline_time(std::move(t), watch);
}

}  // namespace tcbench
