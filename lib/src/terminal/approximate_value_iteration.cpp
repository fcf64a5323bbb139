#include "tcbench/terminal/approximate_value_iteration.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <Eigen/QR>
#include <cmath>

#include "tcbench/error.hpp"
#include "tcbench/stopwatch.hpp"
#include "tcbench/terminal/basis_terminal_cost.hpp"
#include "tcbench/terminal/learned_certificate.hpp"
#include "tcbench/terminal/sampling.hpp"
#include "terminal/learning_common.hpp"

namespace tcbench {
namespace {

constexpr const char* kName = "avi";

void require(bool ok, const char* field, const std::string& what) {
  if (!ok) throw Error(fmt::format("strategy 'avi': option '{}' {}", field, what));
}

}  // namespace

void ApproximateValueIteration::Options::validate() const {
  require(!degrees.empty(), "degrees", "must list at least one degree");
  for (std::size_t i = 0; i < degrees.size(); ++i) {
    require(degrees[i] >= 1 && degrees[i] <= 10, "degrees",
            fmt::format("must lie in [1, 10], got {}", degrees[i]));
    require(i == 0 || degrees[i] > degrees[i - 1], "degrees", "must be strictly increasing");
  }
  require(omega > 0.0 && std::isfinite(omega), "omega", fmt::format("must be positive, got {}", omega));
  require(train_samples >= 1, "train_samples", fmt::format("must be >= 1, got {}", train_samples));
  require(eval_samples >= 1, "eval_samples", fmt::format("must be >= 1, got {}", eval_samples));
  require(sphere_samples >= 0, "sphere_samples", fmt::format("must be >= 0, got {}", sphere_samples));
  require(tolerance > 0.0 && std::isfinite(tolerance), "tolerance",
          fmt::format("must be positive, got {}", tolerance));
  require(max_iterations >= 1, "max_iterations", fmt::format("must be >= 1, got {}", max_iterations));
  require(rollout_steps >= 0, "rollout_steps", fmt::format("must be >= 0, got {}", rollout_steps));
  require(epsilon_directions >= 0, "epsilon_directions",
          fmt::format("must be >= 0, got {}", epsilon_directions));
  require(!vbar || (*vbar >= 0.0 && std::isfinite(*vbar)), "vbar", "must be 'auto' or a finite number >= 0");
  require(greedy.max_iterations >= 1, "newton_max_iterations",
          fmt::format("must be >= 1, got {}", greedy.max_iterations));
  require(greedy.step_tol > 0.0 && std::isfinite(greedy.step_tol), "newton_tol",
          fmt::format("must be positive, got {}", greedy.step_tol));
}

const std::vector<OptionInfo>& ApproximateValueIteration::option_infos() {
  static const std::vector<OptionInfo> infos = {
      {"degrees", "2,3", "exact monomial degrees of the basis (theory §1.1)"},
      {"scale_features", "1", "1: scale feature k by omega^-degree for conditioning, 0: plain monomials"},
      {"omega", "0.12", "training domain Omega = [-omega, omega]^n (theory §1)"},
      {"train_samples", "80", "i.i.d. uniform training samples on Omega, fixed over iterations"},
      {"eval_samples", "1000", "i.i.d. uniform evaluation samples on Omega (c_e, c_delta, checks, gamma)"},
      {"sphere_samples", "50", "extra evaluation points on each sphere ||x|| = 1e-3 and 1e-2"},
      {"seed", "1", "seed of the std::mt19937_64 sample generator"},
      {"tolerance", "0.01", "stop at the first i with c_delta(i) <= tolerance (theory §2.1 step 5)"},
      {"max_iterations", "1000", "value-iteration limit"},
      {"rollout_steps", "100", "length T of the greedy rollouts behind gamma (theory §5.3)"},
      {"epsilon_directions", "1000", "probe directions of the eps_D bisection (theory §5.3)"},
      {"vbar", "auto", "vbar of theory §5.1; auto = max over X of l(x,0) (theory §9 item 1)"},
      {"newton_max_iterations", "50", "Newton iterations of the greedy inner minimisation"},
      {"newton_tol", "1e-12", "Newton stops at ||du|| <= newton_tol (1 + ||u||)"},
  };
  return infos;
}

ApproximateValueIteration::Options ApproximateValueIteration::from(const OptionReader& r) {
  Options o;
  o.degrees = detail::parse_degrees(kName, r.text("degrees"));
  o.scale_features = detail::parse_flag(kName, r, "scale_features");
  o.omega = r.number("omega");
  o.train_samples = r.integer("train_samples");
  o.eval_samples = r.integer("eval_samples");
  o.sphere_samples = r.integer("sphere_samples");
  o.seed = detail::parse_seed(kName, r, "seed");
  o.tolerance = r.number("tolerance");
  o.max_iterations = r.integer("max_iterations");
  o.rollout_steps = r.integer("rollout_steps");
  o.epsilon_directions = r.integer("epsilon_directions");
  o.vbar = detail::parse_vbar(r, "vbar");
  o.greedy.max_iterations = r.integer("newton_max_iterations");
  o.greedy.step_tol = r.number("newton_tol");
  o.validate();
  return o;
}

ApproximateValueIteration::ApproximateValueIteration(Options options) : options_(std::move(options)) {
  options_.validate();
}

AviRun ApproximateValueIteration::run(const Problem& problem) const {
  const Stopwatch watch;
  const Options& o = options_;
  const int nx = problem.nx();
  AviRun out;
  out.basis = std::make_shared<MonomialBasis>(nx, o.degrees, o.scale_features ? o.omega : 1.0);
  const MonomialBasis& basis = *out.basis;
  const int nb = basis.size();
  if (o.train_samples < nb) {
    throw Error(
        fmt::format("strategy 'avi': option 'train_samples' ({}) must be >= the number of basis functions "
                    "({}) for a well-posed fit",
                    o.train_samples, nb));
  }

  // Sample sets: S first, then E, then the sphere points, all from one generator (theory §1).
  UniformSampler sampler(o.seed);
  const Box omega = Box::uniform(nx, -o.omega, o.omega);
  out.train = sampler.box(omega, o.train_samples);
  out.eval = sampler.box(omega, o.eval_samples);
  for (const double radius : {1e-3, 1e-2})
    out.eval = detail::hcat(out.eval, sampler.sphere(nx, radius, o.sphere_samples));

  const Matrix Phi_S = detail::design_matrix(basis, out.train);
  const Matrix Phi_E = detail::design_matrix(basis, out.eval);
  const Vector l_E = detail::state_costs(problem.cost.Q(), out.eval);
  const Eigen::CompleteOrthogonalDecomposition<Matrix> fit(Phi_S);
  out.design_rank = static_cast<int>(fit.rank());

  Vector w = Vector::Zero(nb);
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

TrainedTerminal ApproximateValueIteration::train(const Problem& problem) const {
  const Stopwatch watch;
  TrainedTerminal t = certify(problem, run(problem));
  t.offline_time_s = watch.wall_s();
  t.offline_cpu_s = watch.cpu_s();
  return t;
}

TrainedTerminal ApproximateValueIteration::certify(const Problem& problem, const AviRun& r) const {
  const Stopwatch watch;
  const Options& o = options_;
  if (!r.basis || r.weights.size() < 2 || r.basis->nx() != problem.nx()) {
    throw Error("strategy 'avi': certify() needs a finished run of the same problem");
  }
  auto V = std::make_shared<BasisTerminalCost>(r.basis, r.w_star());

  TrainedTerminal t;
  t.strategy = name();
  Certificate& cert = t.certificate;
  cert.strategy = name();
  const auto n_eval = r.eval.cols();
  cert.set("c_e", r.c_e,
           fmt::format("max over j <= i* of c_e(j) = max_E |V^(j+1) - T V^j| / l(x,0), {} evaluation points "
                       "(theory §2.1 step 4)",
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

  CertificationSettings cs;
  const int nx = problem.nx();
  cs.omega = Box::uniform(nx, -o.omega, o.omega);
  cs.rollout_steps = o.rollout_steps;
  cs.epsilon_directions = o.epsilon_directions;
  cs.seed = o.seed;
  cs.vbar = o.vbar;
  cs.greedy = o.greedy;
  const Matrix probes = detail::hcat(r.eval, box_vertices(cs.omega));
  certify_learned_terminal(problem, *V, c, probes, probes, cs, cert);

  cert.set("certification_time_s", watch.wall_s(),
           "wall time of the gamma/epsilon estimates and self-checks");
  t.cost = std::move(V);
  t.offline_time_s = r.run_time_s + watch.wall_s();
  t.offline_cpu_s = watch.cpu_s();
  return t;
}

}  // namespace tcbench
