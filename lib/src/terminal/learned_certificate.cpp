#include "tcbench/terminal/learned_certificate.hpp"

#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>

#include "tcbench/error.hpp"
#include "tcbench/horizon.hpp"
#include "tcbench/lqr.hpp"
#include "tcbench/random.hpp"
#include "tcbench/terminal/sampling.hpp"
#include "terminal/bisection.hpp"

namespace tcbench {
namespace {

constexpr double kCheckTolerance = 1e-9;
constexpr double kInf = std::numeric_limits<double>::infinity();

struct Rollout {
  double ratio_max = 0.0;
  double v_over_l = 0.0;
  bool admissible = true;
  bool converged = true;
  bool skipped = false;
  int clipped_steps = 0;
};

}  // namespace

namespace {

// The saturated greedy rollout from x0 (l(x0, 0) = l0 > 0) behind estimate_gamma; x, u, uc, xn are scratch.
struct GreedyRollout {
  const Problem& problem;
  const TerminalCost& V;
  const GreedySolver& solver;
  int steps;
  bool tail;  // add the N' > T bound V / (1 - c)
  double c;
};

void roll_out(const GreedyRollout& g, double l0, Vector& x, Vector& u, Vector& uc, Vector& xn,
              GreedyWorkspace& ws, Rollout& out) {
  const System& sys = *g.problem.system;
  const double v0 = g.V.value(x);
  out.v_over_l = v0 / l0;
  out.ratio_max = out.v_over_l;
  u.setZero();
  double sum = 0.0, v_last = v0;
  bool clipped_last = false;
  for (int k = 0; k < g.steps; ++k) {
    const GreedyResult res = g.solver.solve(x, u, ws);  // u: unclipped, warm start of the next step
    if (!res.converged()) out.converged = false;
    if (!sys.state_box().contains(x)) out.admissible = false;
    uc = u.cwiseMax(sys.input_box().lower).cwiseMin(sys.input_box().upper);
    clipped_last = uc != u;
    if (clipped_last) ++out.clipped_steps;
    sum += g.problem.cost.value(x, uc);
    sys.step(x, uc, xn);
    x = xn;
    v_last = g.V.value(x);
    out.ratio_max = std::max(out.ratio_max, (sum + v_last) / l0);
    if (!std::isfinite(v_last)) {
      out.converged = false;
      out.ratio_max = kInf;
      break;
    }
    // Converged to the origin to round-off: the remaining terms no longer change the ratio.
    if (g.problem.cost.state_part(x) <= 1e-20 * l0 && std::abs(v_last) <= 1e-20 * std::abs(v0)) break;
  }
  // The tail bound needs the unsaturated greedy law from x_T on.
  if (clipped_last) out.admissible = false;
  if (g.tail && std::isfinite(v_last))
    out.ratio_max = std::max(out.ratio_max, (sum + v_last / (1.0 - g.c)) / l0);
}

GammaEstimate summarise(const std::vector<Rollout>& results, int rollout_steps, bool tail) {
  GammaEstimate est;
  est.rollout_steps = rollout_steps;
  est.tail_bound = tail;
  est.v_over_l_min = kInf;
  est.v_over_l_max = -kInf;
  for (const Rollout& r : results) {
    if (r.skipped) continue;
    ++est.probes;
    est.gamma = std::max(est.gamma, r.ratio_max);
    est.v_over_l_min = std::min(est.v_over_l_min, r.v_over_l);
    est.v_over_l_max = std::max(est.v_over_l_max, r.v_over_l);
    if (!r.admissible) ++est.inadmissible;
    if (!r.converged) ++est.solver_failures;
    if (r.clipped_steps > 0) ++est.saturated;
  }
  if (est.probes == 0) {
    est.v_over_l_min = est.v_over_l_max = 0.0;
  }
  return est;
}

}  // namespace

GammaEstimate estimate_gamma(const Problem& problem, const TerminalCost& V, const Matrix& probes,
                             int rollout_steps, double c, const GreedySettings& greedy) {
  const int nx = problem.nx(), nu = problem.nu();
  if (probes.rows() != nx) throw Error(fmt::format("estimate_gamma: probes must have {} rows", nx));
  if (rollout_steps < 0)
    throw Error(fmt::format("estimate_gamma: rollout_steps must be >= 0, got {}", rollout_steps));
  const bool tail = c >= 0.0 && c < 1.0;
  const GreedySolver solver(problem, V, greedy);
  const GreedyRollout rollout{problem, V, solver, rollout_steps, tail, c};
  std::vector<Rollout> results(static_cast<std::size_t>(probes.cols()));
  tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, probes.cols(), 4),
                    [&](const tbb::blocked_range<Eigen::Index>& r) {
                      GreedyWorkspace ws(nx, nu);
                      Vector x(nx), u(nu), uc(nu), xn(nx);
                      for (Eigen::Index j = r.begin(); j != r.end(); ++j) {
                        Rollout& out = results[static_cast<std::size_t>(j)];
                        x = probes.col(j);
                        const double l0 = problem.cost.state_part(x);
                        if (!(l0 > 0.0)) {
                          out.skipped = true;
                          continue;
                        }
                        roll_out(rollout, l0, x, u, uc, xn, ws, out);
                      }
                    });
  return summarise(results, rollout_steps, tail);
}

double ellipsoid_in_box(const Matrix& Q, const Box& box) {
  const auto n = Q.rows();
  if (box.dim() != n) throw Error("ellipsoid_in_box: dimension mismatch");
  const Eigen::LLT<Matrix> llt(Q);
  if (llt.info() != Eigen::Success) return 0.0;
  const Matrix Qinv = llt.solve(Matrix::Identity(n, n));
  double eps = kInf;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double m = std::min(box.upper(i), -box.lower(i));
    if (!(m > 0.0)) return 0.0;
    if (!std::isfinite(m)) continue;
    if (!(Qinv(i, i) > 0.0)) return 0.0;
    eps = std::min(eps, m * m / Qinv(i, i));
  }
  return eps;
}

namespace {

// The probe points of estimate_epsilon for eps = 1 (scaled by sqrt(eps)): unit points of the Q-metric
// (x'Qx = 1, x = L^-T z with Q = L L' and ||z|| = 1 for `directions` sphere points z), the maximisers of
// +-x_i and +-(K x)_r, then each of them once more at one uniformly drawn radius fraction.
Matrix epsilon_probe_base(const Problem& problem, int directions, std::uint64_t seed) {
  const int nx = problem.nx(), nu = problem.nu();
  const Eigen::LLT<Matrix> llt(problem.cost.Q());
  const Matrix Qinv = llt.solve(Matrix::Identity(nx, nx));
  SeededGenerator generator(seed);
  const Matrix z = sphere_points(generator, nx, 1.0, directions);
  std::vector<Vector> unit;
  for (Eigen::Index j = 0; j < z.cols(); ++j) unit.push_back(llt.matrixU().solve(Vector(z.col(j))));
  auto add_extreme = [&](const Vector& cvec) {
    const Vector d = Qinv * cvec;
    const double s = std::sqrt(cvec.dot(d));
    if (s > 0.0) {
      unit.push_back(d / s);
      unit.push_back(-d / s);
    }
  };
  for (int i = 0; i < nx; ++i) add_extreme(Vector::Unit(nx, i));
  try {
    const LqrSolution lqr = lqr_at_origin(problem);
    for (int r = 0; r < nu; ++r) add_extreme(lqr.K.row(r).transpose());
  } catch (const Error&) {
    // No stabilising LQR gain: the K directions are simply not probed.
  }
  const auto P = static_cast<Eigen::Index>(unit.size());
  Matrix base(nx, 2 * P);
  for (Eigen::Index j = 0; j < P; ++j) {
    base.col(j) = unit[static_cast<std::size_t>(j)];
    base.col(P + j) = generator.unit() * unit[static_cast<std::size_t>(j)];
  }
  return base;
}

// Whether every probe point of B_eps lies in X with its greedy input converged and in U.
bool admissible_ball(const Problem& problem, const TerminalCost& V, const Matrix& base, double eps,
                     const GreedySettings& greedy) {
  const System& sys = *problem.system;
  const Matrix X = std::sqrt(eps) * base;
  for (Eigen::Index j = 0; j < X.cols(); ++j) {
    if (!sys.state_box().contains(X.col(j))) return false;
  }
  const GreedyBatch batch = solve_greedy_batch(problem, V, X, nullptr, greedy);
  if (batch.failures > 0) return false;
  for (Eigen::Index j = 0; j < X.cols(); ++j) {
    if (!sys.input_box().contains(batch.u.col(j))) return false;
  }
  return true;
}

}  // namespace

EpsilonEstimate estimate_epsilon(const Problem& problem, const TerminalCost& V, const Box& omega,
                                 int directions, std::uint64_t seed, const GreedySettings& greedy) {
  if (directions < 0)
    throw Error(fmt::format("estimate_epsilon: directions must be >= 0, got {}", directions));
  const Matrix& Q = problem.cost.Q();
  EpsilonEstimate est;
  est.epsilon_omega = ellipsoid_in_box(Q, omega);
  est.epsilon_x = ellipsoid_in_box(Q, problem.system->state_box());
  if (!(est.epsilon_omega > 0.0)) return est;  // Q singular: no bounded sublevel set, epsilon = 0
  const Matrix base = epsilon_probe_base(problem, directions, seed);
  est.points = static_cast<int>(base.cols());
  const auto accept = [&](double eps) { return admissible_ball(problem, V, base, eps, greedy); };
  const double hi0 = std::min(est.epsilon_x, 1000.0 * est.epsilon_omega);
  if (accept(hi0)) {
    est.epsilon_d = hi0;
    est.d_at_upper_end = true;
  } else {
    const auto wide = [](double lo, double hi) { return hi - lo > 1e-3 * hi; };
    est.epsilon_d = detail::bisect_accepted(0.0, hi0, accept, wide, 60);
  }
  est.epsilon = std::min(est.epsilon_omega, est.epsilon_d);
  return est;
}

double max_state_cost_on_box(const StageCost& cost, const Box& box) {
  if (box.dim() != cost.nx()) throw Error("max_state_cost_on_box: dimension mismatch");
  if (!box.lower.allFinite() || !box.upper.allFinite()) {
    throw Error("vbar: the state box is unbounded, so max_X l(x, 0) does not exist; give vbar explicitly");
  }
  const Matrix V = box_vertices(box);
  double best = 0.0;
  for (Eigen::Index j = 0; j < V.cols(); ++j) best = std::max(best, cost.state_part(V.col(j)));
  return best;
}

std::vector<SelfCheck> lemma2_checks(const Problem& problem, const TerminalCost& V, double c,
                                     const Matrix& samples, const GreedySettings& greedy) {
  const GreedyBatch batch = solve_greedy_batch(problem, V, samples, nullptr, greedy);
  const System& sys = *problem.system;
  Vector xn(problem.nx());
  double worst_decrease = kInf, worst_lower = kInf;
  int used = 0;
  for (Eigen::Index j = 0; j < samples.cols(); ++j) {
    const double l0 = problem.cost.state_part(samples.col(j));
    if (!(l0 > 0.0)) continue;
    ++used;
    sys.step(samples.col(j), batch.u.col(j), xn);
    const double v = V.value(samples.col(j));
    const double lhs = V.value(xn) - v + (1.0 - c) * l0;
    const double m_dec = std::isfinite(lhs) ? -lhs / l0 : -kInf;
    const double m_low = std::isfinite(v) ? v / l0 - (1.0 - c) : -kInf;
    worst_decrease = std::min(worst_decrease, m_dec);
    worst_lower = std::min(worst_lower, m_low);
  }
  if (used == 0) worst_decrease = worst_lower = 0.0;
  std::vector<SelfCheck> out;
  out.push_back({"lemma2_decrease", worst_decrease >= -kCheckTolerance, worst_decrease,
                 fmt::format("V(f(x,h(x))) - V(x) + (1-c) l(x,0) <= 0 with c = {:.6g} on {} samples; margin "
                             "-(lhs)/l(x,0), docs/theory.md §2.1",
                             c, used)});
  out.push_back(
      {"lemma2_lower_bound", worst_lower >= -kCheckTolerance, worst_lower,
       fmt::format("V(x)/l(x,0) >= 1 - c on {} samples; margin min V/l - (1-c), docs/theory.md §2.1", used)});
  out.push_back({"greedy_converged", batch.failures == 0, -static_cast<double>(batch.failures),
                 fmt::format("inner solver converged at {} of {} samples (margin: -failures)",
                             samples.cols() - batch.failures, samples.cols())});
  return out;
}

namespace {

// "Omega = [-w, w]^n" for a uniform centred box, else the box's intervals.
std::string omega_set_text(const Box& omega) {
  const int n = omega.dim();
  const bool uniform = n > 0 && (omega.upper.array() == omega.upper(0)).all() &&
                       (omega.lower.array() == -omega.upper(0)).all();
  if (uniform) return box_set_text(omega.upper(0), n);
  std::string out = "Omega =";
  for (int i = 0; i < n; ++i)
    out += fmt::format("{} [{:.6g}, {:.6g}]", i == 0 ? "" : " x", omega.lower(i), omega.upper(i));
  return out;
}

// vbar of theory §5.1: the option, or max over X of l(x, 0).
double learned_vbar(const Problem& problem, const CertificationSettings& settings, Certificate& cert) {
  double vbar = 0.0;
  std::string vbar_how;
  if (settings.vbar) {
    vbar = *settings.vbar;
    vbar_how = "given as an option";
  } else {
    vbar = max_state_cost_on_box(problem.cost, problem.system->state_box());
    vbar_how =
        "default max over X of l(x,0) (at a vertex), the seed's plausible choice, docs/theory.md §9 item 1";
  }
  cert.set("vbar", vbar, vbar_how);
  return vbar;
}

// N_0 and the horizons of the seed's Theorem 5 in readings A and B, where the formula applies.
void set_seed_horizons(const GammaEstimate& g, const EpsilonEstimate& e, double vbar, double c,
                       Certificate& cert) {
  const bool applicable = g.gamma > 1.0 && std::isfinite(g.gamma) && e.epsilon > 0.0 && c >= 0.0 && c < 1.0;
  if (applicable) {
    try {
      cert.set("n0", horizon::n0(g.gamma, e.epsilon, vbar),
               "ceil(max{0, (vbar - gamma eps)/eps}), docs/theory.md §5.1");
      const int ha = horizon::seed_horizon(g.gamma, e.epsilon, vbar, c, horizon::Reading::kA);
      const int hb = horizon::seed_horizon(g.gamma, e.epsilon, vbar, c, horizon::Reading::kB);
      cert.set("horizon_a", ha, "N_vbar, reading A (gamma_star = max{gamma, vbar/eps}), docs/theory.md §5.2");
      cert.set("horizon_b", hb, "N_vbar, reading B (gamma_star = min{gamma, vbar/eps}), docs/theory.md §5.2");
      cert.horizon = hb;
      cert.horizon_source = fmt::format(
          "seed Theorem 5, reading B (docs/theory.md §5.2) with c = {:.6g}; reading A gives {}", c, ha);
    } catch (const Error& err) {
      cert.horizon.reset();
      cert.horizon_source = fmt::format("seed formula not evaluated: {}", err.what());
    }
  } else {
    cert.horizon.reset();
    cert.horizon_source = fmt::format(
        "seed formula does not apply (needs gamma > 1, epsilon > 0, 0 <= c < 1; got gamma = {:.6g}, "
        "epsilon = {:.6g}, c = {:.6g})",
        g.gamma, e.epsilon, c);
  }
}

}  // namespace

void certify_learned_terminal(const Problem& problem, const TerminalCost& V, double c,
                              const Matrix& gamma_probes, const Matrix& check_samples,
                              const CertificationSettings& settings, Certificate& cert) {
  const GammaEstimate g =
      estimate_gamma(problem, V, gamma_probes, settings.rollout_steps, c, settings.greedy);
  cert.set(
      "gamma", g.gamma,
      fmt::format("max over {} probes of the {}-step greedy rollout ratio (sum l + V)/l(x0,0){}, theory "
                  "§5.3 item 2, greedy law saturated to U (saturation active in {} rollouts); {} rollouts "
                  "left X or ended saturated, {} had inner-solver failures",
                  g.probes, g.rollout_steps, g.tail_bound ? " with the N'>T tail bound V/(1-c)" : "",
                  g.saturated, g.inadmissible, g.solver_failures));
  cert.set("v_over_l_min", g.v_over_l_min, fmt::format("min over {} probes of V(x)/l(x,0)", g.probes));
  cert.set("v_over_l_max", g.v_over_l_max, fmt::format("max over {} probes of V(x)/l(x,0)", g.probes));

  const EpsilonEstimate e = estimate_epsilon(problem, V, settings.omega, settings.epsilon_directions,
                                             settings.seed + 0x9e3779b9ULL, settings.greedy);
  cert.set("epsilon", e.epsilon, "min{epsilon_omega, epsilon_d}, docs/theory.md §5.3");
  cert.set("epsilon_omega", e.epsilon_omega, "largest {x'Qx <= eps} inside Omega: min_i omega_i^2/(Q^-1)_ii");
  cert.set("epsilon_d", e.epsilon_d,
           fmt::format("bisection: x in X and greedy h(x) in U at {} probe points of B_eps{}", e.points,
                       e.d_at_upper_end ? fmt::format(" (reached the upper end {:.6g})", e.epsilon_d) : ""));

  const double vbar = learned_vbar(problem, settings, cert);
  if (!settings.vbar) cert.set_auto("vbar", vbar);
  set_seed_horizons(g, e, vbar, c, cert);
  cert.bound = kSeedTheorem5ReadingB;
  cert.bound_set = omega_set_text(settings.omega);

  for (SelfCheck& chk : lemma2_checks(problem, V, c, check_samples, settings.greedy)) {
    cert.checks.push_back(std::move(chk));
  }
  cert.checks.push_back(
      {"gamma_rollouts_admissible", g.inadmissible == 0 && g.solver_failures == 0,
       -static_cast<double>(g.inadmissible + g.solver_failures),
       fmt::format(
           "{} of {} saturated greedy rollouts left X or were still saturated at step "
           "T, {} had solver failures (where any do, gamma is not a certified bound, docs/theory.md §5.3)",
           g.inadmissible, g.probes, g.solver_failures)});
}

}  // namespace tcbench
