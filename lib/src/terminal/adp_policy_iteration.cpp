#include "tcbench/terminal/adp_policy_iteration.hpp"

#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <Eigen/QR>
#include <cmath>

#include "tcbench/error.hpp"
#include "tcbench/lqr.hpp"
#include "tcbench/stopwatch.hpp"
#include "tcbench/terminal/basis_terminal_cost.hpp"
#include "tcbench/terminal/learned_certificate.hpp"
#include "tcbench/terminal/sampling.hpp"
#include "terminal/learning_common.hpp"

namespace tcbench {
namespace {

constexpr const char* kName = "adp-pi";

void require(bool ok, const char* field, const std::string& what) {
  if (!ok) throw Error(fmt::format("strategy 'adp-pi': option '{}' {}", field, what));
}

// Successor states f(x, u) and stage costs l(x, u) per column.
void successors(const Problem& p, const Matrix& X, const Matrix& U, Matrix& Xp, Vector& l) {
  Xp.resize(X.rows(), X.cols());
  l.resize(X.cols());
  tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, X.cols(), 32),
                    [&](const tbb::blocked_range<Eigen::Index>& r) {
                      Vector xn(p.nx());
                      for (Eigen::Index j = r.begin(); j != r.end(); ++j) {
                        p.system->step(X.col(j), U.col(j), xn);
                        Xp.col(j) = xn;
                        l(j) = p.cost.value(X.col(j), U.col(j));
                      }
                    });
}

struct Admissibility {
  bool converged = false;
  bool left_omega = false;
};

}  // namespace

void AdpPolicyIteration::Options::validate() const {
  validate_shared(kName);
  require(tolerance > 0.0 && std::isfinite(tolerance), "tolerance",
          fmt::format("must be positive, got {}", tolerance));
  require(max_iterations >= 1, "max_iterations", fmt::format("must be >= 1, got {}", max_iterations));
  require(admissibility_steps >= 1, "admissibility_steps",
          fmt::format("must be >= 1, got {}", admissibility_steps));
  require(!initial_gain || initial_gain->allFinite(), "initial_gain", "must be finite");
}

const std::vector<OptionInfo>& AdpPolicyIteration::option_infos() {
  static const std::vector<OptionInfo> infos = learned_option_infos(
      {.train_samples = "i.i.d. uniform training samples on Omega (Bellman-residual fit)",
       .eval_samples = "i.i.d. uniform evaluation samples on Omega (c_pi, stop test, checks, gamma)",
       .newton_max = "Newton iterations of the greedy policy improvement"},
      {{"tolerance", "1e-3", "stop when max_E |V^i - V^(i-1)| / l(x,0) <= tolerance (theory §3 step 3)"},
       {"max_iterations", "50", "policy-iteration limit"},
       {"admissibility_steps", "3000", "simulation length of the initial-law admissibility check"}});
  return infos;
}

AdpPolicyIteration::Options AdpPolicyIteration::from(const OptionReader& r) {
  Options o;
  o.read_shared(kName, r);
  o.tolerance = r.number("tolerance");
  o.max_iterations = r.integer("max_iterations");
  o.admissibility_steps = r.integer("admissibility_steps");
  o.validate();
  return o;
}

AdpPolicyIteration::AdpPolicyIteration(Options options) : options_(std::move(options)) {
  options_.validate();
}

PiRun AdpPolicyIteration::run(const Problem& problem) const {
  const Stopwatch watch;
  const Options& o = options_;
  const int nx = problem.nx(), nu = problem.nu();
  PiRun out;
  out.basis = o.make_basis(kName, nx);
  const MonomialBasis& basis = *out.basis;
  const int nb = basis.size();
  if (o.initial_gain) {
    if (o.initial_gain->rows() != nu || o.initial_gain->cols() != nx) {
      throw Error(fmt::format("strategy 'adp-pi': option 'initial_gain' must be {}x{}, got {}x{}", nu, nx,
                              o.initial_gain->rows(), o.initial_gain->cols()));
    }
    out.initial_gain = *o.initial_gain;
  } else {
    out.initial_gain = lqr_at_origin(problem).K;
  }
  const Matrix& K = out.initial_gain;

  o.draw_samples(nx, out.train, out.eval);
  const Box omega = Box::uniform(nx, -o.omega, o.omega);

  // Admissibility of h^0 by simulation from every sample of S and E (theory §3 "Needs").
  {
    const Matrix all = detail::hcat(out.train, out.eval);
    std::vector<Admissibility> adm(static_cast<std::size_t>(all.cols()));
    const System& sys = *problem.system;
    tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, all.cols(), 16),
                      [&](const tbb::blocked_range<Eigen::Index>& r) {
                        Vector x(nx), u(nu), xn(nx);
                        for (Eigen::Index j = r.begin(); j != r.end(); ++j) {
                          Admissibility& a = adm[static_cast<std::size_t>(j)];
                          x = all.col(j);
                          const double l0 = problem.cost.state_part(x);
                          if (!(l0 > 0.0)) {
                            a.converged = true;
                            continue;
                          }
                          for (int k = 0; k < o.admissibility_steps; ++k) {
                            if (!sys.state_box().contains(x)) break;
                            if (!omega.contains(x)) a.left_omega = true;
                            if (problem.cost.state_part(x) <= 1e-12 * l0) {
                              a.converged = true;
                              break;
                            }
                            u.noalias() = K * x;
                            sys.step(x, u, xn);
                            x = xn;
                          }
                        }
                      });
    for (const Admissibility& a : adm) {
      if (!a.converged) ++out.initial_inadmissible;
      if (a.left_omega) ++out.initial_left_omega;
    }
  }

  const Matrix Phi_S = detail::design_matrix(basis, out.train);
  const Matrix Phi_E = detail::design_matrix(basis, out.eval);
  const Vector l_E = detail::state_costs(problem.cost.Q(), out.eval);
  Matrix U_S = K * out.train;
  Matrix U_E = K * out.eval;
  Matrix Xp;
  Vector l_u;
  out.min_design_rank = nb;
  for (int i = 0; i < o.max_iterations; ++i) {
    // Policy evaluation of h^i (Bellman-residual least squares on S).
    successors(problem, out.train, U_S, Xp, l_u);
    const Matrix D = Phi_S - detail::design_matrix(basis, Xp);
    const Eigen::CompleteOrthogonalDecomposition<Matrix> fit(D);
    out.min_design_rank = std::min(out.min_design_rank, static_cast<int>(fit.rank()));
    const Vector w = fit.solve(l_u);
    out.weights.push_back(w);

    // Residual e^i on E.
    successors(problem, out.eval, U_E, Xp, l_u);
    const Vector v_E = Phi_E * w;
    const Vector e = v_E - l_u - detail::design_matrix(basis, Xp) * w;
    out.c_pi_history.push_back((e.cwiseAbs().array() / l_E.array()).maxCoeff());
    out.final_index = i;
    if (i >= 1) {
      const Vector v_prev = Phi_E * out.weights[static_cast<std::size_t>(i) - 1];
      const double change = ((v_E - v_prev).cwiseAbs().array() / l_E.array()).maxCoeff();
      out.change_history.push_back(change);
      if (change <= o.tolerance) {
        out.tolerance_reached = true;
        break;
      }
    }
    if (i + 1 == o.max_iterations) break;

    // Policy improvement h^{i+1} = greedy(V^i), warm-started from h^i.
    const BasisTerminalCost V_i(out.basis, w);
    const GreedyBatch on_S = solve_greedy_batch(problem, V_i, out.train, &U_S, o.greedy);
    const GreedyBatch on_E = solve_greedy_batch(problem, V_i, out.eval, &U_E, o.greedy);
    out.inner_failures += on_S.failures + on_E.failures;
    U_S = on_S.u;
    U_E = on_E.u;
  }
  out.c_pi = out.c_pi_history.back();
  out.run_time_s = watch.wall_s();
  return out;
}

TrainedTerminal AdpPolicyIteration::train(const Problem& problem) const {
  const Stopwatch watch;
  TrainedTerminal t = certify(problem, run(problem));
  t.offline_time_s = watch.wall_s();
  t.offline_cpu_s = watch.cpu_s();
  return t;
}

TrainedTerminal AdpPolicyIteration::certify(const Problem& problem, const PiRun& r) const {
  const Stopwatch watch;
  const Options& o = options_;
  if (!r.basis || r.weights.empty() || r.basis->nx() != problem.nx()) {
    throw Error("strategy 'adp-pi': certify() needs a finished run of the same problem");
  }
  auto V = std::make_shared<BasisTerminalCost>(r.basis, r.w_final());

  TrainedTerminal t;
  t.strategy = name();
  Certificate& cert = t.certificate;
  cert.strategy = name();
  const auto n_eval = r.eval.cols();
  cert.set("c_pi", r.c_pi,
           fmt::format("c_pi(i_f) = max_E |V^i - l(x,h^i) - V^i(f(x,h^i))| / l(x,0), {} evaluation points "
                       "(theory §3, [D])",
                       n_eval));
  cert.set(
      "iterations", r.final_index,
      r.tolerance_reached
          ? fmt::format("i_f: first i >= 1 with max_E |V^i - V^(i-1)|/l <= {:g}", o.tolerance)
          : fmt::format("stopped at max_iterations = {} without reaching the tolerance", o.max_iterations));
  cert.set("c_pi_initial", r.c_pi_history.front(),
           "c_pi(0): Bellman residual of the initial law's evaluation");
  if (!r.change_history.empty())
    cert.set("weight_change", r.change_history.back(), "max_E |V^i_f - V^(i_f-1)| / l");
  cert.set("design_rank", r.min_design_rank, "smallest rank of the Bellman-residual design matrices");
  cert.set("training_time_s", r.run_time_s, "wall time of the policy iteration alone");

  const auto n_adm = r.train.cols() + r.eval.cols();
  cert.checks.push_back(
      {"pi_initial_law_admissible", r.initial_inadmissible == 0, -static_cast<double>(r.initial_inadmissible),
       fmt::format("x+ = f(x, Kx) converged within X from {} of {} samples ({} trajectories left "
                   "Omega on the way)",
                   n_adm - r.initial_inadmissible, n_adm, r.initial_left_omega)});
  cert.checks.push_back({"pi_tolerance_reached", r.tolerance_reached,
                         r.change_history.empty() ? -1.0 : o.tolerance - r.change_history.back(),
                         fmt::format("weight change {:.3g} vs tolerance {:g} after {} iterations",
                                     r.change_history.empty() ? std::nan("") : r.change_history.back(),
                                     o.tolerance, r.final_index)});
  cert.checks.push_back({"pi_inner_solves_converged", r.inner_failures == 0,
                         -static_cast<double>(r.inner_failures),
                         fmt::format("{} non-converged policy-improvement solves", r.inner_failures)});
  cert.checks.push_back(
      {"pi_design_full_rank", r.min_design_rank == r.basis->size(),
       static_cast<double>(r.min_design_rank - r.basis->size()),
       fmt::format("smallest design rank {} of {} features", r.min_design_rank, r.basis->size())});

  CertificationSettings cs;
  const int nx = problem.nx();
  cs.omega = Box::uniform(nx, -o.omega, o.omega);
  cs.rollout_steps = o.rollout_steps;
  cs.epsilon_directions = o.epsilon_directions;
  cs.seed = o.seed;
  cs.vbar = o.vbar;
  cs.greedy = o.greedy;
  const Matrix probes = detail::hcat(r.eval, box_vertices(cs.omega));
  certify_learned_terminal(problem, *V, r.c_pi, probes, probes, cs, cert);

  cert.set("certification_time_s", watch.wall_s(),
           "wall time of the gamma/epsilon estimates and self-checks");
  t.cost = std::move(V);
  t.offline_time_s = r.run_time_s + watch.wall_s();
  t.offline_cpu_s = watch.cpu_s();
  return t;
}

}  // namespace tcbench
