#include "tcbench/terminal/adp_policy_iteration.hpp"

#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <memory>

#include "tcbench/error.hpp"
#include "tcbench/lqr.hpp"
#include "tcbench/stopwatch.hpp"
#include "tcbench/terminal/basis_terminal_cost.hpp"
#include "terminal/learning_common.hpp"
#include "terminal/strategy_support.hpp"

namespace tcbench {

const OptionTable<AdpPiOptionFields>& option_table_of(std::type_identity<AdpPiOptionFields>) {
  using O = AdpPiOptionFields;
  static const OptionTable<O> table = learned_option_table<O>(
      "adp-pi", "ADP policy iteration from the LQR law on a monomial basis",
      {.train_samples = "i.i.d. uniform training samples on Omega (Bellman-residual fit)",
       .eval_samples = "i.i.d. uniform evaluation samples on Omega (c_pi, stop test, checks, gamma)",
       .newton_max = "Newton iterations of the greedy policy improvement"},
      {number_option<O>("tolerance", "1e-3",
                        "stop when max_E |V^i - V^(i-1)| / l(x,0) <= tolerance (docs/theory.md §3 step 3)",
                        &O::tolerance, positive()),
       integer_option<O>("max_iterations", "50", "policy-iteration limit", &O::max_iterations, at_least(1)),
       integer_option<O>("admissibility_steps", "3000",
                         "simulation length of the initial-law admissibility check", &O::admissibility_steps,
                         at_least(1)),
       {"initial_gain", "", "", nullptr, [](const O& o) -> Complaint {
          if (!o.initial_gain || o.initial_gain->allFinite()) return std::nullopt;
          return std::string("must be finite");
        }}});
  return table;
}

namespace {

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

// K of h^0(x) = K x: the option, or the LQR gain of the linearisation.
Matrix initial_gain(const Problem& problem, const AdpPiOptionFields& o) {
  if (!o.initial_gain) return lqr_at_origin(problem).K;
  if (o.initial_gain->rows() != problem.nu() || o.initial_gain->cols() != problem.nx()) {
    throw Error(AdpPolicyIteration::option_table().message(
        "initial_gain", fmt::format("must be {}x{}, got {}x{}", problem.nu(), problem.nx(),
                                    o.initial_gain->rows(), o.initial_gain->cols())));
  }
  return *o.initial_gain;
}

struct Admissibility {
  bool converged = false;
  bool left_omega = false;
};

// x+ = f(x, Kx) from x: converged when l(x, 0) falls below 1e-12 of its start within X.
Admissibility simulate_initial_law(const Problem& problem, int steps, const Box& omega, const Matrix& K,
                                   Vector x) {
  const System& sys = *problem.system;
  Admissibility a;
  const double l0 = problem.cost.state_part(x);
  if (!(l0 > 0.0)) {
    a.converged = true;
    return a;
  }
  Vector u(problem.nu()), xn(problem.nx());
  for (int k = 0; k < steps; ++k) {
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
  return a;
}

// Admissibility of h^0 by simulation from every sample of S and E (theory §3 "Needs").
void check_initial_law(const Problem& problem, const AdpPiOptionFields& o, PiRun& out) {
  const Matrix all = detail::hcat(out.train, out.eval);
  const Box omega = Box::uniform(problem.nx(), -out.omega.omega, out.omega.omega);
  std::vector<Admissibility> adm(static_cast<std::size_t>(all.cols()));
  tbb::parallel_for(
      tbb::blocked_range<Eigen::Index>(0, all.cols(), 16), [&](const tbb::blocked_range<Eigen::Index>& r) {
        for (Eigen::Index j = r.begin(); j != r.end(); ++j) {
          adm[static_cast<std::size_t>(j)] =
              simulate_initial_law(problem, o.admissibility_steps, omega, out.initial_gain, all.col(j));
        }
      });
  for (const Admissibility& a : adm) {
    if (!a.converged) ++out.initial_inadmissible;
    if (a.left_omega) ++out.initial_left_omega;
  }
}

// The policy iteration's fixed matrices and current policy h^i on S and E.
struct PiState {
  Matrix Phi_S, Phi_E;
  Vector l_E;
  Matrix U_S, U_E;
};

// Policy evaluation of h^i (Bellman-residual least squares on S) and its residual c_pi(i) on E; w_i is
// appended to out.weights.
void evaluate_policy(const Problem& problem, const PiState& s, PiRun& out) {
  const MonomialBasis& basis = *out.basis;
  Matrix Xp;
  Vector l_u;
  successors(problem, out.train, s.U_S, Xp, l_u);
  const Matrix D = s.Phi_S - detail::design_matrix(basis, Xp);
  const Eigen::CompleteOrthogonalDecomposition<Matrix> fit(D);
  out.min_design_rank = std::min(out.min_design_rank, static_cast<int>(fit.rank()));
  const Vector w = fit.solve(l_u);
  out.weights.push_back(w);
  successors(problem, out.eval, s.U_E, Xp, l_u);
  const Vector v_E = s.Phi_E * w;
  const Vector e = v_E - l_u - detail::design_matrix(basis, Xp) * w;
  out.c_pi_history.push_back((e.cwiseAbs().array() / s.l_E.array()).maxCoeff());
}

// Whether max_E |V^i - V^{i-1}| / l(x, 0) of the last two evaluations is within the tolerance.
bool weights_settled(const PiState& s, double tolerance, PiRun& out) {
  const std::size_t i = out.weights.size() - 1;
  const Vector v_E = s.Phi_E * out.weights[i];
  const Vector v_prev = s.Phi_E * out.weights[i - 1];
  const double change = ((v_E - v_prev).cwiseAbs().array() / s.l_E.array()).maxCoeff();
  out.change_history.push_back(change);
  return change <= tolerance;
}

// Policy improvement h^{i+1} = greedy(V^i), warm-started from h^i.
void improve_policy(const Problem& problem, const AdpPiOptionFields& o, PiState& s, PiRun& out) {
  const BasisTerminalCost V_i(out.basis, out.weights.back());
  const GreedyBatch on_S = solve_greedy_batch(problem, V_i, out.train, &s.U_S, o.greedy);
  const GreedyBatch on_E = solve_greedy_batch(problem, V_i, out.eval, &s.U_E, o.greedy);
  out.inner_failures += on_S.failures + on_E.failures;
  s.U_S = on_S.u;
  s.U_E = on_E.u;
}

}  // namespace

PiRun run_policy_iteration(const Problem& problem, const AdpPolicyIteration::Options& o) {
  const Stopwatch watch;
  PiRun out;
  const std::string& strategy = AdpPolicyIteration::option_table().strategy();
  out.omega = o.omega_on(problem, strategy);
  out.basis = o.make_basis(strategy, problem.nx(), out.omega.omega);
  out.initial_gain = initial_gain(problem, o);
  o.draw_samples(problem.nx(), out.omega.omega, out.train, out.eval);
  check_initial_law(problem, o, out);

  PiState s{detail::design_matrix(*out.basis, out.train), detail::design_matrix(*out.basis, out.eval),
            detail::state_costs(problem.cost.Q(), out.eval), out.initial_gain * out.train,
            out.initial_gain * out.eval};
  out.min_design_rank = out.basis->size();
  for (int i = 0; i < o.max_iterations; ++i) {
    evaluate_policy(problem, s, out);
    out.final_index = i;
    if (i >= 1 && weights_settled(s, o.tolerance, out)) {
      out.tolerance_reached = true;
      break;
    }
    if (i + 1 == o.max_iterations) break;
    improve_policy(problem, o, s, out);
  }
  out.c_pi = out.c_pi_history.back();
  out.run_time_s = watch.wall_s();
  return out;
}

TrainedTerminal certify_policy_iteration(const Problem& problem, const AdpPolicyIteration::Options& o,
                                         const PiRun& r) {
  const Stopwatch watch;
  TrainedTerminal t = detail::uncertified(AdpPolicyIteration::option_table().strategy(),
                                          r.basis && !r.weights.empty() && r.basis->nx() == problem.nx());
  Certificate& cert = t.certificate;
  cert.set("c_pi", r.c_pi,
           fmt::format("c_pi(i_f) = max_E |V^i - l(x,h^i) - V^i(f(x,h^i))| / l(x,0), {} evaluation points "
                       "(docs/theory.md §3, [D])",
                       r.eval.cols()));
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
  auto V = std::make_shared<const BasisTerminalCost>(r.basis, r.w_final());
  return detail::certified_learned(problem, o, r.omega, std::move(V), r.c_pi, r.eval, r.run_time_s, watch,
                                   std::move(t));
}

TrainedTerminal train_terminal(const Problem& problem, const AdpPolicyIteration::Options& options) {
  return detail::run_and_certify(problem, options, run_policy_iteration, certify_policy_iteration);
}

}  // namespace tcbench
