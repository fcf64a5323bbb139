#include "tcbench/terminal/approximate_value_iteration.hpp"

#include <fmt/format.h>

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <memory>

#include "tcbench/error.hpp"
#include "tcbench/stopwatch.hpp"
#include "tcbench/terminal/basis_terminal_cost.hpp"
#include "terminal/learning_common.hpp"
#include "terminal/strategy_support.hpp"

namespace tcbench {

const OptionTable<AviOptionFields>& option_table_of(std::type_identity<AviOptionFields>) {
  using O = AviOptionFields;
  static const OptionTable<O> table = learned_option_table<O>(
      "avi", "approximate value iteration from V = 0 on a monomial basis (seed)",
      {.train_samples = "i.i.d. uniform training samples on Omega, fixed over iterations",
       .eval_samples = "i.i.d. uniform evaluation samples on Omega (c_e, c_delta, checks, gamma)",
       .newton_max = "Newton iterations of the greedy inner minimisation"},
      {number_option<O>("tolerance", "0.01",
                        "stop at the first i with c_delta(i) <= tolerance (docs/theory.md §2.1 step 5)",
                        &O::tolerance, positive()),
       integer_option<O>("max_iterations", "1000", "value-iteration limit", &O::max_iterations,
                         at_least(1))});
  return table;
}

AviRun run_value_iteration(const Problem& problem, const ApproximateValueIteration::Options& o) {
  const Stopwatch watch;
  const int nx = problem.nx();
  AviRun out;
  const std::string& strategy = ApproximateValueIteration::option_table().strategy();
  out.omega = o.omega_on(problem, strategy);
  out.basis = o.make_basis(strategy, nx, out.omega.omega);
  const MonomialBasis& basis = *out.basis;

  // Sample sets: S first, then E, then the sphere points, all from one generator (theory §1).
  o.draw_samples(nx, out.omega.omega, out.train, out.eval);

  const Matrix Phi_S = detail::design_matrix(basis, out.train);
  const Matrix Phi_E = detail::design_matrix(basis, out.eval);
  const Vector l_E = detail::state_costs(problem.cost.Q(), out.eval);
  const Eigen::CompleteOrthogonalDecomposition<Matrix> fit(Phi_S);
  out.design_rank = static_cast<int>(fit.rank());

  Vector w = Vector::Zero(basis.size());
  out.weights.push_back(w);
  Matrix U_S = Matrix::Zero(problem.nu(), out.train.cols());
  Matrix U_E = Matrix::Zero(problem.nu(), out.eval.cols());
  for (int i = 0; i < o.max_iterations; ++i) {
    const BasisTerminalCost V_i(out.basis, w);
    const GreedyBatch on_S = solve_greedy_batch(problem, V_i, out.train, &U_S, o.greedy);
    const Vector w_next = fit.solve(on_S.objective);
    const GreedyBatch on_E = solve_greedy_batch(problem, V_i, out.eval, &U_E, o.greedy);
    U_S = on_S.u;
    U_E = on_E.u;
    out.inner_failures += on_S.failures + on_E.failures;
    out.max_newton_iterations =
        std::max({out.max_newton_iterations, on_S.max_iterations_used, on_E.max_iterations_used});

    const Vector v_next = Phi_E * w_next;
    const Vector v_now = Phi_E * w;
    const double c_e_i = ((v_next - on_E.objective).cwiseAbs().array() / l_E.array()).maxCoeff();
    const double c_delta_i = ((v_next - v_now).cwiseAbs().array() / l_E.array()).maxCoeff();
    out.c_e_history.push_back(c_e_i);
    out.c_delta_history.push_back(c_delta_i);
    out.weights.push_back(w_next);
    out.i_star = i;
    if (c_delta_i <= o.tolerance) {
      out.tolerance_reached = true;
      break;
    }
    w = w_next;
  }
  out.c_e = 0.0;
  for (int j = 0; j <= out.i_star; ++j)
    out.c_e = std::max(out.c_e, out.c_e_history[static_cast<std::size_t>(j)]);
  out.c_delta = out.c_delta_history[static_cast<std::size_t>(out.i_star)];
  out.run_time_s = watch.wall_s();
  return out;
}

TrainedTerminal certify_value_iteration(const Problem& problem, const ApproximateValueIteration::Options& o,
                                        const AviRun& r) {
  const Stopwatch watch;
  TrainedTerminal t = detail::uncertified(ApproximateValueIteration::option_table().strategy(),
                                          r.basis && r.weights.size() >= 2 && r.basis->nx() == problem.nx());
  Certificate& cert = t.certificate;
  const auto n_eval = r.eval.cols();
  cert.set("c_e", r.c_e,
           fmt::format("max over j <= i* of c_e(j) = max_E |V^(j+1) - T V^j| / l(x,0), {} evaluation points "
                       "(docs/theory.md §2.1 step 4)",
                       n_eval));
  cert.set("c_delta", r.c_delta,
           fmt::format("c_delta(i*) = max_E |V^(i*+1) - V^i*| / l(x,0), {} evaluation points", n_eval));
  cert.set(
      "iterations", r.i_star,
      r.tolerance_reached
          ? fmt::format("i*: first i with c_delta(i) <= {:g}; terminal cost V^i*", o.tolerance)
          : fmt::format("stopped at max_iterations = {} without reaching the tolerance", o.max_iterations));
  const double c = r.c_e + r.c_delta;
  cert.set("c", c, "c_e + c_delta");
  cert.set("c_e_last", r.c_e_history.back(), "c_e(i*)");
  cert.set("design_rank", r.design_rank,
           fmt::format("rank of the {}x{} training design matrix", r.train.cols(), r.basis->size()));
  cert.set("training_time_s", r.run_time_s, "wall time of the value iteration alone");

  cert.checks.push_back({"avi_tolerance_reached", r.tolerance_reached, o.tolerance - r.c_delta_history.back(),
                         fmt::format("c_delta(i*) = {:.3g} vs tolerance {:g} after {} iterations",
                                     r.c_delta_history.back(), o.tolerance, r.i_star + 1)});
  cert.checks.push_back(
      {"avi_inner_solves_converged", r.inner_failures == 0, -static_cast<double>(r.inner_failures),
       fmt::format("{} non-converged greedy solves over all iterations (max {} Newton steps)",
                   r.inner_failures, r.max_newton_iterations)});
  cert.checks.push_back({"avi_design_full_rank", r.design_rank == r.basis->size(),
                         static_cast<double>(r.design_rank - r.basis->size()),
                         fmt::format("design rank {} of {} features", r.design_rank, r.basis->size())});
  auto V = std::make_shared<const BasisTerminalCost>(r.basis, r.w_star());
  return detail::certified_learned(problem, o, r.omega, std::move(V), c, r.eval, r.run_time_s, watch,
                                   std::move(t));
}

TrainedTerminal train_terminal(const Problem& problem, const ApproximateValueIteration::Options& options) {
  return detail::run_and_certify(problem, options, run_value_iteration, certify_value_iteration);
}

}  // namespace tcbench
