#include "tcbench/terminal/lqr_finite_tail_strategy.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "tcbench/error.hpp"
#include "tcbench/horizon.hpp"
#include "tcbench/lqr.hpp"
#include "tcbench/stopwatch.hpp"
#include "tcbench/terminal/local_lqr_analysis.hpp"
#include "tcbench/terminal/lqr_finite_tail_cost.hpp"
#include "terminal/strategy_support.hpp"

namespace tcbench {

const OptionTable<LqrFiniteTailOptionFields>& option_table_of(std::type_identity<LqrFiniteTailOptionFields>) {
  using O = LqrFiniteTailOptionFields;
  const auto epsilon_source = [](const std::string& v) -> Complaint {
    if (v == "sampled" || v == "invariant-ellipsoid") return std::nullopt;
    return fmt::format("must be 'sampled' or 'invariant-ellipsoid', got '{}'", v);
  };
  static const OptionTable<O> table(
      "lqr-tail", "Kohler-Allgower finite tail: cost of M steps of u = Kx on the model",
      {auto_option<O>("tail",
                      "auto: smallest M >= 1 with C rho^M <= 1 for the C, rho measured here, docs/theory.md "
                      "§8.2; tail length M >= 1",
                      &O::tail, at_least(1)),
       vbar_option<O>(
           "vbar",
           "vbar of docs/theory.md §4.3; 'auto' = max over the state box of l(x, 0) (the plausible choice of "
           "docs/theory.md §9 item 1)",
           &O::vbar, /*says_value=*/true),
       integer_option<O>(
           "samples", "1000",
           "random probe points of B_eps for epsilon, C and rho (plus 2(nx+nu+1) extremal points)",
           &O::samples, at_least(0)),
       integer_option<O>("check_samples", "1000", "independent random points of B_eps for the self-checks",
                         &O::check_samples, at_least(1)),
       seed_option<O>("seed", "1", "seed of the probe points (the check points use a derived seed)",
                      &O::seed),
       integer_option<O>("rho_grid", "200", "grid points for rho in (rho(A_K)^2, 1)", &O::rho_grid,
                         at_least(1)),
       integer_option<O>("max_steps", "10000", "longest simulated K-trajectory", &O::max_steps, at_least(1)),
       number_option<O>(
           "decay", "1e-12",
           "a trajectory stops once its stage cost has decayed by this factor (docs/theory.md §4.2)",
           &O::decay, inside_unit_interval()),
       number_option<O>("epsilon_tol", "1e-3", "relative bracket width at which the epsilon bisection stops",
                        &O::epsilon_tol, inside_unit_interval()),
       option<O>("epsilon_source", "sampled",
                 "epsilon entering the horizon: 'sampled' (trajectory bisection) or 'invariant-ellipsoid'",
                 &O::epsilon_source, &OptionReader::text, ValueCheck<std::string>(epsilon_source))});
  return table;
}

namespace {

using lqr_local::RolloutSettings;
using lqr_local::RolloutSummary;

// The certificate under construction and what its steps hand on to each other.
struct TailCertification {
  const Problem& problem;
  const LqrFiniteTailOptionFields& o;
  const LqrSolution& lqr;
  Certificate& c;
  int tail = 0;  // M: the option, or its auto value once C and rho are known
  double rho_min = 0.0;
  double eps_one_step = 0.0;
  double eps_ellipsoid = 0.0;
  Matrix probes{};  // unit-ellipsoid probes of epsilon and C
  double eps = 0.0;
  bool sampled = true;  // epsilon from the sampled trajectories
  lqr_local::DecayFit fit{};
};

// The constant `tail`, first in the certificate (so that the column order does not depend on the
// option): NaN while an auto M is not yet known (tail 0), then M and its auto record.
void set_tail_constant(TailCertification& t) {
  const bool known = t.tail > 0;
  t.c.set("tail", known ? t.tail : std::numeric_limits<double>::quiet_NaN(),
          t.o.tail ? "tail length M (option tail)"
                   : "tail length M = max(1, tail_min), the auto rule of docs/theory.md §8.2");
  if (!t.o.tail && known) t.c.set_auto("tail", t.tail);
}

// Constants of the linearised loop and the closed-form epsilons; false when the certificate ends there.
bool linear_constants(TailCertification& t) {
  const LqrSolution& lqr = t.lqr;
  const Matrix& Q = t.problem.cost.Q();
  const System& sys = *t.problem.system;
  t.rho_min = lqr.closed_loop_spectral_radius * lqr.closed_loop_spectral_radius;
  set_tail_constant(t);  // NaN until an auto M is known; first, so that the column order stays
  t.c.set("spectral_radius", lqr.closed_loop_spectral_radius, "max |eig(A + BK)| of the linearisation");
  t.c.set("rho_min", t.rho_min, "rho(A + BK)^2, lower end of the rho grid (docs/theory.md §4.2 step 1)");
  if (!detail::is_positive_definite(Q)) {
    t.c.horizon_source = "not computed: Q is not positive definite, so B_eps = {x'Qx <= eps} is unbounded";
    return false;
  }
  const double eps_one = lqr_local::epsilon_one_step(Q, lqr.K, sys.state_box(), sys.input_box());
  t.eps_ellipsoid = lqr_local::epsilon_invariant_ellipsoid(Q, lqr.P, lqr.K, sys.state_box(), sys.input_box());
  t.c.set("epsilon_one_step", eps_one, "largest eps with (x, Kx) in X x U on B_eps (exact, closed form)");
  t.c.set(
      "epsilon_invariant_ellipsoid", t.eps_ellipsoid,
      "largest eps with B_eps inside the admissible invariant ellipsoid {x'Px <= c} of the linearised loop "
      "(docs/theory.md §4.2 step 3)");
  if (!std::isfinite(eps_one)) {
    t.c.horizon_source = "not computed: the constraints do not bound B_eps (unbounded boxes)";
    return false;
  }
  t.eps_one_step = eps_one;
  return true;
}

// epsilon by bisection on the probe trajectories, or the invariant ellipsoid's; false when none > 0.
bool choose_epsilon(TailCertification& t) {
  const LqrFiniteTailOptionFields& o = t.o;
  t.probes = lqr_local::unit_ellipsoid_probes(t.problem.cost, t.lqr.K, o.samples, o.seed, /*extremal=*/true);
  const RolloutSettings rollout{o.max_steps, o.decay, /*stop_on_violation=*/true};
  // Upper end slightly inside epsilon_one_step: there the extremal probes touch the input bounds exactly,
  // and round-off alone would decide whether they count as admissible.
  const double eps_upper = t.eps_one_step * (1.0 - 1e-12);
  const lqr_local::EpsilonSearch search =
      lqr_local::bisect_epsilon(t.problem, t.lqr.K, t.probes, eps_upper, o.epsilon_tol, rollout);
  t.c.set("epsilon_sampled", search.epsilon,
          fmt::format(
              "bisection: largest eps whose {} sampled K-trajectories from B_eps stay in X x U and decay "
              "({} bisection steps{})",
              t.probes.cols(), search.iterations, search.at_upper_end ? ", upper end epsilon_one_step" : ""));
  t.sampled = o.epsilon_source == "sampled";
  t.eps = t.sampled ? search.epsilon : t.eps_ellipsoid;
  t.c.set("epsilon", t.eps,
          t.sampled ? "= epsilon_sampled (option epsilon_source)"
                    : "= epsilon_invariant_ellipsoid (option epsilon_source)");
  if (!(t.eps > 0.0)) {
    t.c.horizon_source = "not computed: no admissible epsilon > 0 found";
    return false;
  }
  return true;
}

// C and rho from the probe trajectories at epsilon, and the constants derived from them.
void fit_decay_constants(TailCertification& t) {
  const LqrFiniteTailOptionFields& o = t.o;
  const RolloutSettings rollout{o.max_steps, o.decay, /*stop_on_violation=*/false};
  const RolloutSummary fit_runs =
      lqr_local::simulate_lqr(t.problem, t.lqr.K, std::sqrt(t.eps) * t.probes, rollout);
  t.fit = lqr_local::fit_decay(fit_runs.max_ratio, t.rho_min, o.rho_grid);
  t.c.set("C", t.fit.C,
          fmt::format(
              "max over {} probe points of B_eps and k <= {} of l(xi_k, K xi_k) / (rho^k l(x, 0)), nonlinear "
              "simulation (docs/theory.md §4.2 step 2)",
              fit_runs.trajectories, fit_runs.longest - 1));
  t.c.set("rho", t.fit.rho,
          fmt::format("grid of {} points in (rho_min, 1) minimising gamma (docs/theory.md §4.2 step 1)",
                      o.rho_grid));
  t.c.set("gamma", t.fit.gamma, "C / (1 - rho) (docs/theory.md §4.3)");
  {
    auto [A, B] = linearize_at_origin(*t.problem.system);
    const Matrix A_K = A + B * t.lqr.K;
    const Matrix W = t.problem.cost.Q() + t.lqr.K.transpose() * t.problem.cost.R() * t.lqr.K;
    const std::vector<double> linear =
        lqr_local::linear_decay_ratios(A_K, W, t.problem.cost.Q(), o.max_steps, o.decay);
    t.c.set(
        "C_linear", lqr_local::decay_constant(linear, t.fit.rho),
        "exact C(rho) of the linearisation at the same rho: sup_k rho^-k ||W^1/2 A_K^k Q^-1/2||^2 (theory "
        "§4.2)");
  }
  const int tail_min = lqr_local::min_tail(t.fit.C, t.fit.rho);
  if (!o.tail) t.tail = std::max(1, tail_min);
  t.c.set("C_rho_M", t.fit.C * std::pow(t.fit.rho, t.tail),
          "C rho^M; the tail term of N_KA(M) is ln(C rho^M gamma) (docs/theory.md §4.3)");
  t.c.set("tail_min", tail_min, "smallest M with C rho^M <= 1 (docs/theory.md §4.4)");
}

// vbar, N_0 and the horizon N_KA(M) of theory §4.3.
void set_horizon(TailCertification& t) {
  const LqrFiniteTailOptionFields& o = t.o;
  Certificate& c = t.c;
  const double vbar =
      o.vbar.value_or(lqr_local::max_state_cost(t.problem.cost.Q(), t.problem.system->state_box()));
  c.set("vbar", vbar,
        o.vbar ? "option vbar" : "max over the state box of l(x, 0) (default; docs/theory.md §9 item 1)");
  if (!o.vbar) c.set_auto("vbar", vbar);
  try {
    c.set("n0", horizon::n0(t.fit.gamma, t.eps, vbar),
          "N_0 = ceil(max{0, (vbar - gamma eps) / eps}) (docs/theory.md §4.3)");
    c.horizon = horizon::ka_horizon(t.fit.C, t.fit.rho, t.eps, vbar, t.tail);
    c.horizon_source = fmt::format(
        "N_KA(M) = horizon::ka_horizon(C, rho, epsilon, vbar, M = {}), docs/theory.md §4.3; "
        "epsilon from {}",
        t.tail, t.sampled ? "sampled trajectories" : "the invariant ellipsoid");
    if (t.sampled && t.eps_ellipsoid <= t.eps) {
      // B_eps_ellipsoid lies inside B_eps, so C and rho remain valid there.
      c.set("horizon_invariant_ellipsoid",
            horizon::ka_horizon(t.fit.C, t.fit.rho, t.eps_ellipsoid, vbar, t.tail),
            "N_KA(M) with epsilon = epsilon_invariant_ellipsoid and the same C, rho");
    }
  } catch (const Error& e) {
    c.horizon.reset();
    c.horizon_source = fmt::format("not computed: {}", e.what());
  }
}

// "decay_bound" and "trajectories_admissible" on an independent sample of B_eps.
void add_self_checks(TailCertification& t) {
  const LqrFiniteTailOptionFields& o = t.o;
  const Matrix check_points =
      std::sqrt(t.eps) * lqr_local::unit_ellipsoid_probes(t.problem.cost, t.lqr.K, o.check_samples,
                                                          detail::check_seed(o.seed), false);
  const RolloutSettings rollout{o.max_steps, o.decay, /*stop_on_violation=*/false};
  const RolloutSummary check = lqr_local::simulate_lqr(t.problem, t.lqr.K, check_points, rollout);
  const double c_check = lqr_local::decay_constant(check.max_ratio, t.fit.rho);
  const double decay_margin = 1.0 - c_check / t.fit.C;
  t.c.checks.push_back(
      {"decay_bound", decay_margin >= 0.0 && check.nonfinite == 0, decay_margin,
       fmt::format("l(xi_k, K xi_k) <= C rho^k l(x, 0) on {} independent points of B_eps (k <= {}); margin = "
                   "min over x, k of 1 - l_k / (C rho^k l(x, 0)); the check points alone need C = {:.6g}",
                   check.trajectories, check.longest - 1, c_check)});
  t.c.checks.push_back(
      {"trajectories_admissible", check.all_admissible(), -check.max_violation,
       fmt::format(
           "K-trajectories from {} independent points of B_eps: {} left X x U, {} did not decay within {} "
           "steps, {} became non-finite; margin = -(largest constraint violation)",
           check.trajectories, check.inadmissible, check.undecayed, o.max_steps, check.nonfinite)});
}

// tail = auto where the certificate ended before C and rho: the exact C, rho of the linearised loop (the
// limit of the measured ones as eps -> 0), which need only Q positive definite.
int fallback_tail(const TailCertification& t) {
  const Matrix& Q = t.problem.cost.Q();
  if (!detail::is_positive_definite(Q)) {
    throw Error(LqrFiniteTailStrategy::option_table().message(
        "tail", "= auto needs C and rho, which need Q positive definite; set tail"));
  }
  auto [A, B] = linearize_at_origin(*t.problem.system);
  const Matrix W = Q + t.lqr.K.transpose() * t.problem.cost.R() * t.lqr.K;
  const lqr_local::DecayFit fit =
      lqr_local::fit_decay(lqr_local::linear_decay_ratios(A + B * t.lqr.K, W, Q, t.o.max_steps, t.o.decay),
                           t.rho_min, t.o.rho_grid);
  return std::max(1, lqr_local::min_tail(fit.C, fit.rho));
}

}  // namespace

TrainedTerminal train_terminal(const Problem& problem, const LqrFiniteTailStrategy::Options& options) {
  const Stopwatch watch;
  const LqrSolution lqr = lqr_at_origin(problem);
  const std::string& strategy = LqrFiniteTailStrategy::option_table().strategy();
  TrainedTerminal t = detail::trained_terminal(strategy, nullptr);
  t.certificate.bound = kKohlerAllgowerTail;
  // tail 0 until an auto M is known: the constant holds NaN meanwhile.
  TailCertification cert{problem, options, lqr, t.certificate, options.tail.value_or(0)};
  // The constants C, rho, epsilon do not depend on M, so an auto M can be taken from them.
  const bool fitted = linear_constants(cert) && choose_epsilon(cert);
  if (fitted) {
    t.certificate.bound_set = ball_set_text(cert.eps);
    fit_decay_constants(cert);
  } else if (!options.tail) {
    cert.tail = fallback_tail(cert);
  }
  set_tail_constant(cert);
  t.cost = std::make_shared<LqrFiniteTailCost>(problem.system, problem.cost, lqr.K, cert.tail);
  if (fitted) {
    set_horizon(cert);
    add_self_checks(cert);
  }
  return detail::with_offline_time(std::move(t), watch);
}

}  // namespace tcbench
